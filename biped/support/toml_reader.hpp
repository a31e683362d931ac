// The one reading layer of the project's TOML files (robot, gains, gait and design files; the
// scenario and sweep files are to follow): strict keys, typed values, and every refusal formatted
// once, as
//   SOURCE:LINE: KEY.PATH: message
// LINE is the line of the offending value (of the table that should hold a missing key), left
// out only when toml++ gives no position; KEY.PATH is the full dotted path
// (links.torso.mass_nominal, joints[3].limits). A number out of its range reads as the project's
// one numeric check (biped/support/numeric_check.hpp) words it, with the same location:
//   SOURCE:LINE: KEY.PATH = VALUE is out of range; valid: RANGE
// A file that is not TOML: SOURCE:LINE:COLUMN: not valid TOML: <toml++'s description>.
//
// Usage (a reader converts the layer's TomlInputError to its own exception type, in one place):
//   Robot readRobot(const TomlTable& root) {
//     root.allowOnly({"name", "gravity", "joints", "friction"});  // a typo is an error, never a default
//     Robot r;
//     r.name = root.string("name");                                  // required
//     if (const std::optional<TomlValue> g = root.find("gravity"))   // optional
//       r.gravity_mps2 = g->number(0.0, 1000.0, LowerBound::Exclusive);
//     for (const TomlTable& joint : root.tables("joints")) {         // [[joints]]: joints[0], joints[1], ...
//       joint.allowOnly({"name", "limits"});
//       if (joint.has("limits")) r.limits.push_back(joint.numbers("limits", 2, -100.0, 100.0));
//     }
//     if (const std::optional<TomlTable> f = root.findTable("friction")) { ... }
//     if (r.name.empty()) root.failAt("name", "must not be empty");  // a check of the reader's own
//     return r;
//   }
//   Robot loadRobot(const std::string& path) {
//     return withTomlErrorsAs<RobotError>([&] {
//       const std::optional<TomlTable> root = readTomlFile(path);
//       if (!root) throw TomlInputError(path + ": cannot open the robot file");
//       return readRobot(*root);
//     });
//   }
// Tests parse text instead: readRobot(parseToml(text, "bad.toml")). Values of any type (a
// scenario's settings, a sweep's cases): for (const auto& [key, value] : table.entries()), then
// value.kind() and the getter of that kind; value.fail(...) refuses one at its line.
//
// toml++ stays out of this header: biped_model links it PRIVATE, and it is a compiled library
// here (TOML_HEADER_ONLY=0) whose compile definitions would otherwise spread to every target
// including a reader's header. So the views hold an opaque node and reach toml++ only in
// toml_reader.cpp, which is also what keeps every reader on the layer's checks and messages.
#pragma once

#include "biped/support/numeric_check.hpp"

#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace biped {

// Every refusal of the layer; what() is the whole formatted message.
class TomlInputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// "SOURCE:LINE: KEY.PATH: message"; ":LINE" left out for line 0 (no position), "KEY.PATH: " for an
// empty path (the file as a whole).
std::string tomlErrorText(const std::string& source, int line, const std::string& key_path, const std::string& message);

// "unknown key; valid keys here: a, b, c", and "; did you mean 'b'?" (name_suggestion.hpp).
std::string unknownKeyMessage(const std::string& key, const std::vector<std::string>& valid_keys);

// The bound of a range that has none (rangeText prints such a range as "any finite number").
constexpr double kNoBound = std::numeric_limits<double>::max();

namespace toml_reader_detail {
struct Document;  // the parsed file and its source name (toml_reader.cpp)
}

class TomlTable;

// One value of a file, with its key path and line. A view: it keeps the parsed file alive.
class TomlValue {
 public:
  enum class Kind { String, Integer, Float, Boolean, Array, Table, DateTime };

  Kind kind() const;
  bool isNumber() const { return kind() == Kind::Integer || kind() == Kind::Float; }
  const std::string& path() const { return path_; }
  int line() const;  // 0: no position
  const std::string& source() const;

  // Throws TomlInputError "SOURCE:LINE: PATH: message" at this value.
  [[noreturn]] void fail(const std::string& message) const;

  // A finite number within [lo, hi] ((lo, hi] with LowerBound::Exclusive); a TOML integer is a
  // number too. Anything else, an array or a string "1.5" included, is refused.
  double number(double lo = -kNoBound, double hi = kNoBound, LowerBound lower = LowerBound::Inclusive) const;
  // `x`, a number this value stands for (an expression's result), checked as number() checks.
  double inRange(double x, double lo, double hi, LowerBound lower = LowerBound::Inclusive) const;
  // A whole number within [lo, hi]: 3 and 3.0 are, 2.5 is not.
  std::int64_t integer(std::int64_t lo, std::int64_t hi) const;
  bool boolean() const;
  std::string string() const;
  // The elements of an array (paths PATH[0], PATH[1], ...).
  std::vector<TomlValue> array() const;
  // An array of numbers, each checked as number() checks; of exactly `length` entries if given.
  std::vector<double> numbers(std::optional<std::size_t> length = std::nullopt, double lo = -kNoBound,
                              double hi = kNoBound) const;
  TomlTable table() const;

 private:
  friend class TomlTable;
  TomlValue(std::shared_ptr<const toml_reader_detail::Document> document, const void* node, std::string path);

  std::shared_ptr<const toml_reader_detail::Document> document_;
  const void* node_;  // a toml::node of *document_
  std::string path_;
};

// One table of a file (the root: path ""), with the getters of its keys. A view: it keeps the
// parsed file alive. Every getter of a required key refuses a missing key ("missing"), at the
// line of this table.
class TomlTable {
 public:
  const std::string& path() const { return path_; }
  int line() const;  // the line of its [header] or {, 1 for the root, 0: no position
  const std::string& source() const;

  // Throws TomlInputError at this table ("SOURCE:LINE: PATH: message").
  [[noreturn]] void fail(const std::string& message) const;
  // Throws TomlInputError for `key` of this table: at its value's line if present, else at the
  // table's ("SOURCE:LINE: PATH.key: message").
  [[noreturn]] void failAt(const std::string& key, const std::string& message) const;

  // The strict-key rule: the first key of the file's text (by position) that is not one of
  // `valid_keys` is refused with unknownKeyMessage (the valid keys listed in the order given).
  void allowOnly(const std::vector<std::string>& valid_keys) const;

  bool has(const std::string& key) const;
  bool empty() const;
  // Key and value of every entry, sorted by key.
  std::vector<std::pair<std::string, TomlValue>> entries() const;

  TomlValue value(const std::string& key) const;
  std::optional<TomlValue> find(const std::string& key) const;  // nothing when absent

  double number(const std::string& key, double lo = -kNoBound, double hi = kNoBound,
                LowerBound lower = LowerBound::Inclusive) const;
  std::int64_t integer(const std::string& key, std::int64_t lo, std::int64_t hi) const;
  bool boolean(const std::string& key) const;
  std::string string(const std::string& key) const;
  std::vector<double> numbers(const std::string& key, std::optional<std::size_t> length = std::nullopt,
                              double lo = -kNoBound, double hi = kNoBound) const;

  TomlTable table(const std::string& key) const;
  std::optional<TomlTable> findTable(const std::string& key) const;  // nothing when absent; not a table: refused
  // An array of tables ([[key]] or key = [{...}, ...]; paths key[0], key[1], ...).
  std::vector<TomlTable> tables(const std::string& key) const;

 private:
  friend class TomlValue;
  friend TomlTable parseToml(const std::string& text, const std::string& source);
  TomlTable(std::shared_ptr<const toml_reader_detail::Document> document, const void* table, std::string path);
  std::string keyPath(const std::string& key) const;

  std::shared_ptr<const toml_reader_detail::Document> document_;
  const void* table_;  // a toml::table of *document_
  std::string path_;
};

// What a TOML text may hold before it is parsed (toml++ bounds only the nesting of arrays and
// inline tables; a key of tens of thousands of dotted parts overflows its stack): the dotted parts
// of a key or table header, the nesting of arrays and inline tables, a line's length, the keys.
constexpr int kMaxTomlKeyParts = 64;
constexpr int kMaxTomlNesting = 64;
constexpr std::size_t kMaxTomlLineBytes = std::size_t{1} << 20;
constexpr long kMaxTomlKeys = 1000000;

// The root table of `text`; `source` names it in messages (a path, or "bad.toml" in tests).
// Throws TomlInputError "SOURCE:LINE:COLUMN: not valid TOML: ...", or "SOURCE:LINE: a key of N
// dotted parts; at most 64 are read" (and alike for the other bounds above) before parsing.
TomlTable parseToml(const std::string& text, const std::string& source);
// The root table of the file at `path` (readConfigurationFile: regular files only, 16 MiB);
// nothing when the file cannot be opened (the caller says what the file was for). A file refused
// by those guards, or not TOML, throws TomlInputError.
std::optional<TomlTable> readTomlFile(const std::string& path);

// read(), with a TomlInputError thrown as an `Error` of the same text: how a reader keeps its own
// exception type (RobotFileError, GainsFileError, ...) in one place.
template <class Error, class Read>
auto withTomlErrorsAs(Read&& read) -> decltype(read()) {
  try {
    return read();
  } catch (const TomlInputError& e) {
    throw Error(e.what());
  }
}

}  // namespace biped

#include "biped/support/toml_reader.hpp"

#include "biped/support/name_suggestion.hpp"
#include "biped/support/number_text.hpp"
#include "biped/support/text_file.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cctype>
#include <sstream>
#include <tuple>

namespace biped {

namespace toml_reader_detail {
struct Document {
  std::string source;
  toml::table root;
};
}  // namespace toml_reader_detail

namespace {

using toml_reader_detail::Document;

const toml::node& nodeOf(const void* node) { return *static_cast<const toml::node*>(node); }
const toml::table& tableOf(const void* table) { return *static_cast<const toml::table*>(table); }

// "SOURCE:LINE", what the numeric check calls `where`.
std::string location(const std::string& source, int line) {
  return line > 0 ? source + ":" + std::to_string(line) : source;
}

int lineOf(const toml::node& n) { return static_cast<int>(n.source().begin.line); }

std::string kindText(TomlValue::Kind kind) {
  switch (kind) {
    case TomlValue::Kind::String: return "a string";
    case TomlValue::Kind::Integer: return "an integer";
    case TomlValue::Kind::Float: return "a floating-point number";
    case TomlValue::Kind::Boolean: return "a boolean";
    case TomlValue::Kind::Array: return "an array";
    case TomlValue::Kind::Table: return "a table";
    case TomlValue::Kind::DateTime: return "a date or time";
  }
  return "?";
}


}  // namespace

std::string tomlErrorText(const std::string& source, int line, const std::string& key_path, const std::string& message) {
  const std::string where = location(source, line);
  return (where.empty() ? "" : where + ": ") + (key_path.empty() ? "" : key_path + ": ") + message;
}

std::string unknownKeyMessage(const std::string& key, const std::vector<std::string>& valid_keys) {
  if (valid_keys.empty()) return "unknown key; no keys are valid here";
  return "unknown key; valid keys here: " + validNamesText(key, valid_keys);
}

// ---- TomlValue

TomlValue::TomlValue(std::shared_ptr<const Document> document, const void* node, std::string path)
    : document_(std::move(document)), node_(node), path_(std::move(path)) {}

TomlValue::Kind TomlValue::kind() const {
  switch (nodeOf(node_).type()) {
    case toml::node_type::string: return Kind::String;
    case toml::node_type::integer: return Kind::Integer;
    case toml::node_type::floating_point: return Kind::Float;
    case toml::node_type::boolean: return Kind::Boolean;
    case toml::node_type::array: return Kind::Array;
    case toml::node_type::table: return Kind::Table;
    default: return Kind::DateTime;
  }
}

int TomlValue::line() const { return lineOf(nodeOf(node_)); }
const std::string& TomlValue::source() const { return document_->source; }

void TomlValue::fail(const std::string& message) const {
  throw TomlInputError(tomlErrorText(source(), line(), path_, message));
}

double TomlValue::inRange(double x, double lo, double hi, LowerBound lower) const {
  try {
    return requireFinite(x, location(source(), line()), path_, lo, hi, lower);
  } catch (const NumericInputError& e) {
    throw TomlInputError(e.what());
  }
}

double TomlValue::number(double lo, double hi, LowerBound lower) const {
  const toml::node& n = nodeOf(node_);
  if (!n.is_number()) fail("must be a number, not " + kindText(kind()));
  return inRange(n.is_integer() ? static_cast<double>(n.as_integer()->get()) : n.as_floating_point()->get(), lo, hi, lower);
}

std::int64_t TomlValue::integer(std::int64_t lo, std::int64_t hi) const {
  const toml::node& n = nodeOf(node_);
  if (!n.is_number()) fail("must be an integer, not " + kindText(kind()));
  // The numeric check's own integer rule and message, on the value as text.
  const std::string text =
      n.is_integer() ? std::to_string(n.as_integer()->get()) : shortestText(n.as_floating_point()->get());
  try {
    return static_cast<std::int64_t>(
        requireInteger(text, location(source(), line()), path_, static_cast<double>(lo), static_cast<double>(hi)));
  } catch (const NumericInputError& e) {
    throw TomlInputError(e.what());
  }
}

bool TomlValue::boolean() const {
  const toml::node& n = nodeOf(node_);
  if (!n.is_boolean()) fail("must be a boolean: true or false, not " + kindText(kind()));
  return n.as_boolean()->get();
}

std::string TomlValue::string() const {
  const toml::node& n = nodeOf(node_);
  if (!n.is_string()) fail("must be a string, not " + kindText(kind()));
  return n.as_string()->get();
}

std::vector<TomlValue> TomlValue::array() const {
  const toml::array* a = nodeOf(node_).as_array();
  if (!a) fail("must be an array, not " + kindText(kind()));
  std::vector<TomlValue> elements;
  for (std::size_t i = 0; i < a->size(); ++i)
    elements.push_back(TomlValue(document_, a->get(i), path_ + "[" + std::to_string(i) + "]"));
  return elements;
}

std::vector<double> TomlValue::numbers(std::optional<std::size_t> length, double lo, double hi) const {
  const std::string expected = length ? "a list of " + std::to_string(*length) + " numbers" : "a list of numbers";
  if (kind() != Kind::Array) fail("must be " + expected + ", not " + kindText(kind()));
  const std::vector<TomlValue> elements = array();
  if (length && elements.size() != *length)
    fail("must be " + expected + "; it has " + std::to_string(elements.size()));
  std::vector<double> out;
  for (const TomlValue& e : elements) out.push_back(e.number(lo, hi));
  return out;
}

TomlTable TomlValue::table() const {
  const toml::table* t = nodeOf(node_).as_table();
  if (!t) fail("must be a table, not " + kindText(kind()));
  return TomlTable(document_, t, path_);
}

// ---- TomlTable

TomlTable::TomlTable(std::shared_ptr<const Document> document, const void* table, std::string path)
    : document_(std::move(document)), table_(table), path_(std::move(path)) {}

int TomlTable::line() const { return lineOf(tableOf(table_)); }
const std::string& TomlTable::source() const { return document_->source; }

std::string TomlTable::keyPath(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

void TomlTable::fail(const std::string& message) const {
  throw TomlInputError(tomlErrorText(source(), line(), path_, message));
}

void TomlTable::failAt(const std::string& key, const std::string& message) const {
  if (const std::optional<TomlValue> v = find(key)) v->fail(message);
  throw TomlInputError(tomlErrorText(source(), line(), keyPath(key), message));
}

void TomlTable::allowOnly(const std::vector<std::string>& valid_keys) const {
  const toml::key* first_unknown = nullptr;
  const auto position = [](const toml::key& k) { return std::make_tuple(k.source().begin.line, k.source().begin.column); };
  for (const auto& [k, v] : tableOf(table_)) {
    if (std::find(valid_keys.begin(), valid_keys.end(), k.str()) != valid_keys.end()) continue;
    if (!first_unknown || position(k) < position(*first_unknown)) first_unknown = &k;
  }
  if (first_unknown) {
    const std::string key(first_unknown->str());
    failAt(key, unknownKeyMessage(key, valid_keys));
  }
}

bool TomlTable::has(const std::string& key) const { return tableOf(table_).contains(key); }
bool TomlTable::empty() const { return tableOf(table_).empty(); }

std::vector<std::pair<std::string, TomlValue>> TomlTable::entries() const {
  std::vector<std::pair<std::string, TomlValue>> out;
  for (const auto& [k, v] : tableOf(table_)) {
    const std::string key(k.str());
    out.emplace_back(key, TomlValue(document_, &v, keyPath(key)));
  }
  return out;
}

std::optional<TomlValue> TomlTable::find(const std::string& key) const {
  const toml::node* n = tableOf(table_).get(key);
  if (!n) return std::nullopt;
  return TomlValue(document_, n, keyPath(key));
}

TomlValue TomlTable::value(const std::string& key) const {
  std::optional<TomlValue> v = find(key);
  if (!v) failAt(key, "missing");
  return *v;
}

double TomlTable::number(const std::string& key, double lo, double hi, LowerBound lower) const {
  return value(key).number(lo, hi, lower);
}
std::int64_t TomlTable::integer(const std::string& key, std::int64_t lo, std::int64_t hi) const {
  return value(key).integer(lo, hi);
}
bool TomlTable::boolean(const std::string& key) const { return value(key).boolean(); }
std::string TomlTable::string(const std::string& key) const { return value(key).string(); }
std::vector<double> TomlTable::numbers(const std::string& key, std::optional<std::size_t> length, double lo,
                                       double hi) const {
  return value(key).numbers(length, lo, hi);
}

TomlTable TomlTable::table(const std::string& key) const {
  if (!has(key)) failAt(key, "missing table");
  return value(key).table();
}

std::optional<TomlTable> TomlTable::findTable(const std::string& key) const {
  if (!has(key)) return std::nullopt;
  return value(key).table();
}

std::vector<TomlTable> TomlTable::tables(const std::string& key) const {
  const std::string expected = "an array of tables [[" + key + "]]";
  if (!has(key)) failAt(key, "missing: " + expected);
  const TomlValue v = value(key);
  if (v.kind() != TomlValue::Kind::Array) v.fail("must be " + expected + ", not " + kindText(v.kind()));
  std::vector<TomlTable> out;
  for (const TomlValue& element : v.array()) {
    if (element.kind() != TomlValue::Kind::Table) element.fail("must be a table: " + key + " is " + expected);
    out.push_back(element.table());
  }
  return out;
}

// ---- Reading

namespace {

// A lexical pass over the text before toml++ sees it: toml++ bounds the nesting of arrays and
// inline tables (256) but not of dotted keys and table headers, and a key of some 40 000 parts
// (80 kB) overflows its stack in every reader. Counted here: the parts of every key and table
// header (dots outside quotes), the nesting of arrays and inline tables inside values, the length
// of every line and the number of keys. Strings (basic, literal, multi-line) and comments are
// skipped; anything malformed is left for toml++ to report.
class TomlBoundsScan {
 public:
  TomlBoundsScan(const std::string& text, const std::string& source) : t_(text), source_(source) {}

  void run() {
    while (i_ < t_.size()) {
      const char c = t_[i_];
      if (c == '\n') {
        endLine();
        ++i_;
        if (nest_.empty()) expect_key_ = true;
      } else if (c == ' ' || c == '\t' || c == '\r') {
        ++i_;
      } else if (c == '#') {
        while (i_ < t_.size() && t_[i_] != '\n') ++i_;
      } else if (expect_key_) {
        key(c);
      } else {
        value(c);
      }
    }
    endLine();
  }

 private:
  void fail(const std::string& what) const {
    throw TomlInputError(source_ + ":" + std::to_string(line_) + ": " + what);
  }

  void endLine() {
    const std::size_t length = i_ - line_start_;
    if (length > kMaxTomlLineBytes)
      fail("a line of " + std::to_string(length) + " bytes; at most " + std::to_string(kMaxTomlLineBytes) +
           " are read");
    ++line_;
    line_start_ = i_ + 1;
  }

  // A key of a key/value pair, or a table header at a statement's start.
  void key(char c) {
    if (c == '}' && !nest_.empty() && nest_.back() == '{') {  // the empty inline table {}
      nest_.pop_back();
      expect_key_ = false;
      ++i_;
      return;
    }
    const bool header = c == '[' && nest_.empty();
    if (header) {
      ++i_;
      if (i_ < t_.size() && t_[i_] == '[') ++i_;
    }
    const int parts = keyParts(header ? ']' : '=');
    if (parts > kMaxTomlKeyParts)
      fail(std::string(header ? "a table header" : "a key") + " of " + std::to_string(parts) +
           " dotted parts; at most " + std::to_string(kMaxTomlKeyParts) + " are read");
    if (header) {
      while (i_ < t_.size() && t_[i_] != '\n') ++i_;  // the closing brackets and a comment
      return;
    }
    if (++keys_ > kMaxTomlKeys) fail("more than " + std::to_string(kMaxTomlKeys) + " keys; at most that many are read");
    if (i_ < t_.size() && t_[i_] == '=') ++i_;
    expect_key_ = false;
  }

  // The dotted parts of a key up to `end` on this line, quoted parts counted as one.
  int keyParts(char end) {
    int parts = 1;
    while (i_ < t_.size() && t_[i_] != end && t_[i_] != '\n') {
      if (t_[i_] == '"' || t_[i_] == '\'') {
        skipString();
        continue;
      }
      if (t_[i_] == '.') ++parts;
      ++i_;
    }
    return parts;
  }

  void value(char c) {
    if (c == '"' || c == '\'') {
      skipString();
      return;
    }
    if (c == '[' || c == '{') {
      nest_.push_back(c);
      if (static_cast<int>(nest_.size()) > kMaxTomlNesting)
        fail("arrays and inline tables nested " + std::to_string(nest_.size()) + " deep; at most " +
             std::to_string(kMaxTomlNesting) + " are read");
      expect_key_ = c == '{';
    } else if (c == ']' || c == '}') {
      if (!nest_.empty()) nest_.pop_back();
    } else if (c == ',') {
      expect_key_ = !nest_.empty() && nest_.back() == '{';
    }
    ++i_;
  }

  // A string from its opening quote to after its closing one (three for a multi-line string);
  // an unterminated one ends at the line's end (toml++ reports it).
  void skipString() {
    const char q = t_[i_];
    const bool multi = i_ + 2 < t_.size() && t_[i_ + 1] == q && t_[i_ + 2] == q;
    i_ += multi ? 3 : 1;
    while (i_ < t_.size()) {
      const char c = t_[i_];
      if (c == '\\' && q == '"') {
        if (i_ + 1 < t_.size() && t_[i_ + 1] == '\n') {
          ++i_;
          endLine();
        }
        i_ += 2;
        continue;
      }
      if (c == '\n') {
        if (!multi) return;
        endLine();
      } else if (c == q && (!multi || (i_ + 2 < t_.size() && t_[i_ + 1] == q && t_[i_ + 2] == q))) {
        i_ += multi ? 3 : 1;
        while (multi && i_ < t_.size() && t_[i_] == q) ++i_;  // up to two quotes of the content
        return;
      }
      ++i_;
    }
  }

  const std::string& t_;
  const std::string& source_;
  std::size_t i_ = 0, line_start_ = 0;
  long line_ = 1, keys_ = 0;
  std::vector<char> nest_;  // '[' or '{' inside a value
  bool expect_key_ = true;
};

}  // namespace

TomlTable parseToml(const std::string& text, const std::string& source) {
  TomlBoundsScan(text, source).run();
  auto document = std::make_shared<Document>();
  document->source = source;
  try {
    document->root = toml::parse(std::string_view(text), std::string_view(source));
  } catch (const toml::parse_error& e) {
    std::ostringstream os;
    os << source << ":" << e.source().begin.line << ":" << e.source().begin.column
       << ": not valid TOML: " << e.description();
    throw TomlInputError(os.str());
  }
  const void* root = &document->root;
  return TomlTable(std::move(document), root, "");
}

std::optional<TomlTable> readTomlFile(const std::string& path) {
  std::optional<std::string> text;
  try {
    text = readConfigurationFile(path);
  } catch (const TextFileError& e) {
    throw TomlInputError(e.what());
  }
  if (!text) return std::nullopt;
  return parseToml(*text, path);
}

}  // namespace biped

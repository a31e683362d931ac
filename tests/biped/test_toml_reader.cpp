// The TOML reading layer (biped/support/toml_reader.hpp): every refusal as SOURCE:LINE: KEY.PATH:
// message, at the offending value's line, with the full key path; typed values; strict keys.
#include "biped/support/toml_reader.hpp"

#include <catch2/catch.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>

using namespace biped;

namespace {

template <class F>
std::string messageOf(F&& f) {
  try {
    f();
  } catch (const TomlInputError& e) {
    return e.what();
  }
  FAIL("no TomlInputError");
  return "";
}

const std::string kRobotLike = R"(name = "walker"
gravity = 9.81

[links.torso]
mass_nominal = 49
length = [0.8]

[[joints]]
name = "contact"
limits = [0, 2]

[[joints]]
name = "hip"
limits = [-1, "2"]
count = 2.5
)";

}  // namespace

TEST_CASE("toml reader: a wrong value is refused at its own line, with its full key path") {
  const TomlTable root = parseToml(kRobotLike, "walker.toml");
  const TomlTable torso = root.table("links").table("torso");
  CHECK(torso.path() == "links.torso");
  CHECK(messageOf([&] { torso.number("length"); }) == "walker.toml:6: links.torso.length: must be a number, not an array");
  CHECK(messageOf([&] { root.number("gravity", 0.0, 5.0); }) == "walker.toml:2: gravity = 9.81 is out of range; valid: [0, 5]");
  CHECK(messageOf([&] { torso.number("mass_nominal", 0.0, 10.0, LowerBound::Exclusive); }) ==
        "walker.toml:5: links.torso.mass_nominal = 49 is out of range; valid: (0, 10]");
  CHECK(messageOf([&] { root.string("gravity"); }) == "walker.toml:2: gravity: must be a string, not a floating-point number");
  CHECK(messageOf([&] { root.boolean("name"); }) == "walker.toml:1: name: must be a boolean: true or false, not a string");
  CHECK(torso.number("mass_nominal") == 49.0);  // an integer is a number
}

TEST_CASE("toml reader: a missing key is refused at the line of the table that should hold it") {
  const TomlTable root = parseToml(kRobotLike, "walker.toml");
  CHECK(messageOf([&] { root.table("links").table("torso").number("inertia"); }) ==
        "walker.toml:4: links.torso.inertia: missing");
  CHECK(messageOf([&] { root.tables("joints")[1].string("parent"); }) == "walker.toml:12: joints[1].parent: missing");
  CHECK(messageOf([&] { root.table("contacts"); }) == "walker.toml:1: contacts: missing table");
  CHECK(messageOf([&] { root.tables("feet"); }) == "walker.toml:1: feet: missing: an array of tables [[feet]]");
  CHECK(messageOf([&] { root.table("links").failAt("torso", "is not enough"); }) ==
        "walker.toml:4: links.torso: is not enough");
}

TEST_CASE("toml reader: arrays of tables and lists name each element by index") {
  const TomlTable root = parseToml(kRobotLike, "walker.toml");
  const std::vector<TomlTable> joints = root.tables("joints");
  REQUIRE(joints.size() == 2);
  CHECK(joints[0].path() == "joints[0]");
  CHECK(joints[0].numbers("limits", 2) == std::vector<double>{0.0, 2.0});
  CHECK(messageOf([&] { joints[1].numbers("limits", 2); }) ==
        "walker.toml:14: joints[1].limits[1]: must be a number, not a string");
  CHECK(messageOf([&] { joints[0].numbers("limits", 3); }) ==
        "walker.toml:10: joints[0].limits: must be a list of 3 numbers; it has 2");
  CHECK(messageOf([&] { joints[0].numbers("limits", std::nullopt, 1.0, 5.0); }) ==
        "walker.toml:10: joints[0].limits[0] = 0 is out of range; valid: [1, 5]");
  CHECK(messageOf([&] { root.tables("name"); }) == "walker.toml:1: name: must be an array of tables [[name]], not a string");
  CHECK(messageOf([&] { root.value("gravity").array(); }) ==
        "walker.toml:2: gravity: must be an array, not a floating-point number");
}

TEST_CASE("toml reader: an integer is a whole number in range, which 2.5 is not") {
  const TomlTable root = parseToml("degree = 5\nwhole = 6.0\ncount = 2.5\nbig = 99\nlist = [5]\n", "d.toml");
  CHECK(root.integer("degree", 3, 12) == 5);
  CHECK(root.integer("whole", 3, 12) == 6);
  CHECK(messageOf([&] { root.integer("count", 0, 10); }) == "d.toml:3: count = 2.5 is not an integer; valid: integer in [0, 10]");
  CHECK(messageOf([&] { root.integer("big", 3, 12); }) == "d.toml:4: big = 99 is out of range; valid: [3, 12]");
  CHECK(messageOf([&] { root.integer("list", 3, 12); }) == "d.toml:5: list: must be an integer, not an array");
  CHECK(messageOf([&] { parseToml("n = \"five\"\n", "d.toml").integer("n", 3, 12); }) ==
        "d.toml:1: n: must be an integer, not a string");
}

TEST_CASE("toml reader: numbers are finite") {
  const TomlTable root = parseToml("a = inf\nb = nan\n", "f.toml");
  CHECK(messageOf([&] { root.number("a"); }) == "f.toml:1: a = inf is not finite; valid: any finite number");
  CHECK(messageOf([&] { root.number("b", 0.0, 1.0); }) == "f.toml:2: b = nan is not finite; valid: [0, 1]");
}

TEST_CASE("toml reader: strict keys list the valid keys and suggest a near one") {
  const TomlTable root = parseToml("alpha = 1\n\n[solver]\nname = \"x\"\nstatsu = \"ok\"\nzzz = 1\n", "s.toml");
  CHECK_NOTHROW(root.allowOnly({"alpha", "solver"}));
  // The first unknown key of the text, not of the alphabet; the suggestion ignores letter case.
  CHECK(messageOf([&] { root.table("solver").allowOnly({"name", "status"}); }) ==
        "s.toml:5: solver.statsu: unknown key; valid keys here: name, status; did you mean 'status'?");
  CHECK(messageOf([&] { root.allowOnly({"ALPHA", "beta"}); }) ==
        "s.toml:1: alpha: unknown key; valid keys here: ALPHA, beta; did you mean 'ALPHA'?");
  // Nothing within edit distance 2: no suggestion.
  CHECK(messageOf([&] { root.allowOnly({"solver"}); }) == "s.toml:1: alpha: unknown key; valid keys here: solver");
  CHECK(unknownKeyMessage("lenght", {"com", "length", "mass"}) ==
        "unknown key; valid keys here: com, length, mass; did you mean 'length'?");
  CHECK(unknownKeyMessage("alhpa", {"alpha", "beta"}) == "unknown key; valid keys here: alpha, beta; did you mean 'alpha'?");
  CHECK(unknownKeyMessage("gamma", {"alpha", "beta"}) == "unknown key; valid keys here: alpha, beta");
}

TEST_CASE("toml reader: text that is not TOML is refused with its line and column") {
  // toml++'s description follows the position.
  CHECK_THAT(messageOf([] { parseToml("a = 1\nb = = 2\n", "bad.toml"); }),
             Catch::StartsWith("bad.toml:2:5: not valid TOML: Error while parsing value"));
  CHECK_THAT(messageOf([] { parseToml("a = 1\n\na = 2\n", "bad.toml"); }),
             Catch::StartsWith("bad.toml:3:") && Catch::Contains("not valid TOML: ") && Catch::Contains("redefine"));
}

TEST_CASE("toml reader: optional tables and values, entries, and the file guards") {
  const TomlTable root = parseToml("x = 1\n[t]\ny = \"a\"\n", "o.toml");
  CHECK_FALSE(root.find("z").has_value());
  CHECK_FALSE(root.findTable("u").has_value());
  REQUIRE(root.findTable("t").has_value());
  CHECK(root.findTable("t")->string("y") == "a");
  CHECK(messageOf([&] { root.findTable("x"); }) == "o.toml:1: x: must be a table, not an integer");
  const auto entries = root.entries();
  REQUIRE(entries.size() == 2);
  CHECK(entries[0].first == "t");
  CHECK(entries[1].second.path() == "x");
  CHECK(entries[1].second.kind() == TomlValue::Kind::Integer);
  // A view keeps its file alive: the root of a temporary parse is still readable.
  const TomlValue y = parseToml("[t]\ny = 3\n", "v.toml").table("t").value("y");
  CHECK(y.number() == 3.0);
  CHECK(y.line() == 2);

  CHECK_FALSE(readTomlFile("/nonexistent/file.toml").has_value());
  CHECK_THROWS_AS(readTomlFile("/dev/null"), TomlInputError);  // not a regular file
  const std::string path = (std::filesystem::temp_directory_path() / "biped_toml_reader_test.toml").string();
  std::ofstream(path) << "k = [1, 2]\n";
  CHECK(messageOf([&] { readTomlFile(path)->number("k"); }) == path + ":1: k: must be a number, not an array");
  std::remove(path.c_str());
}

TEST_CASE("toml reader: a reader keeps its own exception type") {
  struct ReaderError : std::runtime_error {
    using std::runtime_error::runtime_error;
  };
  CHECK_THROWS_MATCHES(withTomlErrorsAs<ReaderError>([] { return parseToml("a = [1]\n", "r.toml").number("a"); }),
                       ReaderError, Catch::Message("r.toml:1: a: must be a number, not an array"));
  CHECK(withTomlErrorsAs<ReaderError>([] { return parseToml("a = 2\n", "r.toml").number("a"); }) == 2.0);
  CHECK(tomlErrorText("f.toml", 0, "mirror.links", "no pair") == "f.toml: mirror.links: no pair");
  CHECK(tomlErrorText("f.toml", 3, "", "whole file") == "f.toml:3: whole file");
}

namespace {

std::string dotted(int parts, const std::string& name = "a") {
  std::string key = name;
  for (int k = 1; k < parts; ++k) key += "." + name;
  return key;
}

std::string nested(char open, char close, int depth, const std::string& inside) {
  return std::string(depth, open) + inside + std::string(depth, close);
}

// An inline table in `depth` levels: { k = { k = ... { k = 1 } ... } }.
std::string nestedTables(int depth) {
  std::string text = "1";
  for (int k = 0; k < depth; ++k) text = "{ k = " + text + " }";
  return text;
}

}  // namespace

TEST_CASE("toml reader: keys, headers and nesting are bounded before toml++ parses, refused at their line") {
  // 40 000 dotted parts (80 kB) overflowed toml++'s stack in every reader; 64 are read.
  CHECK(messageOf([] { parseToml(dotted(40000) + " = 1\n", "bad.toml"); }) ==
        "bad.toml:1: a key of 40000 dotted parts; at most 64 are read");
  CHECK(messageOf([] { parseToml("x = 1\n\n[" + dotted(100000) + "]\n", "bad.toml"); }) ==
        "bad.toml:3: a table header of 100000 dotted parts; at most 64 are read");
  CHECK(messageOf([] { parseToml("[[" + dotted(65) + "]]\n", "bad.toml"); }) ==
        "bad.toml:1: a table header of 65 dotted parts; at most 64 are read");
  CHECK(messageOf([] { parseToml("t = { b = 2, " + dotted(65) + " = 1 }\n", "bad.toml"); }) ==
        "bad.toml:1: a key of 65 dotted parts; at most 64 are read");
  CHECK(messageOf([] { parseToml("v = " + nested('[', ']', 65, "1") + "\n", "bad.toml"); }) ==
        "bad.toml:1: arrays and inline tables nested 65 deep; at most 64 are read");
  CHECK(messageOf([] { parseToml("v = [" + nestedTables(64) + "]\n", "bad.toml"); }) ==
        "bad.toml:1: arrays and inline tables nested 65 deep; at most 64 are read");
  std::string many;
  for (long k = 0; k <= kMaxTomlKeys; ++k) many += "k=1\n";
  CHECK(messageOf([&] { parseToml(many, "bad.toml"); }) ==
        "bad.toml:" + std::to_string(kMaxTomlKeys + 1) + ": more than " + std::to_string(kMaxTomlKeys) +
            " keys; at most that many are read");
  CHECK(messageOf([] { parseToml("x = \"" + std::string(kMaxTomlLineBytes, 'y') + "\"\n", "bad.toml"); }) ==
        "bad.toml:1: a line of " + std::to_string(kMaxTomlLineBytes + 6) + " bytes; at most " +
            std::to_string(kMaxTomlLineBytes) + " are read");
  // At the bounds, and dots that are not key parts: in quoted keys, strings, multi-line strings
  // (their lines counted), comments and values.
  const std::string fine = dotted(64) + " = 1\n"                                                  // 1
                           "[" + dotted(64, "b") + "]\n"                                           // 2
                           "\"" + dotted(100) + "\" = 2.5\n"                                       // 3
                           "s = \"" + dotted(100) + "\"   # " + dotted(100) + "\n"                 // 4
                           "m = \"\"\"\n" + dotted(100) + " = 1\n[" + dotted(100) + "]\n\"\"\"\n"  // 5-8
                           "l = '''\n" + dotted(100) + "'''\n"                                     // 9-10
                           "e = \"\\\"" + dotted(100) + "\"\n"                                     // 11
                           "v = " + nested('[', ']', 64, "1") + "\n"                               // 12
                           "t = { " + dotted(64, "c") + " = { d = [1, 2] }, e = 'x.y' }\n"         // 13
                           "w = [" + nestedTables(63) + ", {}]\n";                                 // 14
  const TomlTable root = parseToml(fine, "fine.toml");
  CHECK(root.has("a"));
  CHECK(root.has("b"));
  CHECK(messageOf([&] { parseToml(fine + dotted(65, "z") + " = 1\n", "fine.toml"); }) ==
        "fine.toml:15: a key of 65 dotted parts; at most 64 are read");
}

// Sweep files: reading, expanding and validating them, run ids and the fingerprint, shards
// (sweep_file.hpp).
#include "experiments/batch/sweep_file.hpp"

#include "biped/support/data_directory.hpp"
#include "biped/support/number_text.hpp"
#include "biped/support/text_file.hpp"

#include "biped/support/toml_reader.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <filesystem>
#include <map>
#include <optional>
#include <random>
#include <set>
#include <sstream>

namespace biped {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

namespace {

constexpr std::size_t kMaxRuns = 1000000;

std::string fnv1a64Hex(const std::string& text, int hex_digits) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char buffer[17];
  std::snprintf(buffer, sizeof buffer, "%016llx", static_cast<unsigned long long>(h));
  return std::string(buffer).substr(16 - hex_digits);
}

// A TOML value as JSON: what the rows keep, and what the scenario applies by its key's type.
json jsonOf(const TomlValue& v) {
  switch (v.kind()) {
    case TomlValue::Kind::String: return v.string();
    case TomlValue::Kind::Integer:
      return v.integer(std::numeric_limits<std::int64_t>::min(), std::numeric_limits<std::int64_t>::max());
    case TomlValue::Kind::Float: return v.number();
    case TomlValue::Kind::Boolean: return v.boolean();
    case TomlValue::Kind::Array: {
      json out = json::array();
      for (const TomlValue& e : v.array()) out.push_back(jsonOf(e));
      return out;
    }
    default: v.fail("must be a number, string, boolean or array (a list-valued parameter)");
  }
}

bool isNameKey(const std::string& key) { return key == "controller" || key == "gait"; }

// A setting as read: the key, its value and where it stands (for messages).
struct Setting {
  std::string key;
  json value;
  TomlValue at;
};

// Nested tables ("gait.steps = 4" without quotes) flatten to dotted keys.
void flattenSettings(const TomlTable& t, const std::string& prefix, std::vector<Setting>& out) {
  for (const auto& [k, v] : t.entries()) {
    if (v.kind() == TomlValue::Kind::Table)
      flattenSettings(v.table(), prefix + k + ".", out);
    else
      out.push_back({prefix + k, jsonOf(v), v});
  }
}

// Checks one setting on its own (key known, value of its type and range); controller.X and gait.X
// are checked when each run is resolved, since they depend on the controller or gait of the run.
void checkSetting(const Scenario& base, const Setting& setting) {
  Scenario probe = base;
  try {
    applyScenarioValue(probe, setting.key, setting.value);
  } catch (const std::exception& e) {
    setting.at.fail(e.what());
  }
}

// An axis as lists of settings, one list per point of the axis.
struct AxisPoints {
  SweepAxis axis;
  std::vector<std::vector<Setting>> points;
  std::vector<json> labels;  // the axis value recorded in the row's parameters
};

std::vector<json> rangeValues(const TomlTable& r) {
  r.allowOnly({"min", "max", "count", "seed", "scale", "integer"});
  const double lo = r.number("min"), hi = r.number("max");
  const auto count = r.integer("count", 1, static_cast<std::int64_t>(kMaxRuns));
  const auto seed = r.integer("seed", 0, std::numeric_limits<std::int64_t>::max());
  const std::string scale = r.has("scale") ? r.string("scale") : "linear";
  const bool integer = r.has("integer") && r.boolean("integer");
  if (!(lo <= hi)) r.failAt("min", "min = " + shortestText(lo) + " > max = " + shortestText(hi) + "; need min <= max");
  if (scale != "linear" && scale != "log") r.failAt("scale", "'" + scale + "' is not valid; valid: linear, log");
  if (scale == "log" && !(lo > 0)) r.failAt("scale", "'log' needs min > 0");
  // integer = true: the values are the whole numbers in [min, max] (a draw is rounded, then kept
  // inside them); none there is an error, and one alone would repeat the same run `count` times.
  const double int_lo = std::ceil(lo), int_hi = std::floor(hi);
  if (integer && int_lo > int_hi)
    r.failAt("integer", "true but [min, max] = [" + shortestText(lo) + ", " + shortestText(hi) +
                            "] contains no integer; give bounds around at least two integers");
  if (integer && int_lo == int_hi && count > 1)
    r.failAt("integer", "true and [min, max] = [" + shortestText(lo) + ", " + shortestText(hi) +
                            "] contains the one integer " + shortestText(int_lo) + ": all " + std::to_string(count) +
                            " runs would be identical; widen the range or write values = [" + shortestText(int_lo) + "]");
  // Uniform in [min, max] (or in log), from the top 53 bits of mt19937_64: the same values on
  // every platform, unlike std::uniform_real_distribution whose algorithm is unspecified.
  std::mt19937_64 rng(static_cast<std::uint64_t>(seed));
  std::vector<json> values;
  for (std::int64_t i = 0; i < count; ++i) {
    const double u = static_cast<double>(rng() >> 11) * 0x1.0p-53;
    double v = scale == "log" ? std::exp(std::log(lo) + u * (std::log(hi) - std::log(lo))) : lo + u * (hi - lo);
    if (integer)
      values.emplace_back(static_cast<long long>(std::clamp(static_cast<double>(std::llround(v)), int_lo, int_hi)));
    else
      values.emplace_back(v);
  }
  return values;
}

// An axis of cases, each setting several keys: cases = [ { value = ..., set = { KEY = VALUE, ... } } ].
void readCases(const TomlTable& t, const Scenario& base, AxisPoints& a) {
  if (t.has("key")) t.failAt("key", "a 'cases' axis sets several keys; give it a 'name', not a 'key'");
  a.axis.name = t.string("name");
  std::set<std::string> keys;
  for (const TomlTable& c : t.tables("cases")) {
    c.allowOnly({"value", "set"});
    a.labels.push_back(jsonOf(c.value("value")));
    const TomlTable set = c.table("set");
    if (set.empty()) set.fail("must be a non-empty table of scenario keys");
    std::vector<Setting> point;
    flattenSettings(set, "", point);
    for (const Setting& s : point) {
      checkSetting(base, s);
      keys.insert(s.key);
    }
    a.points.push_back(std::move(point));
  }
  a.axis.keys.assign(keys.begin(), keys.end());
}

// An axis of one key: values = [...] or a seeded random range = { ... }.
void readValues(const TomlTable& t, const Scenario& base, AxisPoints& a) {
  if (t.has("name")) t.failAt("name", "'name' is for 'cases' axes; this axis is named by its 'key'");
  const std::string key = t.string("key");
  a.axis.name = key;
  a.axis.keys = {key};
  if (const std::optional<TomlTable> r = t.findTable("range")) {
    for (json& v : rangeValues(*r)) {
      checkSetting(base, {key, v, t.value("range")});
      a.labels.push_back(v);
      a.points.push_back({{key, std::move(v), t.value("range")}});
    }
    return;
  }
  const TomlValue list = t.value("values");
  if (list.kind() != TomlValue::Kind::Array) list.fail("must be an array");
  for (const TomlValue& e : list.array()) {
    Setting s{key, jsonOf(e), e};
    checkSetting(base, s);
    a.labels.push_back(s.value);
    a.points.push_back({std::move(s)});
  }
}

AxisPoints readAxis(const TomlTable& t, const Scenario& base) {
  t.allowOnly({"key", "name", "values", "range", "cases"});
  const int kinds = t.has("values") + t.has("range") + t.has("cases");
  if (kinds != 1) t.fail("give exactly one of 'values' (a list), 'range' (a random range) or 'cases'");
  AxisPoints a;
  if (t.has("cases"))
    readCases(t, base, a);
  else
    readValues(t, base, a);
  if (a.points.empty()) t.fail("('" + a.axis.name + "'): empty axis; give at least one value");
  a.axis.size = a.points.size();
  return a;
}

// A path relative to the sweep file, else to the shipped sweeps' folder (a copied shipped sweep
// file keeps working), else to the data folder (biped/support/data_directory.hpp); none existing is
// an error at `at` naming each place looked.
std::string resolvePath(const TomlValue& at, const std::string& relative_to_file) {
  const std::string path = at.string();
  const fs::path p(path);
  if (p.is_absolute()) {
    if (!fs::exists(p)) at.fail("'" + path + "': no such file");
    return path;
  }
  const fs::path& root = dataDirectory();
  const std::vector<std::pair<std::string, fs::path>> candidates = {
      {"beside the sweep file", fs::path(relative_to_file).parent_path() / p},
      {"beside the shipped sweep files", root / "experiments" / "sweeps" / p},
      {"in the data folder", root / p}};
  std::string looked;
  for (const auto& [where, candidate] : candidates) {
    if (fs::exists(candidate)) return candidate.string();
    looked += (looked.empty() ? "" : ", ") + where + " (" + candidate.lexically_normal().string() + ")";
  }
  at.fail("'" + path + "': no such file; looked " + looked + "; give a path relative to one of these, or an absolute one");
}

// The base scenario: base.scenario (the paper's by default) with base.set applied, names first
// (choosing a controller or gait resets its parameters).
Scenario readBase(const TomlTable& root, const std::string& path) {
  std::string scenario_path = paperScenarioPath();
  std::vector<Setting> settings;
  std::optional<TomlTable> base = root.findTable("base");
  if (base) {
    base->allowOnly({"scenario", "set"});
    if (base->has("scenario")) scenario_path = resolvePath(base->value("scenario"), path);
    if (base->has("set")) flattenSettings(base->table("set"), "", settings);
  }
  Scenario scenario;
  try {
    scenario = loadScenario(scenario_path);
  } catch (const std::exception& e) {
    base->failAt("scenario", e.what());
  }
  std::stable_partition(settings.begin(), settings.end(), [](const Setting& s) { return isNameKey(s.key); });
  for (const Setting& s : settings) {
    try {
      applyScenarioValue(scenario, s.key, s.value);
    } catch (const std::exception& e) {
      s.at.fail(e.what());
    }
  }
  return scenario;
}

std::vector<AxisPoints> readAxes(const TomlTable& root, const Scenario& base) {
  std::vector<AxisPoints> axes;
  if (!root.has("axis")) return axes;
  std::set<std::string> seen;
  for (const TomlTable& t : root.tables("axis")) {
    AxisPoints a = readAxis(t, base);
    for (const auto& k : a.axis.keys) {
      if (k == "robot")
        t.fail("key 'robot' cannot be an axis: the controllers' gains are per robot; sweep each robot in a sweep file "
               "of its own (base.set robot = ...)");
      if (!seen.insert(k).second) t.fail("key '" + k + "' is set by an earlier axis too");
    }
    if (!seen.insert("axis name " + a.axis.name).second) t.fail("axis name '" + a.axis.name + "' is used twice");
    axes.push_back(std::move(a));
  }
  return axes;
}

// Run `index` of the Cartesian product, the last axis varying fastest (nested loops in file order);
// `at` holds each axis's point for it.
SweepRun expandRun(const std::vector<AxisPoints>& axes, const std::vector<std::size_t>& at, std::size_t index,
                   const Scenario& base, Session& session, const std::string& path) {
  SweepRun run;
  run.index = index;
  run.parameters = json::object();
  for (std::size_t a = 0; a < axes.size(); ++a) {
    const auto& point = axes[a].points[at[a]];
    if (axes[a].axis.keys.size() != 1 || point.size() != 1) run.parameters[axes[a].axis.name] = axes[a].labels[at[a]];
    for (const Setting& s : point) {
      run.parameters[s.key] = s.value;
      run.settings.emplace_back(s.key, s.value);
    }
  }
  // Names first: choosing a controller or gait resets its parameters.
  std::stable_partition(run.settings.begin(), run.settings.end(), [](const auto& kv) { return isNameKey(kv.first); });
  run.scenario = base;
  std::string described;
  for (const auto& [k, v] : run.settings) described += (described.empty() ? "" : ", ") + k + "=" + v.dump();
  try {
    for (const auto& [k, v] : run.settings) applyScenarioValue(run.scenario, k, v);
    run.configuration = session.configuration(run.scenario);
  } catch (const std::exception& e) {
    throw SweepError(path + ": run " + std::to_string(index) + " (" + described + "): " + e.what());
  }
  return run;
}

}  // namespace

Sweep loadSweep(const std::string& path, Session& session) {
  Sweep sweep;
  sweep.path = path;
  std::vector<AxisPoints> axes;
  withTomlErrorsAs<SweepError>([&] {
    std::optional<std::string> text = readConfigurationFile(path);
    if (!text) throw TomlInputError(path + ": cannot read the sweep file");
    sweep.text = std::move(*text);
    const TomlTable root = parseToml(sweep.text, path);
    root.allowOnly({"description", "base", "axis"});
    if (root.has("description")) root.string("description");
    sweep.base = readBase(root, path);
    axes = readAxes(root, sweep.base);
  });
  sweep.base.simulation.keep_samples = false;
  try {
    sweep.base_configuration = session.configuration(sweep.base);
  } catch (const std::exception& e) {
    throw SweepError(path + ": base scenario: " + e.what());
  }
  std::size_t total = 1;
  for (const auto& a : axes) {
    if (total > kMaxRuns / a.points.size())
      throw SweepError(path + ": the axes expand to more than " + std::to_string(kMaxRuns) + " runs");
    total *= a.points.size();
    sweep.axes.push_back(a.axis);
  }
  std::string all_ids;
  std::vector<std::size_t> at(axes.size(), 0);
  const std::size_t index_digits = std::max<std::size_t>(5, std::to_string(total - 1).size());
  for (std::size_t index = 0; index < total; ++index) {
    SweepRun run = expandRun(axes, at, index, sweep.base, session, path);
    const std::string number = std::to_string(index);
    run.id = std::string(index_digits - number.size(), '0') + number + "-" + fnv1a64Hex(run.configuration.dump(), 8);
    all_ids += run.id + "\n";
    sweep.runs.push_back(std::move(run));
    for (std::size_t a = axes.size(); a-- > 0;) {
      if (++at[a] < axes[a].points.size()) break;
      at[a] = 0;
    }
  }
  sweep.fingerprint = fnv1a64Hex(all_ids, 16);
  return sweep;
}

Shard parseShard(const std::string& text) {
  const auto slash = text.find('/');
  auto bad = [&] {
    return SweepError("--shard '" + text + "': expected I/N with 1 <= I <= N (1-based, e.g. 1/4 .. 4/4)");
  };
  if (slash == std::string::npos) throw bad();
  auto parse = [&](const std::string& part) {
    if (part.empty() || part.find_first_not_of("0123456789") != std::string::npos || part.size() > 9) throw bad();
    return static_cast<std::size_t>(std::stoul(part));
  };
  Shard s{parse(text.substr(0, slash)), parse(text.substr(slash + 1))};
  if (s.count < 1 || s.index < 1 || s.index > s.count) throw bad();
  return s;
}

bool inShard(std::size_t run_index, const Shard& shard) { return run_index % shard.count == shard.index - 1; }

}  // namespace biped

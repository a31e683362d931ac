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
#include <vector>

namespace biped {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

namespace {

// FNV-1a, 64 bits, fed piece by piece.
class Fnv1a64 {
 public:
  Fnv1a64& add(const std::string& text) {
    for (unsigned char c : text) {
      h_ ^= c;
      h_ *= 1099511628211ull;
    }
    return *this;
  }
  std::string hex(int digits) const {
    char buffer[17];
    std::snprintf(buffer, sizeof buffer, "%016llx", static_cast<unsigned long long>(h_));
    return std::string(buffer).substr(16 - digits);
  }

 private:
  std::uint64_t h_ = 1469598103934665603ull;
};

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

// Checks one setting on its own (key known, value of its type and range) by applying it to
// `probe` (a copy of the base, reused for the values of one key); controller.X and gait.X are
// checked when configurations are resolved, since they depend on the controller or gait of the run.
void checkSetting(Scenario& probe, const Setting& setting) {
  try {
    applyScenarioValue(probe, setting.key, setting.value);
  } catch (const std::exception& e) {
    setting.at.fail(e.what());
  }
}

std::vector<std::pair<std::string, json>> keyValues(const std::vector<Setting>& settings) {
  std::vector<std::pair<std::string, json>> out;
  for (const Setting& s : settings) out.emplace_back(s.key, s.value);
  return out;
}

std::vector<json> rangeValues(const TomlTable& r) {
  r.allowOnly({"min", "max", "count", "seed", "scale", "integer"});
  const double lo = r.number("min"), hi = r.number("max");
  const auto count = r.integer("count", 1, static_cast<std::int64_t>(kMaxSweepRuns));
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
void readCases(const TomlTable& t, const Scenario& base, SweepAxis& a) {
  if (t.has("key")) t.failAt("key", "a 'cases' axis sets several keys; give it a 'name', not a 'key'");
  a.name = t.string("name");
  std::set<std::string> keys;
  for (const TomlTable& c : t.tables("cases")) {
    c.allowOnly({"value", "set"});
    a.labels.push_back(jsonOf(c.value("value")));
    const TomlTable set = c.table("set");
    if (set.empty()) set.fail("must be a non-empty table of scenario keys");
    std::vector<Setting> point;
    flattenSettings(set, "", point);
    Scenario probe = base;
    for (const Setting& s : point) {
      checkSetting(probe, s);
      keys.insert(s.key);
    }
    a.cases.push_back(keyValues(point));
  }
  a.keys.assign(keys.begin(), keys.end());
}

// An axis of one key: values = [...] or a seeded random range = { ... }.
void readValues(const TomlTable& t, const Scenario& base, SweepAxis& a) {
  if (t.has("name")) t.failAt("name", "'name' is for 'cases' axes; this axis is named by its 'key'");
  const std::string key = t.string("key");
  a.name = key;
  a.keys = {key};
  Scenario probe = base;
  if (const std::optional<TomlTable> r = t.findTable("range")) {
    const TomlValue at = t.value("range");
    a.labels = rangeValues(*r);
    for (const json& v : a.labels) checkSetting(probe, {key, v, at});
    return;
  }
  const TomlValue list = t.value("values");
  if (list.kind() != TomlValue::Kind::Array) list.fail("must be an array");
  for (const TomlValue& e : list.array()) {
    Setting s{key, jsonOf(e), e};
    checkSetting(probe, s);
    a.labels.push_back(s.value);
  }
}

SweepAxis readAxis(const TomlTable& t, const Scenario& base) {
  t.allowOnly({"key", "name", "values", "range", "cases"});
  const int kinds = t.has("values") + t.has("range") + t.has("cases");
  if (kinds != 1) t.fail("give exactly one of 'values' (a list), 'range' (a random range) or 'cases'");
  SweepAxis axis;
  if (t.has("cases"))
    readCases(t, base, axis);
  else
    readValues(t, base, axis);
  if (axis.labels.empty()) t.fail("('" + axis.name + "'): empty axis; give at least one value");
  axis.size = axis.labels.size();
  return axis;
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

std::vector<SweepAxis> readAxes(const TomlTable& root, const Scenario& base) {
  std::vector<SweepAxis> axes;
  if (!root.has("axis")) return axes;
  std::set<std::string> seen;
  for (const TomlTable& t : root.tables("axis")) {
    SweepAxis a = readAxis(t, base);
    for (const auto& k : a.keys) {
      if (k == "robot")
        t.fail("key 'robot' cannot be an axis: the controllers' gains are per robot; sweep each robot in a sweep file "
               "of its own (base.set robot = ...)");
      if (!seen.insert(k).second) t.fail("key '" + k + "' is set by an earlier axis too");
    }
    if (!seen.insert("axis name " + a.name).second) t.fail("axis name '" + a.name + "' is used twice");
    axes.push_back(std::move(a));
  }
  return axes;
}

using Settings = std::vector<std::pair<std::string, json>>;

// The settings of point `p` of `axis`, appended to `settings`; its value recorded in `parameters`.
void addPoint(const SweepAxis& axis, std::size_t p, Settings& settings, json& parameters) {
  if (axis.cases.empty()) {
    parameters[axis.keys.front()] = axis.labels[p];
    settings.emplace_back(axis.keys.front(), axis.labels[p]);
    return;
  }
  const Settings& point = axis.cases[p];
  if (axis.keys.size() != 1 || point.size() != 1) parameters[axis.name] = axis.labels[p];
  for (const auto& [key, value] : point) {
    parameters[key] = value;
    settings.emplace_back(key, value);
  }
}

std::string describe(const Settings& settings) {
  std::string described;
  for (const auto& [k, v] : settings) described += (described.empty() ? "" : ", ") + k + "=" + v.dump();
  return described;
}

// The base with `settings` applied, names first (choosing a controller or gait resets its
// parameters).
void applySettings(const Scenario& base, Settings settings, Scenario& scenario) {
  std::stable_partition(settings.begin(), settings.end(), [](const auto& kv) { return isNameKey(kv.first); });
  scenario = base;
  for (const auto& [k, v] : settings) applyScenarioValue(scenario, k, v);
}

// What the registries resolve for a scenario, as one text to hash.
std::string resolvedText(const Scenario& scenario, Session& session) {
  const Session::ResolvedParameterText p = session.resolvedParameters(scenario);
  std::string text = scenario.controller;
  for (const auto& [k, v] : p.controller) text += "|" + k + "=" + v;
  text += "\n" + scenario.gait;
  for (const auto& [k, v] : p.gait) text += "|" + k + "=" + v;
  return text;
}

bool setsNames(const SweepAxis& axis) {
  return std::any_of(axis.keys.begin(), axis.keys.end(), isNameKey);
}
bool setsParameters(const SweepAxis& axis) {
  return std::any_of(axis.keys.begin(), axis.keys.end(), [](const std::string& k) {
    return k.rfind("controller.", 0) == 0 || k.rfind("gait.", 0) == 0;
  });
}

// A key axis's point p of a controller or gait parameter, checked against that one parameter's
// declaration for the controller or gait of `scenario` (what resolving the whole set would do
// for it, in a microsecond); false when the parameter is not declared there (the caller resolves
// the whole set, which says so).
bool checkedAgainstDeclaration(const SweepAxis& axis, std::size_t p, const Scenario& scenario, Session& session,
                               Scenario& probe, Fnv1a64& hash) {
  const std::string& key = axis.keys.front();
  const bool controller = key.rfind("controller.", 0) == 0;
  const std::string parameter = key.substr(key.find('.') + 1);
  const RobotContext& robot = session.robot(scenario);
  const std::vector<ParameterSpec>& specs = controller ? robot.controllers.find(scenario.controller).parameters
                                                       : robot.gaits.find(scenario.gait).parameters;
  const auto spec = std::find_if(specs.begin(), specs.end(), [&](const ParameterSpec& s) { return s.name == parameter; });
  if (spec == specs.end()) return false;
  applyScenarioValue(probe, key, axis.labels[p]);
  const std::string& text = (controller ? probe.controller_parameters : probe.gait_parameters).at(parameter);
  const std::string owner = controller ? "controller '" + scenario.controller + "'" : "gait '" + scenario.gait + "'";
  hash.add(resolveParameters({*spec}, {{parameter, text}}, owner).asText().at(parameter)).add("\n");
  return true;
}

// The large sweep's validation (loadSweep): every combination of the points of the axes naming a
// controller or gait, resolved, each with every point of every axis setting their parameters in
// turn (a key axis's value against its parameter's declaration, a case axis resolved whole);
// what the registries resolve for each is fed to `hash`.
void validateGrid(const Sweep& sweep, Session& session, Fnv1a64& hash) {
  std::vector<const SweepAxis*> names, parameters;
  for (const SweepAxis& a : sweep.axes) {
    if (setsNames(a)) names.push_back(&a);
    else if (setsParameters(a)) parameters.push_back(&a);
  }
  std::size_t combinations = 1;
  for (const SweepAxis* a : names) combinations *= a->size;
  Scenario scenario;
  const auto resolve = [&](const Settings& settings) {
    try {
      applySettings(sweep.base, settings, scenario);
      hash.add(resolvedText(scenario, session)).add("\n");
    } catch (const std::exception& e) {
      throw SweepError(sweep.path + ": the runs with " + describe(settings) + ": " + e.what());
    }
  };
  for (std::size_t c = 0; c < combinations; ++c) {
    Settings combination;
    json ignored = json::object();
    for (std::size_t a = names.size(), rest = c; a-- > 0; rest /= names[a]->size)
      addPoint(*names[a], rest % names[a]->size, combination, ignored);
    resolve(combination);
    const Scenario named = scenario;
    for (const SweepAxis* axis : parameters) {
      Scenario probe = named;
      for (std::size_t p = 0; p < axis->size; ++p) {
        Settings settings = combination;
        addPoint(*axis, p, settings, ignored);
        try {
          if (axis->cases.empty() && checkedAgainstDeclaration(*axis, p, named, session, probe, hash)) continue;
        } catch (const std::exception& e) {
          throw SweepError(sweep.path + ": the runs with " + describe(settings) + ": " + e.what());
        }
        resolve(settings);
      }
    }
  }
}

}  // namespace

SweepRun sweepRunPlan(const Sweep& sweep, std::size_t index) {
  SweepRun run;
  run.index = index;
  run.parameters = json::object();
  // Mixed radix, the last axis fastest (nested loops in file order).
  std::vector<std::size_t> at(sweep.axes.size());
  for (std::size_t a = sweep.axes.size(), rest = index; a-- > 0; rest /= sweep.axes[a].size) at[a] = rest % sweep.axes[a].size;
  for (std::size_t a = 0; a < sweep.axes.size(); ++a) addPoint(sweep.axes[a], at[a], run.settings, run.parameters);
  std::stable_partition(run.settings.begin(), run.settings.end(), [](const auto& kv) { return isNameKey(kv.first); });
  json settings = json::array();
  for (const auto& [k, v] : run.settings) settings.push_back({k, v});
  run.id = sweep_detail::runIndexText(sweep.run_count, index) + "-" +
           Fnv1a64().add(sweep.id_seed).add("\n").add(settings.dump()).hex(8);
  return run;
}

SweepRun resolveSweepRun(const Sweep& sweep, std::size_t index, Session& session) {
  SweepRun run = sweepRunPlan(sweep, index);
  try {
    applySettings(sweep.base, run.settings, run.scenario);
    run.configuration = session.configuration(run.scenario);
  } catch (const std::exception& e) {
    throw SweepError(sweep.path + ": run " + std::to_string(index) + " (" + describe(run.settings) + "): " + e.what());
  }
  return run;
}

Sweep loadSweep(const std::string& path, Session& session) {
  Sweep sweep;
  sweep.path = path;
  withTomlErrorsAs<SweepError>([&] {
    std::optional<std::string> text = readConfigurationFile(path);
    if (!text) throw TomlInputError(path + ": cannot read the sweep file");
    sweep.text = std::move(*text);
    const TomlTable root = parseToml(sweep.text, path);
    root.allowOnly({"description", "base", "axis"});
    if (root.has("description")) root.string("description");
    sweep.base = readBase(root, path);
    sweep.axes = readAxes(root, sweep.base);
  });
  sweep.base.simulation.keep_samples = false;
  try {
    sweep.base_configuration = session.configuration(sweep.base);
  } catch (const std::exception& e) {
    throw SweepError(path + ": base scenario: " + e.what());
  }
  sweep.run_count = 1;
  for (const auto& a : sweep.axes) {
    if (sweep.run_count > kMaxSweepRuns / a.size)
      throw SweepError(path + ": the axes expand to more than " + std::to_string(kMaxSweepRuns) + " runs");
    sweep.run_count *= a.size;
  }
  const std::string base = sweep.base_configuration.dump();
  sweep.id_seed = Fnv1a64().add(base).hex(16);
  Fnv1a64 fingerprint;
  fingerprint.add("biped sweep, format 2\n").add(base).add("\n");
  for (const SweepAxis& a : sweep.axes) {
    fingerprint.add(a.name).add("\n");
    for (std::size_t p = 0; p < a.size; ++p)
      fingerprint.add(a.labels[p].dump()).add(a.cases.empty() ? std::string() : json(a.cases[p]).dump()).add("\n");
  }
  if (sweep.run_count <= kFullyValidatedRuns) {
    for (std::size_t index = 0; index < sweep.run_count; ++index)
      fingerprint.add(resolveSweepRun(sweep, index, session).configuration.dump()).add("\n");
  } else {
    validateGrid(sweep, session, fingerprint);
  }
  sweep.fingerprint = fingerprint.hex(16);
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

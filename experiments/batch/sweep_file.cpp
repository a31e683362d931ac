// Sweep files: reading, expanding and validating them, run ids and the fingerprint, shards
// (sweep_file.hpp).
#include "experiments/batch/sweep_file.hpp"

#include "biped/support/data_directory.hpp"
#include "biped/support/number_text.hpp"
#include "biped/support/text_file.hpp"

#include "biped/support/toml_keys.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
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

// A TOML value as JSON (kept in the rows) and as the text applyScenarioSetting takes.
json tomlToJson(const toml::node& n, const std::string& where) {
  if (n.is_string()) return n.as_string()->get();
  if (n.is_integer()) return n.as_integer()->get();
  if (n.is_floating_point()) return n.as_floating_point()->get();
  if (n.is_boolean()) return n.as_boolean()->get();
  if (const toml::array* a = n.as_array()) {
    json out = json::array();
    for (const auto& e : *a) out.push_back(tomlToJson(e, where));
    return out;
  }
  throw SweepError(where + ": must be a number, string, boolean or array (a list-valued parameter)");
}

std::string jsonToSettingText(const json& v) {
  if (v.is_string()) return v.get<std::string>();
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  if (v.is_number_integer()) return std::to_string(v.get<long long>());
  if (v.is_number()) return shortestText(v.get<double>());
  std::string out;  // an array: comma-separated, as --set takes list parameters
  for (const auto& e : v) out += (out.empty() ? "" : ",") + jsonToSettingText(e);
  return out;
}

bool isNameKey(const std::string& key) { return key == "controller" || key == "gait"; }

// Nested tables ("gait.steps = 4" without quotes) flatten to dotted keys.
void flattenSettings(const toml::table& t, const std::string& prefix, const std::string& where,
                     std::vector<std::pair<std::string, json>>& out) {
  for (const auto& [k, v] : t) {
    const std::string key = prefix + std::string(k.str());
    if (const toml::table* sub = v.as_table())
      flattenSettings(*sub, key + ".", where, out);
    else
      out.emplace_back(key, tomlToJson(v, where + "." + key));
  }
}

// Checks one setting on its own (key known, value valid); controller.X and gait.X are checked
// when each run is resolved, since they depend on the controller or gait of the run.
void checkSetting(const Scenario& base, const std::string& key, const json& value, const std::string& where) {
  Scenario probe = base;
  try {
    applyScenarioSetting(probe, key, jsonToSettingText(value));
  } catch (const std::exception& e) {
    throw SweepError(where + ": " + e.what());
  }
}

template <class T>
T required(const toml::table& t, const std::string& key, const std::string& where, const char* type) {
  const std::optional<T> v = t[key].value<T>();
  if (!t.contains(key)) throw SweepError(where + ": missing key '" + key + "' (" + type + ")");
  if (!v) throw SweepError(where + ": key '" + key + "' must be " + type);
  return *v;
}

// An axis as lists of (key, value) assignments, one list per point of the axis.
struct AxisPoints {
  SweepAxis axis;
  std::vector<std::vector<std::pair<std::string, json>>> points;
  std::vector<json> labels;  // the axis value recorded in the row's parameters
};

std::vector<json> rangeValues(const toml::table& r, const std::string& where) {
  if (auto bad = findUnknownKey(r, {"min", "max", "count", "seed", "scale", "integer"}))
    throw SweepError(where + ".range: key '" + bad->key + "': " + bad->message);
  auto num = [&](const char* key) {
    const std::optional<double> v = r[key].value<double>();
    if (!r.contains(key)) throw SweepError(where + ".range: missing key '" + std::string(key) + "' (a number)");
    if (!v || !std::isfinite(*v)) throw SweepError(where + ".range: key '" + std::string(key) + "' must be a number");
    return *v;
  };
  const double lo = num("min"), hi = num("max");
  const long long count = required<long long>(r, "count", where + ".range", "an integer >= 1");
  const long long seed = required<long long>(r, "seed", where + ".range", "an integer >= 0");
  const std::string scale = r["scale"].value_or(std::string("linear"));
  const bool integer = r["integer"].value_or(false);
  if (r.contains("integer") && !r["integer"].is_boolean()) throw SweepError(where + ".range: key 'integer' must be true or false");
  if (count < 1 || count > static_cast<long long>(kMaxRuns))
    throw SweepError(where + ".range: count = " + std::to_string(count) + " is out of range; valid: 1.." + std::to_string(kMaxRuns));
  if (seed < 0) throw SweepError(where + ".range: seed must be >= 0");
  if (!(lo <= hi)) throw SweepError(where + ".range: min = " + shortestText(lo) + " > max = " + shortestText(hi) + "; need min <= max");
  if (scale != "linear" && scale != "log")
    throw SweepError(where + ".range: scale = '" + scale + "' is not valid; valid: linear, log");
  if (scale == "log" && !(lo > 0)) throw SweepError(where + ".range: scale = 'log' needs min > 0");
  // integer = true: the values are the whole numbers in [min, max] (a draw is rounded, then kept
  // inside them); none there is an error, and one alone would repeat the same run `count` times.
  const double int_lo = std::ceil(lo), int_hi = std::floor(hi);
  if (integer && int_lo > int_hi)
    throw SweepError(where + ".range: integer = true but [min, max] = [" + shortestText(lo) + ", " + shortestText(hi) +
                     "] contains no integer; give bounds around at least two integers");
  if (integer && int_lo == int_hi && count > 1)
    throw SweepError(where + ".range: integer = true and [min, max] = [" + shortestText(lo) + ", " + shortestText(hi) +
                     "] contains the one integer " + shortestText(int_lo) + ": all " + std::to_string(count) +
                     " runs would be identical; widen the range or write values = [" + shortestText(int_lo) + "]");
  // Uniform in [min, max] (or in log), from the top 53 bits of mt19937_64: the same values on
  // every platform, unlike std::uniform_real_distribution whose algorithm is unspecified.
  std::mt19937_64 rng(static_cast<std::uint64_t>(seed));
  std::vector<json> values;
  for (long long i = 0; i < count; ++i) {
    const double u = static_cast<double>(rng() >> 11) * 0x1.0p-53;
    double v = scale == "log" ? std::exp(std::log(lo) + u * (std::log(hi) - std::log(lo))) : lo + u * (hi - lo);
    if (integer)
      values.emplace_back(static_cast<long long>(std::clamp(static_cast<double>(std::llround(v)), int_lo, int_hi)));
    else
      values.emplace_back(v);
  }
  return values;
}

AxisPoints readAxis(const toml::table& t, const std::string& where, const Scenario& base) {
  if (auto bad = findUnknownKey(t, {"key", "name", "values", "range", "cases"}))
    throw SweepError(where + ": key '" + bad->key + "': " + bad->message);
  const int kinds = t.contains("values") + t.contains("range") + t.contains("cases");
  if (kinds != 1) throw SweepError(where + ": give exactly one of 'values' (a list), 'range' (a random range) or 'cases'");
  AxisPoints a;
  if (t.contains("cases")) {
    if (t.contains("key")) throw SweepError(where + ": a 'cases' axis sets several keys; give it a 'name', not a 'key'");
    a.axis.name = required<std::string>(t, "name", where, "a string (the axis name in the results)");
    const toml::array* cases = t["cases"].as_array();
    if (!cases) throw SweepError(where + ": key 'cases' must be an array of tables { value = ..., set = { KEY = VALUE, ... } }");
    std::set<std::string> keys;
    for (std::size_t i = 0; i < cases->size(); ++i) {
      const std::string cw = where + ".cases[" + std::to_string(i) + "]";
      const toml::table* c = (*cases)[i].as_table();
      if (!c) throw SweepError(cw + ": must be a table { value = ..., set = { KEY = VALUE, ... } }");
      if (auto bad = findUnknownKey(*c, {"value", "set"})) throw SweepError(cw + ": key '" + bad->key + "': " + bad->message);
      if (!c->contains("value")) throw SweepError(cw + ": missing key 'value' (the axis value recorded for this case)");
      const toml::table* set = (*c)["set"].as_table();
      if (!set || set->empty()) throw SweepError(cw + ": key 'set' must be a non-empty table of scenario keys");
      a.labels.push_back(tomlToJson(*c->get("value"), cw + ".value"));
      std::vector<std::pair<std::string, json>> point;
      flattenSettings(*set, "", cw + ".set", point);
      for (const auto& [k, v] : point) {
        checkSetting(base, k, v, cw + ".set: key '" + k + "'");
        keys.insert(k);
      }
      a.points.push_back(std::move(point));
    }
    a.axis.keys.assign(keys.begin(), keys.end());
  } else {
    if (t.contains("name")) throw SweepError(where + ": 'name' is for 'cases' axes; this axis is named by its 'key'");
    const std::string key = required<std::string>(t, "key", where, "a string, a scenario key");
    a.axis.name = key;
    a.axis.keys = {key};
    std::vector<json> values;
    if (const toml::table* r = t["range"].as_table()) {
      values = rangeValues(*r, where);
    } else if (t.contains("range")) {
      throw SweepError(where + ": key 'range' must be a table { min, max, count, seed [, scale = \"log\"] [, integer = true] }");
    } else {
      const toml::array* list = t["values"].as_array();
      if (!list) throw SweepError(where + ": key 'values' must be an array");
      for (std::size_t i = 0; i < list->size(); ++i)
        values.push_back(tomlToJson((*list)[i], where + ".values[" + std::to_string(i) + "]"));
    }
    for (std::size_t i = 0; i < values.size(); ++i) {
      checkSetting(base, key, values[i], where + " (key '" + key + "') value " + values[i].dump());
      a.points.push_back({{key, values[i]}});
      a.labels.push_back(values[i]);
    }
  }
  if (a.points.empty()) throw SweepError(where + " ('" + a.axis.name + "'): empty axis; give at least one value");
  a.axis.size = a.points.size();
  return a;
}

// A path relative to the sweep file, else to the shipped sweeps' folder (a copied shipped sweep
// file keeps working), else to the data folder (biped/support/data_directory.hpp); none existing is an error naming each place.
std::string resolvePath(const std::string& path, const std::string& relative_to_file, const std::string& key) {
  const fs::path p(path);
  if (p.is_absolute()) {
    if (!fs::exists(p)) throw SweepError(relative_to_file + ": " + key + " = '" + path + "': no such file");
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
  throw SweepError(relative_to_file + ": " + key + " = '" + path + "': no such file; looked " + looked +
                   "; give a path relative to one of these, or an absolute one");
}

}  // namespace

namespace {

struct SweepSource {
  std::string text;
  toml::table root;
  Scenario base;  // with base.set applied
};

SweepSource readSweepSource(const std::string& path) {
  SweepSource source;
  if (std::optional<std::string> text = readConfigurationFile(path))
    source.text = std::move(*text);
  else
    throw SweepError(path + ": cannot read the sweep file");
  toml::table& root = source.root;
  try {
    root = toml::parse(source.text, path);
  } catch (const toml::parse_error& e) {
    std::ostringstream os;
    os << path << ":" << e.source().begin.line << ": not valid TOML: " << e.description();
    throw SweepError(os.str());
  }
  if (auto bad = findUnknownKey(root, {"description", "base", "axis"}))
    throw SweepError(path + ": key '" + bad->key + "': " + bad->message);
  if (root.contains("description") && !root["description"].is_string())
    throw SweepError(path + ": key 'description' must be a string");

  const toml::table* base = root["base"].as_table();
  if (root.contains("base") && !base) throw SweepError(path + ": key 'base' must be a table { scenario = FILE, set = { ... } }");
  std::string scenario_path = paperScenarioPath();
  std::vector<std::pair<std::string, json>> base_settings;
  if (base) {
    if (auto bad = findUnknownKey(*base, {"scenario", "set"}))
      throw SweepError(path + ": base." + bad->key + ": " + bad->message);
    if (base->contains("scenario"))
      scenario_path = resolvePath(required<std::string>(*base, "scenario", path + ": base", "a path to a scenario file"), path,
                                  "base.scenario");
    if (base->contains("set")) {
      const toml::table* set = (*base)["set"].as_table();
      if (!set) throw SweepError(path + ": base.set must be a table of scenario keys");
      flattenSettings(*set, "", path + ": base.set", base_settings);
    }
  }
  try {
    source.base = loadScenario(scenario_path);
  } catch (const std::exception& e) {
    throw SweepError(path + ": base.scenario: " + e.what());
  }
  std::stable_partition(base_settings.begin(), base_settings.end(), [](const auto& kv) { return isNameKey(kv.first); });
  for (const auto& [k, v] : base_settings) {
    try {
      applyScenarioSetting(source.base, k, jsonToSettingText(v));
    } catch (const std::exception& e) {
      throw SweepError(path + ": base.set: key '" + k + "': " + e.what());
    }
  }
  return source;
}

}  // namespace

Sweep loadSweep(const std::string& path, Session& session) {
  SweepSource source = readSweepSource(path);
  Sweep sweep;
  sweep.path = path;
  sweep.text = std::move(source.text);
  const toml::table& root = source.root;
  sweep.base = std::move(source.base);
  sweep.base.simulation.keep_samples = false;
  try {
    sweep.base_configuration = session.configuration(sweep.base);
  } catch (const std::exception& e) {
    throw SweepError(path + ": base scenario: " + e.what());
  }

  std::vector<AxisPoints> axes;
  if (root.contains("axis")) {
    const toml::array* list = root["axis"].as_array();
    if (!list || !list->is_array_of_tables())
      throw SweepError(path + ": 'axis' must be an array of tables ([[axis]] blocks)");
    std::set<std::string> seen;
    for (std::size_t i = 0; i < list->size(); ++i) {
      AxisPoints a = readAxis(*(*list)[i].as_table(), path + ": axis[" + std::to_string(i) + "]", sweep.base);
      for (const auto& k : a.axis.keys)
        if (k == "robot")
          throw SweepError(path + ": axis[" + std::to_string(i) + "]: key 'robot' cannot be an axis: the controllers' "
                           "gains are per robot; sweep each robot in a sweep file of its own (base.set robot = ...)");
      for (const auto& k : a.axis.keys)
        if (!seen.insert(k).second)
          throw SweepError(path + ": axis[" + std::to_string(i) + "]: key '" + k + "' is set by an earlier axis too");
      if (!seen.insert("axis name " + a.axis.name).second)
        throw SweepError(path + ": axis[" + std::to_string(i) + "]: axis name '" + a.axis.name + "' is used twice");
      axes.push_back(std::move(a));
    }
  }
  std::size_t total = 1;
  for (const auto& a : axes) {
    if (total > kMaxRuns / a.points.size())
      throw SweepError(path + ": the axes expand to more than " + std::to_string(kMaxRuns) + " runs");
    total *= a.points.size();
    sweep.axes.push_back(a.axis);
  }

  // The Cartesian product, the last axis varying fastest (nested loops in file order).
  std::string all_ids;
  std::vector<std::size_t> at(axes.size(), 0);
  const std::size_t index_digits = std::max<std::size_t>(5, std::to_string(total - 1).size());
  for (std::size_t index = 0; index < total; ++index) {
    SweepRun run;
    run.index = index;
    run.parameters = json::object();
    for (std::size_t a = 0; a < axes.size(); ++a) {
      const auto& point = axes[a].points[at[a]];
      if (axes[a].axis.keys.size() != 1 || point.size() != 1) run.parameters[axes[a].axis.name] = axes[a].labels[at[a]];
      for (const auto& [k, v] : point) {
        run.parameters[k] = v;
        run.settings.emplace_back(k, jsonToSettingText(v));
      }
    }
    // Names first: choosing a controller or gait resets its parameters.
    std::stable_partition(run.settings.begin(), run.settings.end(), [](const auto& kv) { return isNameKey(kv.first); });
    run.scenario = sweep.base;
    std::string described;
    for (const auto& [k, v] : run.settings) described += (described.empty() ? "" : ", ") + k + "=" + v;
    try {
      for (const auto& [k, v] : run.settings) applyScenarioSetting(run.scenario, k, v);
      run.configuration = session.configuration(run.scenario);
    } catch (const std::exception& e) {
      throw SweepError(path + ": run " + std::to_string(index) + " (" + described + "): " + e.what());
    }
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

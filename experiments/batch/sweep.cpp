// Sweep files, their expansion and validation, the crash-safe results file, the worker pool and
// the merge of shards (sweep.hpp).
//
// Workers are threads: each run builds its own robot, gait, controller and Simbody system, and
// the only process-wide state they touch is read-only (the controller registry, muParser's
// locale); the determinism test checks 1 and 2 workers give bit-identical metrics.
#include "experiments/batch/sweep.hpp"
#include "biped/support/text_file.hpp"

#include "biped/support/toml_keys.hpp"
#include "gaits/builtin_gaits.hpp"

#include <toml++/toml.h>

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <random>
#include <set>
#include <sstream>
#include <thread>

namespace biped {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

namespace {

constexpr int kFormatVersion = 1;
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

std::string numberText(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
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
  if (v.is_number()) return numberText(v.get<double>());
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
  if (!(lo <= hi)) throw SweepError(where + ".range: min = " + numberText(lo) + " > max = " + numberText(hi) + "; need min <= max");
  if (scale != "linear" && scale != "log")
    throw SweepError(where + ".range: scale = '" + scale + "' is not valid; valid: linear, log");
  if (scale == "log" && !(lo > 0)) throw SweepError(where + ".range: scale = 'log' needs min > 0");
  // Uniform in [min, max] (or in log), from the top 53 bits of mt19937_64: the same values on
  // every platform, unlike std::uniform_real_distribution whose algorithm is unspecified.
  std::mt19937_64 rng(static_cast<std::uint64_t>(seed));
  std::vector<json> values;
  for (long long i = 0; i < count; ++i) {
    const double u = static_cast<double>(rng() >> 11) * 0x1.0p-53;
    double v = scale == "log" ? std::exp(std::log(lo) + u * (std::log(hi) - std::log(lo))) : lo + u * (hi - lo);
    if (integer)
      values.emplace_back(static_cast<long long>(std::llround(v)));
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

gaits::GaitRegistry gaitRegistryFor(const Scenario& s) {
  gaits::GaitRegistry registry("gait");
  gaits::registerBuiltinGaits(registry, loadScenarioRobot(s));
  return registry;
}

std::string resolvePath(const std::string& path, const std::string& relative_to_file) {
  const fs::path p(path);
  if (p.is_absolute()) return path;
  const fs::path beside = fs::path(relative_to_file).parent_path() / p;
  if (fs::exists(beside)) return beside.string();
  const fs::path from_root = fs::path(BIPED_SOURCE_DIR) / p;
  return fs::exists(from_root) ? from_root.string() : beside.string();
}

}  // namespace

Sweep loadSweep(const std::string& path, const ControllerRegistry& controllers) {
  Sweep sweep;
  sweep.path = path;
  if (std::optional<std::string> text = readTextFile(path))
    sweep.text = std::move(*text);
  else
    throw SweepError(path + ": cannot read the sweep file");
  toml::table root;
  try {
    root = toml::parse(sweep.text, path);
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
      scenario_path = resolvePath(required<std::string>(*base, "scenario", path + ": base", "a path to a scenario file"), path);
    if (base->contains("set")) {
      const toml::table* set = (*base)["set"].as_table();
      if (!set) throw SweepError(path + ": base.set must be a table of scenario keys");
      flattenSettings(*set, "", path + ": base.set", base_settings);
    }
  }
  try {
    sweep.base = loadScenario(scenario_path);
  } catch (const std::exception& e) {
    throw SweepError(path + ": base.scenario: " + e.what());
  }
  std::stable_partition(base_settings.begin(), base_settings.end(), [](const auto& kv) { return isNameKey(kv.first); });
  for (const auto& [k, v] : base_settings) {
    try {
      applyScenarioSetting(sweep.base, k, jsonToSettingText(v));
    } catch (const std::exception& e) {
      throw SweepError(path + ": base.set: key '" + k + "': " + e.what());
    }
  }
  sweep.base.simulation.keep_samples = false;
  try {
    sweep.base_configuration = resolveScenario(sweep.base, controllers, gaitRegistryFor(sweep.base));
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

  // The gaits are planned for the robot; runs sharing a robot file and mass settings share one.
  std::map<std::string, gaits::GaitRegistry> gait_registries;
  auto gaitsFor = [&](const Scenario& s) -> const gaits::GaitRegistry& {
    const std::string key = s.robot_path + "|" + (s.mass_policy ? toString(*s.mass_policy) : "") + "|" +
                            (s.mass_floor_kg ? numberText(*s.mass_floor_kg) : "");
    auto it = gait_registries.find(key);
    if (it == gait_registries.end()) it = gait_registries.emplace(key, gaitRegistryFor(s)).first;
    return it->second;
  };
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
      run.configuration = resolveScenario(run.scenario, controllers, gaitsFor(run.scenario));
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

nlohmann::ordered_json runSweepRun(const SweepRun& run, const ControllerRegistry& controllers) {
  const auto start = std::chrono::steady_clock::now();
  json row;
  row["id"] = run.id;
  row["index"] = run.index;
  row["parameters"] = run.parameters;
  try {
    const ScenarioRun result = runScenario(run.scenario, controllers, gaitRegistryFor(run.scenario));
    json summary = summaryJson(result);
    row["status"] = summary["status"];
    row["error"] = summary["error"];
    json metrics;
    double worst = 0.0;
    for (const auto& v : summary["rms_error"]) worst = std::max(worst, v.get<double>());
    metrics["worst_rms_error"] = worst;
    for (const char* key : {"rms_error", "max_abs_error", "peak_abs_torque", "rms_gamma", "rms_gamma_minus_gamma_hat",
                            "stance_toe_angle", "steps_completed", "fell", "fall_time", "end_time", "samples",
                            "clamped_links"})
      metrics[key] = summary[key];
    metrics["touchdowns"] = summary["touchdowns"].size();
    row["metrics"] = metrics;
  } catch (const std::exception& e) {
    row["status"] = "error";
    row["error"] = e.what();
    row["metrics"] = nullptr;
  } catch (...) {
    row["status"] = "error";
    row["error"] = "unknown exception (not a std::exception)";
    row["metrics"] = nullptr;
  }
  row["wall_time"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return row;
}

ResultsFile readResults(const std::string& path) {
  ResultsFile out;
  const std::optional<std::string> file = readTextFile(path);
  if (!file) return out;
  const std::string& text = *file;
  std::size_t begin = 0, line = 1;
  while (begin < text.size()) {
    const std::size_t end = text.find('\n', begin);
    if (end == std::string::npos) {
      out.torn_bytes = text.size() - begin;
      break;
    }
    try {
      json row = json::parse(text.begin() + static_cast<long>(begin), text.begin() + static_cast<long>(end));
      if (!row.is_object() || !row.contains("id") || !row["id"].is_string()) throw std::invalid_argument("no id");
      out.rows.push_back(std::move(row));
    } catch (const std::exception&) {
      throw SweepError(path + ":" + std::to_string(line) + ": not a results row (a JSON object with an id)");
    }
    begin = end + 1;
    out.valid_bytes = begin;
    ++line;
  }
  return out;
}

nlohmann::ordered_json comparableRow(const nlohmann::ordered_json& row) {
  json r = row;
  r.erase("wall_time");
  return r;
}

namespace {

// Set by SIGINT/SIGTERM: workers take no new run. SA_RESETHAND makes a second signal fatal,
// which loses nothing either (every finished row is already on disk).
volatile std::sig_atomic_t g_stop_signal = 0;
extern "C" void onStopSignal(int signal) { g_stop_signal = signal; }

class StopSignals {
 public:
  StopSignals() {
    g_stop_signal = 0;
    struct sigaction action {};
    action.sa_handler = onStopSignal;
    sigemptyset(&action.sa_mask);
    action.sa_flags = SA_RESETHAND | SA_RESTART;
    sigaction(SIGINT, &action, &old_int_);
    sigaction(SIGTERM, &action, &old_term_);
  }
  ~StopSignals() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

 private:
  struct sigaction old_int_ {}, old_term_ {};
};

void writeFileAtomically(const fs::path& path, const std::string& content) {
  const fs::path temp = path.string() + ".tmp";
  {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    if (!(out << content) || !out.flush()) throw std::runtime_error(temp.string() + ": cannot write");
  }
  fs::rename(temp, path);
}

json shardJson(const std::optional<Shard>& shard) {
  if (!shard) return nullptr;
  return {{"index", shard->index}, {"count", shard->count}, {"rule", "run index % count == index - 1"}};
}

json sweepJson(const Sweep& sweep, const std::optional<Shard>& shard) {
  json j;
  j["format"] = kFormatVersion;
  j["biped_version"] = BIPED_VERSION;
  j["sweep_file"] = fs::absolute(sweep.path).string();
  j["fingerprint"] = sweep.fingerprint;
  j["runs_total"] = sweep.runs.size();
  j["shard"] = shardJson(shard);
  j["axes"] = json::array();
  for (const auto& a : sweep.axes) j["axes"].push_back({{"name", a.name}, {"keys", a.keys}, {"size", a.size}});
  j["runs"] = json::array();
  for (const auto& r : sweep.runs) j["runs"].push_back({{"index", r.index}, {"id", r.id}, {"parameters", r.parameters}});
  j["sweep_file_content"] = sweep.text;
  return j;
}

json readJsonFile(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw SweepError(path.string() + ": cannot read");
  try {
    return json::parse(in);
  } catch (const std::exception& e) {
    throw SweepError(path.string() + ": not valid JSON: " + e.what());
  }
}

std::string clock(double seconds) {
  const long s = std::lround(std::max(0.0, seconds));
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%ld:%02ld:%02ld", s / 3600, s / 60 % 60, s % 60);
  return buffer;
}

// One row, one write() to an O_APPEND descriptor, then fsync: a kill leaves whole rows, and at
// worst a partial last line, which the next start drops.
void appendRow(int fd, const std::string& line, const std::string& path) {
  std::size_t done = 0;
  while (done < line.size()) {
    const ssize_t n = ::write(fd, line.data() + done, line.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error(path + ": write failed: " + std::strerror(errno));
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) throw std::runtime_error(path + ": fsync failed: " + std::strerror(errno));
}

}  // namespace

SweepOutcome runSweep(const Sweep& sweep, const ControllerRegistry& controllers, const SweepOptions& options) {
  const fs::path dir(options.out_dir);
  fs::create_directories(dir);
  const fs::path sweep_json = dir / "sweep.json", results_path = dir / "results.jsonl";
  const json shard = shardJson(options.shard);
  if (fs::exists(sweep_json)) {
    const json old = readJsonFile(sweep_json);
    if (old.value("fingerprint", "") != sweep.fingerprint || old["shard"] != shard)
      throw SweepError(sweep_json.string() + ": " + options.out_dir + " holds results of another sweep or shard (file " +
                       old.value("sweep_file", "?") + ", " + std::to_string(old.value("runs_total", 0)) +
                       " runs, fingerprint " + old.value("fingerprint", "?") + ", shard " + old["shard"].dump() +
                       "); this one is " + sweep.path + " with " + std::to_string(sweep.runs.size()) +
                       " runs, fingerprint " + sweep.fingerprint + ", shard " + shard.dump() +
                       ". Resuming would mix them: use another --out directory, or remove this one");
  } else if (fs::exists(results_path)) {
    throw SweepError(results_path.string() + " exists without sweep.json beside it: not a sweep directory of this tool; "
                     "use another --out directory");
  }
  writeFileAtomically(sweep_json, sweepJson(sweep, options.shard).dump(1) + "\n");
  writeFileAtomically(dir / "base_configuration.json", sweep.base_configuration.dump(1) + "\n");

  const ResultsFile existing = readResults(results_path.string());
  if (existing.torn_bytes > 0) {
    std::cerr << "sweep: dropping a partial last row of " << results_path.string() << " (" << existing.torn_bytes
              << " bytes, left by an interrupted write)\n";
    fs::resize_file(results_path, existing.valid_bytes);
  }
  std::map<std::string, std::size_t> index_of;
  for (const auto& r : sweep.runs) index_of[r.id] = r.index;
  std::set<std::string> done;
  for (const auto& row : existing.rows) {
    const std::string id = row["id"];
    if (!index_of.count(id))
      throw SweepError(results_path.string() + ": row id '" + id + "' is not a run of " + sweep.path +
                       "; use another --out directory");
    done.insert(id);
  }

  SweepOutcome outcome;
  std::vector<const SweepRun*> pending;
  for (const auto& r : sweep.runs) {
    if (options.shard && !inShard(r.index, *options.shard)) continue;
    ++outcome.selected;
    if (done.count(r.id))
      ++outcome.skipped;
    else
      pending.push_back(&r);
  }

  const int fd = ::open(results_path.c_str(), O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error(results_path.string() + ": cannot open: " + std::strerror(errno));
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};

  const StopSignals signals;
  std::mutex mutex;
  std::atomic<std::size_t> next{0};
  std::string first_error;
  const auto start = std::chrono::steady_clock::now();
  auto progress = [&] {
    if (!options.progress) return;
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const std::size_t now = outcome.finished, left = pending.size() - now;
    std::ostringstream line;
    line << "\rsweep: " << outcome.skipped + now << "/" << outcome.selected << " done, " << outcome.failed << " failed, "
         << clock(elapsed) << " elapsed, ETA " << (now ? clock(elapsed / now * left) : std::string("?")) << "   ";
    std::cerr << line.str() << std::flush;
  };
  progress();
  auto worker = [&] {
    while (!g_stop_signal) {
      const std::size_t i = next++;
      if (i >= pending.size()) return;
      const json row = runSweepRun(*pending[i], controllers);
      const std::lock_guard<std::mutex> lock(mutex);
      try {
        // An error message with invalid UTF-8 must not cost the row.
        appendRow(fd, row.dump(-1, ' ', false, json::error_handler_t::replace) + "\n", results_path.string());
      } catch (const std::exception& e) {
        if (first_error.empty()) first_error = e.what();
        g_stop_signal = -1;
        return;
      }
      ++outcome.finished;
      if (row["status"] == "error") ++outcome.failed;
      progress();
    }
  };
  const unsigned jobs = std::max(1u, std::min<unsigned>(options.jobs, static_cast<unsigned>(std::max<std::size_t>(1, pending.size()))));
  std::vector<std::thread> threads;
  for (unsigned j = 1; j < jobs; ++j) threads.emplace_back(worker);
  worker();
  for (auto& t : threads) t.join();
  if (options.progress) std::cerr << "\n";
  if (!first_error.empty()) throw std::runtime_error(first_error);
  outcome.interrupted = g_stop_signal != 0;
  outcome.stop_signal = g_stop_signal;
  return outcome;
}

MergeReport mergeSweepResults(const std::vector<std::string>& dirs, const std::string& out_file) {
  if (dirs.empty()) throw SweepError("sweep merge: give at least one sweep output directory");
  MergeReport report;
  std::string fingerprint;
  std::map<std::string, std::size_t> expected;  // id -> index
  std::map<std::string, json> rows;
  for (const auto& d : dirs) {
    const fs::path sweep_json = fs::path(d) / "sweep.json";
    if (!fs::exists(sweep_json)) throw SweepError(d + ": no sweep.json; not an output directory of biped sweep");
    const json meta = readJsonFile(sweep_json);
    if (fingerprint.empty()) {
      fingerprint = meta.value("fingerprint", "");
      for (const auto& r : meta["runs"]) expected[r["id"].get<std::string>()] = r["index"].get<std::size_t>();
      for (const auto& [id, index] : expected)
        if (index >= expected.size()) throw SweepError(sweep_json.string() + ": run index " + std::to_string(index) + " out of range");
    } else if (meta.value("fingerprint", "") != fingerprint) {
      throw SweepError(d + ": results of another sweep (fingerprint " + meta.value("fingerprint", "?") + ", not " +
                       fingerprint + " as " + dirs.front() + "); merge only shards of one sweep");
    }
    const ResultsFile results = readResults((fs::path(d) / "results.jsonl").string());
    if (results.torn_bytes)
      std::cerr << "sweep merge: " << d << "/results.jsonl ends with a partial row (" << results.torn_bytes
                << " bytes), ignored\n";
    for (const auto& row : results.rows) {
      const std::string id = row["id"];
      if (!expected.count(id)) throw SweepError(d + "/results.jsonl: row id '" + id + "' is not a run of this sweep");
      const auto [it, inserted] = rows.emplace(id, row);
      if (inserted) continue;
      if (comparableRow(it->second) == comparableRow(row))
        report.identical_duplicates.push_back(id);
      else
        report.conflicting_duplicates.push_back(id);
    }
  }
  report.expected = expected.size();
  std::vector<const json*> ordered(expected.size(), nullptr);
  for (const auto& [id, index] : expected) {
    const auto it = rows.find(id);
    if (it == rows.end())
      report.missing.push_back(id);
    else
      ordered[index] = &it->second;
  }
  std::sort(report.missing.begin(), report.missing.end());
  std::string text;
  for (const json* row : ordered)
    if (row) {
      text += row->dump() + "\n";
      ++report.merged;
    }
  const fs::path out(out_file);
  if (out.has_parent_path()) fs::create_directories(out.parent_path());
  writeFileAtomically(out, text);
  return report;
}

}  // namespace biped

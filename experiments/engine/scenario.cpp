#include "experiments/engine/scenario.hpp"

#include "biped/support/data_directory.hpp"
#include "biped/support/number_text.hpp"
#include "biped/support/numeric_check.hpp"
#include "biped/support/text_file.hpp"

#include <toml++/toml.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>

namespace biped {

namespace {

// The one numeric check (biped/support/numeric_check.hpp), as a ScenarioError.
double number(const std::string& key, const std::string& value, double min, double max) {
  try {
    return requireNumber(value, "", "scenario key '" + key + "'", min, max);
  } catch (const NumericInputError& e) {
    throw ScenarioError(e.what());
  }
}

// A named choice (mode, plant, ...): the parser's message, which lists the valid names, with the key.
template <class Parse>
auto choice(const std::string& key, const std::string& value, Parse parse) {
  try {
    return parse(value);
  } catch (const std::invalid_argument& e) {
    throw ScenarioError("scenario key '" + key + "': " + std::string(e.what()));
  }
}

double integer(const std::string& key, const std::string& value, double min, double max) {
  try {
    return requireInteger(value, "", "scenario key '" + key + "'", min, max);
  } catch (const NumericInputError& e) {
    throw ScenarioError(e.what());
  }
}

std::string tomlValueAsText(const toml::node& n, const std::string& where) {
  if (auto s = n.value<std::string>(); s && n.is_string()) return *s;
  if (n.is_integer()) return std::to_string(n.as_integer()->get());
  if (n.is_floating_point()) return shortestText(n.as_floating_point()->get());
  if (n.is_boolean()) return n.as_boolean()->get() ? "true" : "false";
  if (const toml::array* a = n.as_array()) {
    std::string out;
    for (const auto& e : *a) out += (out.empty() ? "" : ",") + tomlValueAsText(e, where);
    return out;
  }
  throw ScenarioError(where + ": must be a number, string, boolean or array of numbers");
}

}  // namespace

const std::vector<std::string>& scenarioKeys() {
  static const std::vector<std::string> keys = {
      "robot", "alpha", "beta", "mass_policy", "mass_floor", "mass_rate_term", "mode", "sample_period", "plant", "integrator_accuracy",
      "plant_substeps", "record_every", "duration", "max_joint_speed", "touchdown_grace", "fall_tolerance", "stance_toe",
      "friction_coefficient", "min_normal_force", "contact_limits", "max_wall_time", "max_timeseries_bytes", "seed"};
  return keys;
}

std::string paperScenarioPath() { return dataPath("experiments/scenarios/paper.toml"); }
std::string walkingScenarioPath() { return dataPath("experiments/scenarios/walking.toml"); }

void applyScenarioSetting(Scenario& s, const std::string& key, const std::string& value) {
  auto& sim = s.simulation;
  if (key.rfind("controller.", 0) == 0) {
    s.controller_parameters[key.substr(11)] = value;
  } else if (key.rfind("gait.", 0) == 0) {
    s.gait_parameters[key.substr(5)] = value;
  } else if (key == "controller") {
    if (value != s.controller) s.controller_parameters.clear();
    s.controller = value;
  } else if (key == "gait") {
    if (value != s.gait) s.gait_parameters.clear();
    s.gait = value;
  } else if (key == "robot") {
    // A shipped robot when the data folder has the file (what configurations echo), else as given.
    s.robot_path = shippedFileOr(value);
  } else if (key == "alpha") {
    s.levels.alpha = number(key, value, 0.0, 1e3);
  } else if (key == "beta") {
    s.levels.beta = number(key, value, 0.0, 1e3);
  } else if (key == "mass_policy") {
    s.mass_policy = choice(key, value, massPolicyFromString);
  } else if (key == "mass_floor") {
    s.mass_floor_kg = number(key, value, 1e-9, 1e3);
  } else if (key == "mass_rate_term") {
    if (value != "true" && value != "false")
      throw ScenarioError("scenario key 'mass_rate_term' = '" + value + "' is not valid; valid: true, false");
    s.mass_rate_term = value == "true";
  } else if (key == "mode") {
    sim.mode = choice(key, value, [](const std::string& v) { return parseEnum(kSimulationModeNames, v, "mode"); });
  } else if (key == "sample_period") {
    sim.sample_period_s = number(key, value, 1e-6, 0.05);
  } else if (key == "plant") {
    sim.plant = choice(key, value, plantKindFromString);
  } else if (key == "plant_substeps") {
    sim.plant_substeps = static_cast<int>(integer(key, value, 1, 1e4));
  } else if (key == "record_every") {
    sim.record_every = static_cast<int>(integer(key, value, 1, 1e6));
  } else if (key == "integrator_accuracy") {
    sim.integrator_accuracy = number(key, value, 1e-14, 1e-2);
  } else if (key == "duration") {
    sim.duration_s = number(key, value, -1, 1e4);
  } else if (key == "max_joint_speed") {
    sim.max_joint_speed_radps = number(key, value, 1e-3, 1e6);
  } else if (key == "touchdown_grace") {
    sim.touchdown_grace_s = number(key, value, 0, 10);
  } else if (key == "fall_tolerance") {
    sim.fall_tolerance_m = number(key, value, 0, 1);
  } else if (key == "stance_toe") {
    sim.stance_toe = choice(key, value, stanceToeFromString);
  } else if (key == "friction_coefficient") {
    sim.ground.friction_coefficient = number(key, value, 1e-9, 1e6);
  } else if (key == "min_normal_force") {
    sim.ground.min_normal_force_N = number(key, value, 0, 1e7);
  } else if (key == "max_wall_time") {
    sim.max_wall_time_s = number(key, value, 0, 1e7);
  } else if (key == "max_timeseries_bytes") {
    sim.max_timeseries_bytes = number(key, value, 0, 1e15);
  } else if (key == "contact_limits") {
    sim.contact_limits =
        choice(key, value, [](const std::string& v) { return parseEnum(kContactLimitsNames, v, "contact_limits"); });
  } else if (key == "seed") {
    s.seed = static_cast<unsigned long>(integer(key, value, 0, 4294967295.0));
  } else {
    std::string valid;
    for (const auto& k : scenarioKeys()) valid += k + ", ";
    throw ScenarioError("unknown scenario key '" + key + "'; valid: " + valid +
                        "controller, gait, controller.<parameter>, gait.<parameter>");
  }
}

Scenario loadScenario(const std::string& path) {
  toml::table root;
  try {
    std::optional<std::string> text;
    try {
      text = readConfigurationFile(path);
    } catch (const TextFileError& e) {
      throw ScenarioError(std::string(e.what()) + " (scenario file)");
    }
    if (!text) throw ScenarioError(path + ": cannot open the scenario file");
    root = toml::parse(*text, path);
  } catch (const toml::parse_error& e) {
    std::ostringstream os;
    os << path << ":" << e.source().begin.line << ": not valid TOML: " << e.description();
    throw ScenarioError(os.str());
  }
  Scenario s;
  auto fail = [&](const std::string& key, const std::string& what) { throw ScenarioError(path + ": key '" + key + "': " + what); };
  for (const auto& [k, v] : root)
    if (k.str() != "scenario" && k.str() != "controller" && k.str() != "gait")
      fail(std::string(k.str()), "unknown table; valid: scenario, controller, gait");
  try {
    if (const toml::table* t = root["scenario"].as_table())
      for (const auto& [k, v] : *t) applyScenarioSetting(s, std::string(k.str()), tomlValueAsText(v, path + ": scenario." + std::string(k.str())));
    for (const char* part : {"controller", "gait"}) {
      const toml::table* t = root[part].as_table();
      if (!t) continue;
      for (const auto& [k, v] : *t) {
        const std::string key(k.str());
        if (key == "name") {
          applyScenarioSetting(s, part, tomlValueAsText(v, path));
        } else if (key == "parameters") {
          const toml::table* p = v.as_table();
          if (!p) fail(std::string(part) + ".parameters", "must be a table");
          for (const auto& [pk, pv] : *p)
            applyScenarioSetting(s, std::string(part) + "." + std::string(pk.str()),
                                 tomlValueAsText(pv, path + ": " + part + ".parameters." + std::string(pk.str())));
        } else {
          fail(std::string(part) + "." + key, "unknown key; valid: name, parameters");
        }
      }
    }
  } catch (const ScenarioError& e) {
    const std::string what = e.what();
    if (what.rfind(path, 0) == 0) throw;
    throw ScenarioError(path + ": " + what);
  }
  // A relative robot path names a shipped robot when the data folder has it, else is relative to the file.
  namespace fs = std::filesystem;
  const fs::path robot(s.robot_path);
  if (robot.is_relative()) {
    const std::string shipped = shippedFileOr(s.robot_path);
    s.robot_path = shipped != s.robot_path ? shipped : (fs::path(path).parent_path() / robot).string();
  }
  return s;
}

RobotDescription withScenarioActualModel(RobotDescription r, const Scenario& s) {
  if (s.mass_policy) r.mass_policy = *s.mass_policy;
  if (s.mass_floor_kg) r.mass_floor_kg = *s.mass_floor_kg;
  if (s.mass_rate_term) r.mass_rate_term = *s.mass_rate_term;
  return r;
}

std::string scenarioRobotKey(const Scenario& s) {
  return s.robot_path + "|" + (s.mass_policy ? toString(*s.mass_policy) : "") + "|" +
         (s.mass_floor_kg ? shortestText(*s.mass_floor_kg) : "") + "|" +
         (s.mass_rate_term ? (*s.mass_rate_term ? "1" : "0") : "");
}

nlohmann::ordered_json scenarioToJson(const Scenario& s, const RobotDescription& robot,
                                      const std::map<std::string, std::string>& controller_resolved,
                                      const std::map<std::string, std::string>& gait_resolved) {
  nlohmann::ordered_json j;
  j["robot"] = dataRelativePath(s.robot_path);
  j["alpha"] = s.levels.alpha;
  j["beta"] = s.levels.beta;
  j["mass_policy"] = toString(robot.mass_policy);
  j["mass_floor"] = robot.mass_floor_kg;
  j["mass_rate_term"] = robot.mass_rate_term;
  j["mode"] = toString(s.simulation.mode);
  j["sample_period"] = s.simulation.sample_period_s;
  j["plant"] = toString(s.simulation.plant);
  // Both backends' settings are echoed; "integrator" says which one applied.
  j["integrator"] = s.simulation.plant == PlantKind::Simbody
                        ? "Simbody RungeKuttaMerson, error-controlled within each sample (integrator_accuracy)"
                        : "classic RK4 of the closed-form actual dynamics, plant_substeps fixed steps per sample";
  j["integrator_accuracy"] = s.simulation.integrator_accuracy;
  j["plant_substeps"] = s.simulation.plant_substeps;
  j["record_every"] = s.simulation.record_every;
  j["duration"] = s.simulation.duration_s;
  j["max_joint_speed"] = s.simulation.max_joint_speed_radps;
  j["touchdown_grace"] = s.simulation.touchdown_grace_s;
  j["fall_tolerance"] = s.simulation.fall_tolerance_m;
  j["stance_toe"] = toString(s.simulation.stance_toe);
  j["friction_coefficient"] = s.simulation.ground.friction_coefficient;
  j["min_normal_force"] = s.simulation.ground.min_normal_force_N;
  j["contact_limits"] = toString(s.simulation.contact_limits);
  j["max_wall_time"] = s.simulation.max_wall_time_s;
  j["max_timeseries_bytes"] = s.simulation.max_timeseries_bytes;
  j["seed"] = s.seed;
  j["controller"] = {{"name", s.controller}, {"parameters", controller_resolved.empty() ? s.controller_parameters : controller_resolved}};
  j["gait"] = {{"name", s.gait}, {"parameters", gait_resolved.empty() ? s.gait_parameters : gait_resolved}};
  return j;
}

}  // namespace biped

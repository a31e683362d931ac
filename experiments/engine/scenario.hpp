// A scenario: everything that defines one closed-loop run (robot file, uncertainty levels, mass
// policy, simulation settings, controller and gait by name with parameter overrides, seed), read
// from a TOML file and `--set key=value` overrides, and echoed in full with every result so the
// run can be repeated exactly. The sweeps build on it: a sweep axis is a key of this file.
#pragma once

#include "biped/dynamics/biped_dynamics.hpp"
#include "biped/model/robot_description.hpp"
#include "biped/support/data_directory.hpp"
#include "experiments/engine/simulation_settings.hpp"

#include <nlohmann/json.hpp>

#include <map>
#include <optional>
#include <string>

namespace biped {

struct Scenario {
  std::string robot_path = defaultRobotPath();
  UncertaintyLevels levels;
  std::optional<MassPolicy> mass_policy;  // unset: the robot file's
  std::optional<double> mass_floor_kg;
  std::optional<bool> mass_rate_term;  // unset: the robot file's
  SimulationSettings simulation;
  unsigned long seed = 1;
  std::string controller = "iabc";
  std::map<std::string, std::string> controller_parameters;
  std::string gait = "steady";
  std::map<std::string, std::string> gait_parameters;
};

class ScenarioError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// The scenario keys, as accepted by applyScenarioSetting and the [scenario] table.
const std::vector<std::string>& scenarioKeys();

// Reads a scenario file. Unknown keys and bad values are ScenarioErrors naming file and key.
Scenario loadScenario(const std::string& path);
// key: a scenario key ("alpha"), "controller" / "gait" (the name), or "controller.K" / "gait.K"
// (a parameter of the chosen controller or gait, checked when the run is built).
void applyScenarioSetting(Scenario& s, const std::string& key, const std::string& value);

// The robot file's description with the scenario's mass policy, floor and mass-rate term applied,
// and the text that tells two such robots apart (the session loads each once).
RobotDescription withScenarioActualModel(RobotDescription robot, const Scenario& s);
std::string scenarioRobotKey(const Scenario& s);

// Everything, for summary.json: `robot` is the scenario's (withScenarioActualModel), the
// parameters as resolved by the registries when given.
nlohmann::ordered_json scenarioToJson(const Scenario& s, const RobotDescription& robot,
                                      const std::map<std::string, std::string>& controller_resolved,
                                      const std::map<std::string, std::string>& gait_resolved);

// The shipped Section 4 scenario, and the same with the actuated-toe extension that walks.
std::string paperScenarioPath();
std::string walkingScenarioPath();
// Configurations echo shipped files relative to the data folder (dataRelativePath,
// biped/support/data_directory.hpp), so results, run ids and reports read the same in every
// checkout and install; relative robot paths resolve there first, so an echo loads again as it ran.

}  // namespace biped

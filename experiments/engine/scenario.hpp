// A scenario: everything that defines one closed-loop run (robot file, uncertainty levels, mass
// policy, simulation settings, controller and gait by name with parameter overrides, seed), read
// from a TOML file and `--set key=value` overrides, and echoed in full with every result so the
// run can be repeated exactly. The sweeps build on it: a sweep axis is a key of this file.
//
// Every key is one row of one table (scenarioKeyTable): its type, unit, default, valid range or
// choices and meaning, how it is set and how it is echoed. The table drives the three ways a value
// arrives (text from `--set` and Python, a typed TOML value of a scenario file, a typed JSON value
// of a sweep), the echo in summary.json, `biped list`, the reproduction report and the key table
// of docs/experiments.md (scenarioKeysMarkdown, checked by a test).
#pragma once

#include "biped/dynamics/biped_dynamics.hpp"
#include "biped/model/robot_description.hpp"
#include "biped/support/data_directory.hpp"
#include "biped/support/numeric_check.hpp"
#include "biped/support/toml_reader.hpp"
#include "controllers/contact_torque_filter.hpp"
#include "experiments/engine/simulation_settings.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace biped {

// What acts between the law and the actuators: nothing, or the contact torque filter
// (controllers/contact_torque_filter.hpp).
enum class TorqueFilter { None, Contact };
inline constexpr std::array<EnumName<TorqueFilter>, 2> kTorqueFilterNames{
    {{TorqueFilter::None, "none"}, {TorqueFilter::Contact, "contact"}}};

struct Scenario {
  std::string robot_path = defaultRobotPath();
  UncertaintyLevels levels;
  std::optional<MassPolicy> mass_policy;  // unset: the robot file's
  std::optional<double> mass_floor_kg;
  std::optional<bool> mass_rate_term;  // unset: the robot file's
  SimulationSettings simulation;
  unsigned long seed = 1;
  std::string controller = "iabc";
  TorqueFilter torque_filter = TorqueFilter::None;
  ContactTorqueFilterSettings torque_filter_settings;
  std::map<std::string, std::string> controller_parameters;
  std::string gait = "steady";
  std::map<std::string, std::string> gait_parameters;
};

class ScenarioError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// A key's value once read: a number, an integer, a boolean or a text (a choice, a path, a name,
// or a parameter's text as the registries take it).
using ScenarioValue = std::variant<double, std::int64_t, bool, std::string>;

struct ScenarioKey {
  enum class Type {
    Real,
    Integer,
    Boolean,
    Choice,     // one of `choices`
    Path,       // the robot file
    Name,       // controller, gait: a registered name (checked when the run is built)
    Parameter,  // controller.P, gait.P: a parameter of the chosen one (checked when the run is built)
  };
  std::string name;  // the key; "controller.<parameter>" for the parameter rows
  Type type;
  std::string unit;  // SI; "" dimensionless
  double min = -kNoBound, max = kNoBound;  // Real, Integer (inclusive, or exclusive below with `lower`)
  LowerBound lower = LowerBound::Inclusive;
  std::vector<std::string> choices;  // Choice
  std::string description;           // the meaning, as the docs give it
  // The docs' default and valid columns where the type alone does not say them (a path, a
  // default of the robot file's); empty: derived from a default Scenario and the range or choices.
  std::string default_note, valid_note;
  void (*set)(Scenario&, const ScenarioValue&) = nullptr;
  // Writes the key's resolved value (and anything derived from it) into a configuration echo;
  // `robot` is the scenario's robot. Null for the rows echoed with the controller and gait.
  void (*echo)(nlohmann::ordered_json&, const Scenario&, const RobotDescription&) = nullptr;
};

// Every key, in the order of the configuration echo.
const std::vector<ScenarioKey>& scenarioKeyTable();
// The names of the plain keys (not controller, gait and their parameters), in the table's order.
const std::vector<std::string>& scenarioKeys();

// Reads a scenario file. Unknown keys and values of the wrong type or range are ScenarioErrors
// in the reading layer's form, FILE:LINE: scenario.KEY: message.
Scenario loadScenario(const std::string& path);
// key: a scenario key ("alpha"), "controller" / "gait" (the name), or "controller.K" / "gait.K"
// (a parameter of the chosen controller or gait, checked when the run is built); the value as
// text, parsed as the key's type says (`--set key=value`).
void applyScenarioSetting(Scenario& s, const std::string& key, const std::string& text);
// The same with a typed value (a sweep's), which must be of the key's type: an array where a
// number is expected is refused, not read as text.
void applyScenarioValue(Scenario& s, const std::string& key, const nlohmann::ordered_json& value);

// The robot file's description with the scenario's mass policy, floor and mass-rate term applied,
// and the text that tells two such robots apart (the session loads each once).
RobotDescription withScenarioActualModel(RobotDescription robot, const Scenario& s);
std::string scenarioRobotKey(const Scenario& s);

// Everything, for summary.json: `robot` is the scenario's (withScenarioActualModel), the
// parameters as resolved by the registries when given.
nlohmann::ordered_json scenarioToJson(const Scenario& s, const RobotDescription& robot,
                                      const std::map<std::string, std::string>& controller_resolved,
                                      const std::map<std::string, std::string>& gait_resolved);

// The key table of docs/experiments.md: | key | unit | default | valid | meaning |.
std::string scenarioKeysMarkdown();

// The shipped Section 4 scenario, and the same with the actuated-toe extension that walks.
std::string paperScenarioPath();
std::string walkingScenarioPath();
// Configurations echo shipped files relative to the data folder (dataRelativePath,
// biped/support/data_directory.hpp), so results, run ids and reports read the same in every
// checkout and install; relative robot paths resolve there first, so an echo loads again as it ran.

}  // namespace biped

#include "experiments/engine/scenario.hpp"

#include <cmath>
#include <filesystem>

#include "biped/support/data_directory.hpp"
#include "biped/support/name_suggestion.hpp"
#include "biped/support/number_text.hpp"
#include "biped/support/toml_reader.hpp"

namespace biped {

namespace {

using json = nlohmann::ordered_json;
using Type = ScenarioKey::Type;

double real(const ScenarioValue& v) { return std::get<double>(v); }
std::int64_t integer(const ScenarioValue& v) { return std::get<std::int64_t>(v); }
const std::string& text(const ScenarioValue& v) { return std::get<std::string>(v); }

// One row of the table: the key, its type and unit, how it is set and echoed; then its range,
// choices and notes.
struct KeyRow {
  ScenarioKey key;
  KeyRow(std::string name, Type type, std::string unit, void (*set)(Scenario&, const ScenarioValue&),
         void (*echo)(json&, const Scenario&, const RobotDescription&), std::string description) {
    key.name = std::move(name);
    key.type = type;
    key.unit = std::move(unit);
    key.set = set;
    key.echo = echo;
    key.description = std::move(description);
  }
  KeyRow& range(double lo, double hi, LowerBound lower = LowerBound::Inclusive) {
    key.min = lo, key.max = hi, key.lower = lower;
    return *this;
  }
  KeyRow& choices(std::vector<std::string> names) {
    key.choices = std::move(names);
    return *this;
  }
  KeyRow& notes(std::string default_note, std::string valid_note = "") {
    key.default_note = std::move(default_note), key.valid_note = std::move(valid_note);
    return *this;
  }
  operator ScenarioKey() const { return key; }
};

// The keys of the robot and its actual model.
void addModelKeys(std::vector<ScenarioKey>& t) {
  t.push_back(
      KeyRow(
          "robot", Type::Path, "path",
          // A shipped robot when the data folder has the file or the name (what configurations echo), else as given.
          [](Scenario& s, const ScenarioValue& v) {
            s.robot_path = shippedFile(DataFileKind::Robot, text(v)).value_or(text(v));
          },
          [](json& j, const Scenario& s, const RobotDescription&) { j["robot"] = dataRelativePath(s.robot_path); },
          "the robot: structure, geometry, nominal and actual parameters, friction, disturbance, mass policy; "
          "the controllers' default gains come from its gains files (controllers/gains/<name>.toml). A "
          "relative path is relative to the data folder (the repository root in a checkout, "
          "`<prefix>/share/biped` installed: docs/installing.md) when it exists there, else to the scenario "
          "file's directory (in a file) or the current directory (`--set`); a bare name (`rabbit`) is a "
          "shipped robot (`biped/robots/rabbit.toml`). The `--robot` option looks in the current directory first "
          "(docs/experiments.md, \"Names and paths\")")
          .notes("", "a robot file (docs/robot-file.md): `nine_link.toml`, `rabbit.toml` or your own"));
  t.push_back(KeyRow(
                  "alpha", Type::Real, "", [](Scenario& s, const ScenarioValue& v) { s.levels.alpha = real(v); },
                  [](json& j, const Scenario& s, const RobotDescription&) { j["alpha"] = s.levels.alpha; },
                  "model uncertainty level: 0 the nominal plant, 1 Table 1's actual parameters, 2 twice the deviation")
                  .range(0, 1e3));
  t.push_back(KeyRow(
                  "beta", Type::Real, "", [](Scenario& s, const ScenarioValue& v) { s.levels.beta = real(v); },
                  [](json& j, const Scenario& s, const RobotDescription&) { j["beta"] = s.levels.beta; },
                  "disturbance scale: 0 none, 1 Section 4's `tau_d`")
                  .range(0, 1e3));
  t.push_back(KeyRow(
                  "mass_policy", Type::Choice, "",
                  [](Scenario& s, const ScenarioValue& v) { s.mass_policy = massPolicyFromString(text(v)); },
                  [](json& j, const Scenario&, const RobotDescription& robot) {
                    j["mass_policy"] = toString(robot.mass_policy);
                  },
                  "a negative actual mass (Table 1's `m1 = 1.6 cos t` from t = pi/2 s): stop with an error, clamp "
                  "to `mass_floor`, or run the literal model")
                  .choices(enumChoices(kMassPolicyNames))
                  .notes("the robot file's"));
  t.push_back(
      KeyRow(
          "mass_floor", Type::Real, "kg", [](Scenario& s, const ScenarioValue& v) { s.mass_floor_kg = real(v); },
          [](json& j, const Scenario&, const RobotDescription& robot) { j["mass_floor"] = robot.mass_floor_kg; },
          "the floor of `clamp`")
          .range(1e-9, 1e3)
          .notes("the robot file's"));
  t.push_back(
      KeyRow(
          "mass_rate_term", Type::Boolean, "",
          [](Scenario& s, const ScenarioValue& v) { s.mass_rate_term = std::get<bool>(v); },
          [](json& j, const Scenario&, const RobotDescription& robot) { j["mass_rate_term"] = robot.mass_rate_term; },
          "add the mass-rate term `(dMbar/dt) qd` to the actual plant (docs/model.md, \"Option: the "
          "mass-rate term\"); `false` is the paper's algebraic form")
          .notes("the robot file's"));
}

// The keys of how the run is simulated.
void addSimulationKeys(std::vector<ScenarioKey>& t) {
  t.push_back(KeyRow(
                  "mode", Type::Choice, "",
                  [](Scenario& s, const ScenarioValue& v) {
                    s.simulation.mode = parseEnum(kSimulationModeNames, text(v), "mode");
                  },
                  [](json& j, const Scenario& s, const RobotDescription&) { j["mode"] = toString(s.simulation.mode); },
                  "the whole gait with touchdowns, impacts and stance exchanges, or the first step only with no "
                  "touchdown (the paper's literal scope)")
                  .choices(enumChoices(kSimulationModeNames)));
  t.push_back(KeyRow(
                  "sample_period", Type::Real, "s",
                  [](Scenario& s, const ScenarioValue& v) { s.simulation.sample_period_s = real(v); },
                  [](json& j, const Scenario& s, const RobotDescription&) {
                    j["sample_period"] = s.simulation.sample_period_s;
                  },
                  "controller period (zero-order hold)")
                  .range(1e-6, 0.05));
  t.push_back(KeyRow(
                  "plant", Type::Choice, "",
                  [](Scenario& s, const ScenarioValue& v) { s.simulation.plant = plantKindFromString(text(v)); },
                  // Both backends' settings are echoed; "integrator" says which one applied.
                  [](json& j, const Scenario& s, const RobotDescription&) {
                    j["plant"] = toString(s.simulation.plant);
                    j["integrator"] =
                        s.simulation.plant == PlantKind::Simbody
                            ? "Simbody RungeKuttaMerson, error-controlled within each sample (integrator_accuracy)"
                            : "classic RK4 of the closed-form actual dynamics, plant_substeps fixed steps per sample";
                  },
                  "the actual plant: Simbody's multibody system, or classic RK4 of the closed-form actual dynamics "
                  "(validated against Simbody to a relative 1e-11 on the metrics, about 13 times faster: "
                  "docs/performance.md)")
                  .choices(enumChoices(kPlantKindNames)));
  t.push_back(KeyRow(
                  "integrator_accuracy", Type::Real, "",
                  [](Scenario& s, const ScenarioValue& v) { s.simulation.integrator_accuracy = real(v); },
                  [](json& j, const Scenario& s, const RobotDescription&) {
                    j["integrator_accuracy"] = s.simulation.integrator_accuracy;
                  },
                  "plant `simbody`: RK-Merson's relative accuracy, error-controlled within each sample; ignored by `closed-form`")
                  .range(1e-14, 1e-2));
  t.push_back(
      KeyRow(
          "plant_substeps", Type::Integer, "",
          [](Scenario& s, const ScenarioValue& v) { s.simulation.plant_substeps = static_cast<int>(integer(v)); },
          [](json& j, const Scenario& s, const RobotDescription&) {
            j["plant_substeps"] = s.simulation.plant_substeps;
          },
          "plant `closed-form`: equal RK4 steps per sample; ignored by `simbody`")
          .range(1, 1e4));
  t.push_back(
      KeyRow(
          "record_every", Type::Integer, "",
          [](Scenario& s, const ScenarioValue& v) { s.simulation.record_every = static_cast<int>(integer(v)); },
          [](json& j, const Scenario& s, const RobotDescription&) { j["record_every"] = s.simulation.record_every; },
          "the time series (`timeseries.csv`, the report's figures) keeps every N-th control sample, the "
          "first of every step (the post-impact state), the last when the run reaches its duration and a "
          "sample that stops it at a contact limit; the summary's metrics use every sample")
          .range(1, 1e6));
  t.push_back(KeyRow(
                  "record_format", Type::Choice, "",
                  [](Scenario& s, const ScenarioValue& v) {
                    s.simulation.record_format = parseEnum(kRecordFormatNames, text(v), "record_format");
                  },
                  [](json& j, const Scenario& s, const RobotDescription&) {
                    j["record_format"] = toString(s.simulation.record_format);
                  },
                  "the time series' file: `csv`, `timeseries.csv` (ten significant digits); `hdf5`, "
                  "`timeseries.h5`: the same columns, one dataset each at full precision, chunked and compressed, "
                  "with their units and meanings as attributes (read by `biped animate`, the reports, h5py)")
                  .choices(enumChoices(kRecordFormatNames)));
  t.push_back(KeyRow(
                  "duration", Type::Real, "s",
                  [](Scenario& s, const ScenarioValue& v) { s.simulation.duration_s = real(v); },
                  [](json& j, const Scenario& s, const RobotDescription&) { j["duration"] = s.simulation.duration_s; },
                  "simulated time; <= 0: the gait's duration plus `touchdown_grace` (walk) or the first step's "
                  "duration (single support). A walk may end earlier (status `ok` at the last touchdown, `fell`, "
                  "`no-touchdown`, a stance-contact status `lift-off`, `slip`, `impact-slip`, `no-lift-off` (\"The "
                  "stance contact\" below), `actuator-limit`, `joint-limit` (\"Actuator and joint limits\"), "
                  "`error`)")
                  .range(-1, 1e4));
}

// The keys of the limits the monitors watch, the ground among them.
void addLimitKeys(std::vector<ScenarioKey>& t) {
  t.push_back(KeyRow(
                  "max_joint_speed", Type::Real, "rad/s",
                  [](Scenario& s, const ScenarioValue& v) { s.simulation.max_joint_speed_radps = real(v); },
                  [](json& j, const Scenario& s, const RobotDescription&) {
                    j["max_joint_speed"] = s.simulation.max_joint_speed_radps;
                  },
                  "a joint faster than this stops the run with status `error` (a divergence)")
                  .range(1e-3, 1e6));
  t.push_back(KeyRow(
                  "touchdown_grace", Type::Real, "s",
                  [](Scenario& s, const ScenarioValue& v) { s.simulation.touchdown_grace_s = real(v); },
                  [](json& j, const Scenario& s, const RobotDescription&) {
                    j["touchdown_grace"] = s.simulation.touchdown_grace_s;
                  },
                  "walk: a step may touch down this long after its planned end, else status `no-touchdown`")
                  .range(0, 10));
  t.push_back(KeyRow(
                  "fall_tolerance", Type::Real, "m",
                  [](Scenario& s, const ScenarioValue& v) { s.simulation.fall_tolerance_m = real(v); },
                  [](json& j, const Scenario& s, const RobotDescription&) {
                    j["fall_tolerance"] = s.simulation.fall_tolerance_m;
                  },
                  "a joint or the swing toe tip this far below the ground is a fall (status `fell`)")
                  .range(0, 1));
  t.push_back(KeyRow(
                  "stance_toe", Type::Choice, "",
                  [](Scenario& s, const ScenarioValue& v) { s.simulation.stance_toe = stanceToeFromString(text(v)); },
                  [](json& j, const Scenario& s, const RobotDescription&) {
                    j["stance_toe"] = toString(s.simulation.stance_toe);
                  },
                  "passive: `tau0 = 0`, the paper; actuated: the extension's toe moment (docs/controllers.md, \"The "
                  "actuated stance toe\")")
                  .choices(enumChoices(kStanceToeNames)));
  t.push_back(KeyRow(
                  "friction_coefficient", Type::Real, "",
                  [](Scenario& s, const ScenarioValue& v) { s.simulation.ground.friction_coefficient = real(v); },
                  [](json& j, const Scenario& s, const RobotDescription&) {
                    j["friction_coefficient"] = s.simulation.ground.friction_coefficient;
                  },
                  "mu, Coulomb friction of the ground at the stance contact: a sample whose ground force has "
                  "`abs(F_x) > mu F_y` would slip (status `slip`), a touchdown impulse outside the cone "
                  "`abs(L_x) <= mu L_y`, `L_y > 0` would slip at the impact (`impact-slip`) (\"The stance contact\" "
                  "below)")
                  .range(1e-9, 1e6));
  t.push_back(KeyRow(
                  "min_normal_force", Type::Real, "N",
                  [](Scenario& s, const ScenarioValue& v) { s.simulation.ground.min_normal_force_N = real(v); },
                  [](json& j, const Scenario& s, const RobotDescription&) {
                    j["min_normal_force"] = s.simulation.ground.min_normal_force_N;
                  },
                  "the ground's normal-force floor: a sample whose normal force `F_y` is below this would lift the "
                  "stance contact off the ground (status `lift-off`)")
                  .range(0, 1e7));
  t.push_back(KeyRow(
                  "contact_limits", Type::Choice, "",
                  [](Scenario& s, const ScenarioValue& v) {
                    s.simulation.contact_limits = parseEnum(kContactLimitsNames, text(v), "contact_limits");
                  },
                  [](json& j, const Scenario& s, const RobotDescription&) {
                    j["contact_limits"] = toString(s.simulation.contact_limits);
                  },
                  "`stop`: the first violation of the contact limits (lift-off, slip, impact-slip, or a touchdown "
                  "after which the old stance contact does not leave the ground, `no-lift-off`) ends the run with "
                  "that status; `record`: nothing stops, the summary still reports every violation")
                  .choices(enumChoices(kContactLimitsNames)));
  t.push_back(KeyRow(
                  "max_wall_time", Type::Real, "s",
                  [](Scenario& s, const ScenarioValue& v) { s.simulation.max_wall_time_s = real(v); },
                  [](json& j, const Scenario& s, const RobotDescription&) {
                    j["max_wall_time"] = s.simulation.max_wall_time_s;
                  },
                  "wall-clock time a run may take; past it the run ends with status `wall-time-limit` and what was "
                  "recorded up to then (summary, time series; the check runs every sample and inside a Simbody "
                  "sample whose error control shrinks its steps); 0: no limit. Not a result: a run near the limit "
                  "can end at different times on different machines")
                  .range(0, 1e7));
  t.push_back(KeyRow(
                  "max_timeseries_bytes", Type::Real, "bytes",
                  [](Scenario& s, const ScenarioValue& v) { s.simulation.max_timeseries_bytes = real(v); },
                  [](json& j, const Scenario& s, const RobotDescription&) {
                    j["max_timeseries_bytes"] = s.simulation.max_timeseries_bytes;
                  },
                  "the largest time series a run may record (`simulate`, `reproduce`, the Python module; sweeps keep "
                  "none): a run whose `timeseries.csv` could exceed it by its planned end (rows: every "
                  "`record_every`-th sample, the first of every step and the last; each column counted at 18 bytes, "
                  "an upper bound) is refused before it starts, naming the rows, columns and keys; the samples in "
                  "memory are of the same order. A gait that follows the state (`hzd`, docs/gaits.md) can run past "
                  "its plan, up to ten times its duration, since its run ends at its last touchdown: when its rows "
                  "reach the limit the run ends with status `timeseries-limit` and what was recorded. 0: no limit. "
                  "Not a result, like `wall-time-limit`")
                  .range(0, 1e15));
}

// The keys of the seed, and the controller and gait by name with their parameters.
// What acts after a touchdown between samples, and what the robot file's actuator and joint
// limits do in the run.
void addEventAndRobotLimitKeys(std::vector<ScenarioKey>& t) {
  t.push_back(KeyRow(
                  "touchdown_control", Type::Choice, "",
                  [](Scenario& s, const ScenarioValue& v) {
                    s.simulation.touchdown_control = parseEnum(kTouchdownControlNames, text(v), "touchdown_control");
                  },
                  [](json& j, const Scenario& s, const RobotDescription&) {
                    j["touchdown_control"] = toString(s.simulation.touchdown_control);
                  },
                  "walk: at a touchdown between two control samples, `sample`: the controller is also asked at the "
                  "touchdown's instant (woken by a contact switch) and the grid of samples continues; `hold`: the "
                  "torques stay as they were, on the joints they drive, until the next sample of the grid")
                  .choices(enumChoices(kTouchdownControlNames)));
  t.push_back(KeyRow(
                  "actuator_limits", Type::Choice, "",
                  [](Scenario& s, const ScenarioValue& v) {
                    s.simulation.actuator_limits = parseEnum(kActuatorLimitsNames, text(v), "actuator_limits");
                  },
                  [](json& j, const Scenario& s, const RobotDescription&) {
                    j["actuator_limits"] = toString(s.simulation.actuator_limits);
                  },
                  "the robot file's `torque_limit` per joint: `saturate`: the command is clamped to it before the "
                  "plant; `stop`: the first command beyond it ends the run with status `actuator-limit` (that "
                  "sample's torque clamped); `none`: applied as commanded. The summary counts the commands beyond it "
                  "per joint in every mode; nothing to do for a joint without a limit")
                  .choices(enumChoices(kActuatorLimitsNames)));
  t.push_back(KeyRow(
                  "joint_limits", Type::Choice, "",
                  [](Scenario& s, const ScenarioValue& v) {
                    s.simulation.joint_limits = parseEnum(kJointLimitsNames, text(v), "joint_limits");
                  },
                  [](json& j, const Scenario& s, const RobotDescription&) {
                    j["joint_limits"] = toString(s.simulation.joint_limits);
                  },
                  "the robot file's joint `limits`: `stop`: a joint past its range by `joint_limit_tolerance` ends "
                  "the run with status `joint-limit` at that instant (located between samples), naming the joint, "
                  "the time and the value; `record`: nothing stops; `none`: not looked at. The summary reports "
                  "each joint's largest excursion past its range and the first exit (`stop`, `record`)")
                  .choices(enumChoices(kJointLimitsNames)));
  t.push_back(KeyRow(
                  "joint_limit_tolerance", Type::Real, "rad",
                  [](Scenario& s, const ScenarioValue& v) { s.simulation.joint_limit_tolerance_rad = real(v); },
                  [](json& j, const Scenario& s, const RobotDescription&) {
                    j["joint_limit_tolerance"] = s.simulation.joint_limit_tolerance_rad;
                  },
                  "`joint_limits = stop`: how far past its range a joint may go before the run stops (no joint stop "
                  "is rigid; measured on the shipped scenarios: 1.5e-4 rad for the paper's straight stance knee, "
                  "1.6e-4 rad for the former nine-link gait's ankle at its impacts, 8e-7 rad for RABBIT's held knee)")
                  .range(0, 1));
}

void addControlKeys(std::vector<ScenarioKey>& t) {
  t.push_back(KeyRow(
                  "seed", Type::Integer, "",
                  [](Scenario& s, const ScenarioValue& v) { s.seed = static_cast<unsigned long>(integer(v)); },
                  [](json& j, const Scenario& s, const RobotDescription&) { j["seed"] = s.seed; },
                  "the controller's `seed` parameter (SRWNN initial weights) unless that is given itself")
                  .range(0, 4294967295.0));
  t.push_back(KeyRow(
                  "torque_filter", Type::Choice, "",
                  [](Scenario& s, const ScenarioValue& v) {
                    s.torque_filter = parseEnum(kTorqueFilterNames, text(v), "torque_filter");
                  },
                  [](json& j, const Scenario& s, const RobotDescription&) {
                    j["torque_filter"] = enumName(kTorqueFilterNames, s.torque_filter);
                    j["torque_filter_friction_ratio"] = s.torque_filter_settings.friction_ratio;
                    j["torque_filter_normal_force"] = s.torque_filter_settings.normal_force_fraction;
                  },
                  "`contact`: the law's torque is replaced at every sample by the nearest one (in the nominal "
                  "model's acceleration metric) whose predicted ground force stays inside "
                  "`torque_filter_friction_ratio` and above `torque_filter_normal_force`, within the torque limits: a "
                  "small quadratic program on the nominal model (docs/controllers.md, \"The contact torque filter\"); "
                  "`none`: the law's torque as it is")
                  .choices(enumChoices(kTorqueFilterNames)));
  t.push_back(KeyRow(
                  "torque_filter_friction_ratio", Type::Real, "",
                  [](Scenario& s, const ScenarioValue& v) {
                    s.torque_filter_settings.friction_ratio = real(v);
                  },
                  nullptr,
                  "`torque_filter = contact`: the largest `abs(F_x) / F_y` the filter lets the nominal model predict "
                  "(a margin below the floor's `friction_coefficient` for the model error)")
                  .range(0, 1e6, LowerBound::Exclusive));
  t.push_back(KeyRow(
                  "torque_filter_normal_force", Type::Real, "of the weight",
                  [](Scenario& s, const ScenarioValue& v) {
                    s.torque_filter_settings.normal_force_fraction = real(v);
                  },
                  nullptr,
                  "`torque_filter = contact`: the least normal force the filter lets the nominal model predict, as a "
                  "fraction of the robot's nominal weight")
                  .range(0, 100));
  // The names and parameters of the controller and the gait: checked by their registries when the
  // run is built, echoed with the resolved parameters (scenarioToJson).
  t.push_back(KeyRow(
                  "controller", Type::Name, "",
                  [](Scenario& s, const ScenarioValue& v) {
                    if (text(v) != s.controller) s.controller_parameters.clear();
                    s.controller = text(v);
                  },
                  nullptr, "the control law")
                  .notes("", "a registered controller (`biped list`)"));
  t.push_back(KeyRow("controller.<parameter>", Type::Parameter, "per parameter (`biped list`)", nullptr, nullptr,
                     "a parameter of the chosen controller; an unknown name lists the valid ones")
                  .notes("`controllers/gains/*.toml` and the code", "per parameter"));
  t.push_back(
      KeyRow(
          "gait", Type::Name, "",
          [](Scenario& s, const ScenarioValue& v) {
            if (text(v) != s.gait) s.gait_parameters.clear();
            s.gait = text(v);
          },
          nullptr, "the reference pattern (docs/gaits.md)")
          .notes("",
                 "`steady`, `gather` (nine-link structure), `hold` (any robot), `hzd` (a gait file) (`biped list`)"));
  t.push_back(KeyRow("gait.<parameter>", Type::Parameter, "per parameter", nullptr, nullptr,
                     "a parameter of the chosen gait (`steps`, `step_time`, `landing_speed`, ...)")
                  .notes("the gait's defaults", "per parameter"));
}

std::vector<ScenarioKey> keyTable() {
  std::vector<ScenarioKey> t;
  addModelKeys(t);
  addSimulationKeys(t);
  addLimitKeys(t);
  addEventAndRobotLimitKeys(t);
  addControlKeys(t);
  return t;
}

// The row of `key` and, for a parameter, the parameter's name; nullptr when there is none.
const ScenarioKey* findKey(const std::string& key, std::string& parameter) {
  for (const char* owner : {"controller.", "gait."})
    if (key.rfind(owner, 0) == 0) {
      parameter = key.substr(std::string(owner).size());
      for (const ScenarioKey& k : scenarioKeyTable())
        if (k.name == std::string(owner) + "<parameter>") return &k;
    }
  for (const ScenarioKey& k : scenarioKeyTable())
    if (k.name == key) return &k;
  return nullptr;
}

// Every key a setting may name, for messages: the plain keys, then the names and parameter patterns.
std::vector<std::string> settingNames() {
  std::vector<std::string> names;
  for (const ScenarioKey& k : scenarioKeyTable()) names.push_back(k.name);
  return names;
}

[[noreturn]] void unknownKey(const std::string& key) {
  throw ScenarioError("unknown scenario key '" + key + "'; valid: " + validNamesText(key, settingNames()));
}

// Applies a value read for `k`: a parameter is stored as text for its registry; a choice's own
// parser names the valid ones.
void apply(Scenario& s, const ScenarioKey& k, const std::string& key, const std::string& parameter,
           ScenarioValue value) {
  if (k.type == Type::Parameter) {
    (key.rfind("controller.", 0) == 0 ? s.controller_parameters : s.gait_parameters)[parameter] = text(value);
    return;
  }
  try {
    k.set(s, value);
  } catch (const std::invalid_argument& e) {
    throw ScenarioError("scenario key '" + key + "': " + e.what());
  }
}

ScenarioValue fromText(const ScenarioKey& k, const std::string& text) {
  const std::string what = "scenario key '" + k.name + "'";
  try {
    switch (k.type) {
      case Type::Real:
        return requireNumber(text, "", what, k.min, k.max, k.lower);
      case Type::Integer:
        return static_cast<std::int64_t>(requireInteger(text, "", what, k.min, k.max));
      case Type::Boolean:
        if (text != "true" && text != "false")
          throw ScenarioError(what + " = '" + text + "' is not valid; valid: true, false");
        return text == "true";
      default:
        return text;
    }
  } catch (const NumericInputError& e) {
    throw ScenarioError(e.what());
  }
}

// A parameter's text as its registry takes it: numbers in shortest form, lists comma-separated.
std::string parameterText(const json& v, const std::string& what) {
  if (v.is_string()) return v.get<std::string>();
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  if (v.is_number_integer()) return std::to_string(v.get<long long>());
  if (v.is_number()) return shortestText(v.get<double>());
  if (v.is_array() && !v.empty()) {
    std::string out;
    for (const auto& e : v) {
      if (!e.is_number()) throw ScenarioError(what + " = " + v.dump() + ": a list holds numbers only");
      out += (out.empty() ? "" : ",") + parameterText(e, what);
    }
    return out;
  }
  throw ScenarioError(what + " = " + v.dump() + " must be a number, string, boolean or non-empty list of numbers");
}

ScenarioValue fromJson(const ScenarioKey& k, const json& v) {
  const std::string what = "scenario key '" + k.name + "'";
  const auto wrong = [&](const char* expected) {
    return ScenarioError(what + " = " + v.dump() + " must be " + expected);
  };
  try {
    switch (k.type) {
      case Type::Real:
        if (!v.is_number()) throw wrong("a number");
        return requireFinite(v.get<double>(), "", what, k.min, k.max, k.lower);
      case Type::Integer:
        if (!v.is_number_integer()) throw wrong("an integer");
        return static_cast<std::int64_t>(requireInteger(std::to_string(v.get<long long>()), "", what, k.min, k.max));
      case Type::Boolean:
        if (!v.is_boolean()) throw wrong("true or false");
        return v.get<bool>();
      case Type::Parameter:
        return parameterText(v, what);
      default:
        if (!v.is_string()) throw wrong("a string");
        return v.get<std::string>();
    }
  } catch (const NumericInputError& e) {
    throw ScenarioError(e.what());
  }
}

json jsonOf(const TomlValue& v) {
  switch (v.kind()) {
    case TomlValue::Kind::String:
      return v.string();
    case TomlValue::Kind::Integer:
      return v.integer(std::numeric_limits<std::int64_t>::min(), std::numeric_limits<std::int64_t>::max());
    case TomlValue::Kind::Float:
      return v.number();
    case TomlValue::Kind::Boolean:
      return v.boolean();
    case TomlValue::Kind::Array: {
      json a = json::array();
      for (const TomlValue& e : v.array()) a.push_back(jsonOf(e));
      return a;
    }
    default:
      v.fail("must be a number, string, boolean or list of numbers");
  }
}

// A setting of a scenario file, at its line: the value of the key's type, then applied.
void applyTomlSetting(Scenario& s, const std::string& key, const TomlValue& value) {
  std::string parameter;
  const ScenarioKey* k = findKey(key, parameter);
  if (!k) value.fail(unknownKeyMessage(key, settingNames()));
  ScenarioValue typed;
  switch (k->type) {
    case Type::Real:
      typed = value.number(k->min, k->max, k->lower);
      break;
    case Type::Integer:
      typed = value.integer(static_cast<std::int64_t>(k->min), static_cast<std::int64_t>(k->max));
      break;
    case Type::Boolean:
      typed = value.boolean();
      break;
    case Type::Parameter:
      try {
        typed = parameterText(jsonOf(value), "parameter '" + parameter + "'");
      } catch (const ScenarioError& e) {
        value.fail(e.what());
      }
      break;
    default:
      typed = value.string();
  }
  try {
    apply(s, *k, key, parameter, std::move(typed));
  } catch (const ScenarioError& e) {
    value.fail(e.what());
  }
}

// [controller] or [gait]: name = "...", [*.parameters] KEY = VALUE.
void readChoice(Scenario& s, const TomlTable& table, const std::string& part) {
  table.allowOnly({"name", "parameters"});
  if (const std::optional<TomlValue> name = table.find("name")) applyTomlSetting(s, part, *name);
  if (const std::optional<TomlTable> parameters = table.findTable("parameters"))
    for (const auto& [key, value] : parameters->entries()) applyTomlSetting(s, part + "." + key, value);
}

Scenario readScenario(const TomlTable& root, const std::string& path) {
  root.allowOnly({"scenario", "controller", "gait"});
  Scenario s;
  if (const std::optional<TomlTable> t = root.findTable("scenario"))
    for (const auto& [key, value] : t->entries()) applyTomlSetting(s, key, value);
  for (const char* part : {"controller", "gait"})
    if (const std::optional<TomlTable> t = root.findTable(part)) readChoice(s, *t, part);
  // A relative robot path that names no shipped robot (the key's setter tried) is relative to the file.
  namespace fs = std::filesystem;
  const fs::path robot(s.robot_path);
  if (robot.is_relative()) s.robot_path = (fs::path(path).parent_path() / robot).string();
  return s;
}

std::string cellText(const json& v) {
  if (v.is_string()) return "`" + v.get<std::string>() + "`";
  if (v.is_boolean()) return v.get<bool>() ? "`true`" : "`false`";
  if (v.is_number_float()) return shortestText(v.get<double>());
  return v.dump();
}

// The docs' default and valid columns of a key: its notes, else from a default scenario on the
// shipped nine-link robot and its range or choices.
std::pair<std::string, std::string> defaultAndValid(const ScenarioKey& k, const json& defaults) {
  std::string value;
  if (k.type == Type::Name)
    value = cellText(k.name == "controller" ? json(Scenario{}.controller) : json(Scenario{}.gait));
  else if (defaults.contains(k.name))
    value = cellText(defaults.at(k.name));
  std::string default_text = k.default_note.empty() ? value
                             : value.empty()        ? k.default_note
                                                    : k.default_note + " (" + value + " in `nine_link.toml`)";
  std::string valid = k.valid_note;
  if (valid.empty()) {
    if (k.type == Type::Real) valid = rangeText(k.min, k.max, k.lower);
    if (k.type == Type::Integer) valid = "integer in " + rangeText(k.min, k.max);
    if (k.type == Type::Boolean) valid = "`true`, `false`";
    for (const std::string& c : k.choices) valid += (valid.empty() ? "`" : ", `") + c + "`";
  }
  return {default_text, valid};
}

}  // namespace

const std::vector<ScenarioKey>& scenarioKeyTable() {
  static const std::vector<ScenarioKey> table = keyTable();
  return table;
}

const std::vector<std::string>& scenarioKeys() {
  static const std::vector<std::string> keys = [] {
    std::vector<std::string> out;
    for (const ScenarioKey& k : scenarioKeyTable())
      if (k.type != Type::Name && k.type != Type::Parameter) out.push_back(k.name);
    return out;
  }();
  return keys;
}

std::string paperScenarioPath() { return dataPath("experiments/scenarios/paper.toml"); }
std::string walkingScenarioPath() { return dataPath("experiments/scenarios/walking.toml"); }

void applyScenarioSetting(Scenario& s, const std::string& key, const std::string& text) {
  std::string parameter;
  const ScenarioKey* k = findKey(key, parameter);
  if (!k) unknownKey(key);
  apply(s, *k, key, parameter, k->type == Type::Parameter ? ScenarioValue(text) : fromText(*k, text));
}

void applyScenarioValue(Scenario& s, const std::string& key, const json& value) {
  std::string parameter;
  const ScenarioKey* k = findKey(key, parameter);
  if (!k) unknownKey(key);
  apply(s, *k, key, parameter, fromJson(*k, value));
}

Scenario loadScenario(const std::string& path) {
  return withTomlErrorsAs<ScenarioError>([&] {
    const std::optional<TomlTable> root = readTomlFile(path);
    if (!root) throw TomlInputError(path + ": cannot open the scenario file");
    return readScenario(*root, path);
  });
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

json scenarioToJson(const Scenario& s, const RobotDescription& robot,
                    const std::map<std::string, std::string>& controller_resolved,
                    const std::map<std::string, std::string>& gait_resolved) {
  json j;
  for (const ScenarioKey& k : scenarioKeyTable())
    if (k.echo) k.echo(j, s, robot);
  j["controller"] = {{"name", s.controller},
                     {"parameters", controller_resolved.empty() ? s.controller_parameters : controller_resolved}};
  j["gait"] = {{"name", s.gait}, {"parameters", gait_resolved.empty() ? s.gait_parameters : gait_resolved}};
  return j;
}

std::string scenarioKeysMarkdown() {
  const json defaults = scenarioToJson(Scenario{}, loadRobotDescription(defaultRobotPath()), {}, {});
  std::string md = "| key | unit | default | valid | meaning |\n|---|---|---|---|---|\n";
  for (const ScenarioKey& k : scenarioKeyTable()) {
    const auto [default_text, valid] = defaultAndValid(k, defaults);
    std::string name = "`" + k.name + "`";
    if (k.type == Type::Name) name += " (`[" + k.name + "] name`)";
    if (k.type == Type::Parameter)
      name =
          "`" + k.name.substr(0, k.name.find('.')) + ".P` (`[" + k.name.substr(0, k.name.find('.')) + ".parameters]`)";
    md += "| " + name + " | " + (k.unit.empty() ? "-" : k.unit) + " | " + default_text + " | " + valid + " | " +
          k.description + " |\n";
  }
  return md;
}

}  // namespace biped

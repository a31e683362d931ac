// The session: the one path from what a user asks for to runs and their results, shared by every
// front end (the `biped` command line, the Python module) and by the sweeps and the reproduction.
//
//   Session session({"my_law.so"});                        // plugins, loaded once
//   const Scenario s = session.scenario({"experiments/scenarios/paper.toml", {}, "ctc", {}, {{"alpha", "0.5"}}});
//   const ScenarioRun run = session.run(s);                  // robot parsed once per session
//
// It loads each robot once (a constant RobotModel, keyed by its file and the scenario's actual-
// model settings) with the registries of its controllers (the built-ins with the robot's gains,
// then the plugins) and gaits; it turns a scenario file plus overrides into a Scenario, resolves
// names and paths, builds a run from the registries and runs it. Gaits are immutable and shared
// between runs of the same configuration (a few are kept). Thread-safe: a sweep's workers share one.
#pragma once

#include "controllers/controller_registry.hpp"
#include "experiments/engine/closed_loop.hpp"
#include "experiments/engine/scenario.hpp"
#include "gaits/builtin_gaits.hpp"

#include <nlohmann/json.hpp>

#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace biped {

// What a front end asks for, applied in the command line's order: the scenario file, then the
// robot, the controller and the gait, then every setting in order, then the seed.
struct ScenarioRequest {
  std::string scenario_file;  // empty: experiments/scenarios/paper.toml
  std::string robot;          // empty: the scenario's
  std::string controller;     // empty: the scenario's
  std::string gait;           // empty: the scenario's
  std::vector<std::pair<std::string, std::string>> settings;  // key, value as `--set key=value`
  std::optional<unsigned long> seed;
};

// One robot as the session holds it.
struct RobotContext {
  std::shared_ptr<const RobotModel> model;
  ControllerRegistry controllers{"controller"};
  gaits::GaitRegistry gaits{"gait"};
};
// The registries of a robot: the built-in controllers with the robot's gains files, then every
// plugin's, and the built-in gaits. Throws GainsFileError, PluginError.
std::unique_ptr<RobotContext> makeRobotContext(std::shared_ptr<const RobotModel> model,
                                               const std::vector<std::string>& plugins);

// What a run is made of, built through the registries; `Session::run` runs it once, a benchmark
// many times (simulateClosedLoop resets the controller).
struct PreparedRun {
  std::shared_ptr<const RobotModel> robot;
  std::shared_ptr<const gaits::Gait> gait;
  std::unique_ptr<Controller> controller;
  UncertaintyLevels levels;
  SimulationSettings simulation;         // max_records derived from max_timeseries_bytes
  nlohmann::ordered_json configuration;  // the scenario with every parameter resolved
};

struct ScenarioRun {
  SimulationResult result;
  std::shared_ptr<const RobotModel> robot;  // the robot it ran (the scenario's actual-model settings)
  nlohmann::ordered_json configuration;  // the scenario with every parameter resolved
  Ground ground;                         // the floor the run was on
  std::optional<Ground> gait_ground;     // the floor its gait was designed for, if any
  SimulationSettings::RecordFormat record_format = SimulationSettings::RecordFormat::Csv;  // its time series' file
};
// A prepared run's result with its configuration and floors.
ScenarioRun scenarioRun(const PreparedRun& prepared, SimulationResult result);

// A controller made outside the registries (the Python module's controllers written in Python):
// the run uses it in place of the scenario's, and its configuration names it `name`, without
// parameters.
struct SuppliedController {
  std::string name;
  std::unique_ptr<Controller> controller;
};

class Session {
 public:
  // Plugins (controller shared libraries) are loaded into every robot's controller registry.
  explicit Session(std::vector<std::string> plugins = {});
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  const std::vector<std::string>& plugins() const { return plugins_; }

  // The scenario of a request. Bad keys and values are ScenarioErrors naming the file and key.
  Scenario scenario(const ScenarioRequest& request) const;

  // The robot of a scenario (its file with the scenario's mass policy, floor and mass-rate term),
  // or a robot file as it is; loaded once, then shared.
  const RobotContext& robot(const Scenario& scenario);
  const RobotContext& robot(const std::string& path);

  // The scenario's configuration with every parameter resolved, without running it: bad names or
  // parameters throw (ParameterError, std::invalid_argument), so a sweep checks all its runs first.
  nlohmann::ordered_json configuration(const Scenario& scenario);
  // The part of it the registries resolve, alone (faster: no JSON): every controller and gait
  // parameter as text, by name. Throws like configuration().
  struct ResolvedParameterText {
    std::map<std::string, std::string> controller, gait;
  };
  ResolvedParameterText resolvedParameters(const Scenario& scenario);
  // Throws like configuration(), and ScenarioError for a time series beyond max_timeseries_bytes.
  PreparedRun prepare(const Scenario& scenario, SuppliedController supplied = {});
  // stop: ends the run at its next sample once requested (status interrupted; stop_request.hpp).
  ScenarioRun run(const Scenario& scenario, SuppliedController supplied = {}, const StopRequest* stop = nullptr);

 private:
  const RobotContext& robotContext(const std::string& key, RobotDescription description);
  std::shared_ptr<const gaits::Gait> gait(const RobotContext& robot, const Scenario& scenario,
                                          const ParameterSet& parameters);

  std::vector<std::string> plugins_;
  std::mutex mutex_;
  std::map<std::string, std::unique_ptr<RobotContext>> robots_;
  // The most recently used gaits, newest last: (robot, gait name, resolved parameters) -> gait.
  std::vector<std::pair<std::string, std::shared_ptr<const gaits::Gait>>> gaits_;
};

}  // namespace biped

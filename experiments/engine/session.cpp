#include "experiments/engine/session.hpp"

#include "biped/support/number_text.hpp"
#include "controllers/plugin_loader.hpp"
#include "experiments/engine/run_outputs.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace biped {

namespace {

// The gaits kept for reuse: a sweep's runs mostly share a few configurations, and a gait for the
// zero dynamics costs thousands of nominal evaluations to build.
constexpr std::size_t kGaitsKept = 8;

struct ResolvedParameters {
  ParameterSet controller, gait;
};

ResolvedParameters resolveRunParameters(const Scenario& scenario, const RobotContext& robot, bool supplied_controller) {
  if (supplied_controller) {
    if (!scenario.controller_parameters.empty())
      throw ScenarioError("controller." + scenario.controller_parameters.begin()->first +
                          " is set, but the controller is supplied (an object, not a registered name): its "
                          "parameters are its own");
    return {ParameterSet{}, robot.gaits.resolve(scenario.gait, scenario.gait_parameters)};
  }
  // The scenario's seed feeds a controller's own `seed` unless that is set explicitly.
  std::map<std::string, std::string> controller_overrides = scenario.controller_parameters;
  for (const auto& spec : robot.controllers.find(scenario.controller).parameters)
    if (spec.name == "seed" && !controller_overrides.count("seed")) controller_overrides["seed"] = std::to_string(scenario.seed);
  return {robot.controllers.resolve(scenario.controller, controller_overrides),
          robot.gaits.resolve(scenario.gait, scenario.gait_parameters)};
}

// The settings of the run, with max_records from max_timeseries_bytes: rows of the widest kind
// (every column kMaxCsvNumberBytes). A run whose rows by its planned end (every record_every-th
// sample, the first of every step and the last) would exceed them is refused before it starts.
SimulationSettings limitTimeseries(const gaits::Gait& gait, int dof, SimulationSettings sim) {
  if (!sim.keep_samples || sim.max_timeseries_bytes <= 0) return sim;
  const double columns = static_cast<double>(maxTimeseriesColumns(dof));
  const double max_rows = std::floor(sim.max_timeseries_bytes / (kMaxCsvNumberBytes * columns));
  const double end_time = runEnd(gait, sim).planned_s;
  const double samples = std::floor(end_time / sim.sample_period_s) + 1.0;
  const double rows = std::ceil(samples / sim.record_every) + gait.stepCount() + 1.0;
  if (rows > max_rows)
    throw ScenarioError("the time series could have " + shortestText(rows) + " rows of " + shortestText(columns) +
                        " columns (the run's end " + shortestText(end_time) + " s / sample_period " +
                        shortestText(sim.sample_period_s) + " s / record_every " + std::to_string(sim.record_every) +
                        "), up to " + shortestText(std::ceil(rows * columns * kMaxCsvNumberBytes / 1e6)) +
                        " MB, above scenario key 'max_timeseries_bytes' = " + shortestText(sim.max_timeseries_bytes) +
                        "; raise record_every, shorten duration or the gait, or raise max_timeseries_bytes (0: no limit)");
  sim.max_records = static_cast<long>(std::max(1.0, max_rows));
  return sim;
}

}  // namespace

Session::Session(std::vector<std::string> plugins) : plugins_(std::move(plugins)) {}

Scenario Session::scenario(const ScenarioRequest& request) const {
  Scenario s = loadScenario(request.scenario_file.empty() ? paperScenarioPath() : request.scenario_file);
  if (!request.robot.empty()) applyScenarioSetting(s, "robot", request.robot);
  if (!request.controller.empty()) applyScenarioSetting(s, "controller", request.controller);
  if (!request.gait.empty()) applyScenarioSetting(s, "gait", request.gait);
  for (const auto& [key, value] : request.settings) applyScenarioSetting(s, key, value);
  if (request.seed) applyScenarioSetting(s, "seed", std::to_string(*request.seed));
  return s;
}

std::unique_ptr<RobotContext> makeRobotContext(std::shared_ptr<const RobotModel> model,
                                               const std::vector<std::string>& plugins) {
  auto context = std::make_unique<RobotContext>();
  context->model = std::move(model);
  registerBuiltinControllers(context->controllers, context->model->description());
  for (const auto& plugin : plugins) loadControllerPlugin(plugin, context->controllers);
  gaits::registerBuiltinGaits(context->gaits, context->model);
  return context;
}

const RobotContext& Session::robotContext(const std::string& key, RobotDescription description) {
  std::unique_ptr<RobotContext> context = makeRobotContext(RobotModel::make(std::move(description)), plugins_);
  const std::lock_guard<std::mutex> lock(mutex_);
  // Another thread may have built the same robot meanwhile: the first one stays.
  return *robots_.emplace(key, std::move(context)).first->second;
}

const RobotContext& Session::robot(const Scenario& scenario) {
  const std::string key = "scenario|" + scenarioRobotKey(scenario);
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (const auto it = robots_.find(key); it != robots_.end()) return *it->second;
  }
  return robotContext(key, withScenarioActualModel(loadRobotDescription(scenario.robot_path), scenario));
}

const RobotContext& Session::robot(const std::string& path) {
  const std::string key = "file|" + path;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (const auto it = robots_.find(key); it != robots_.end()) return *it->second;
  }
  return robotContext(key, loadRobotDescription(path));
}

std::shared_ptr<const gaits::Gait> Session::gait(const RobotContext& robot, const Scenario& scenario,
                                                 const ParameterSet& parameters) {
  std::string key = std::to_string(reinterpret_cast<std::uintptr_t>(&robot)) + "|" + scenario.gait;
  for (const auto& [name, value] : parameters.asText()) key += "|" + name + "=" + value;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    const auto it = std::find_if(gaits_.begin(), gaits_.end(), [&](const auto& g) { return g.first == key; });
    if (it != gaits_.end()) {
      std::rotate(it, it + 1, gaits_.end());  // the most recently used last
      return gaits_.back().second;
    }
  }
  std::shared_ptr<const gaits::Gait> made = robot.gaits.find(scenario.gait).make(parameters);
  const std::lock_guard<std::mutex> lock(mutex_);
  if (gaits_.size() == kGaitsKept) gaits_.erase(gaits_.begin());
  gaits_.emplace_back(key, made);
  return made;
}

nlohmann::ordered_json Session::configuration(const Scenario& scenario) {
  const RobotContext& robot = this->robot(scenario);
  const ResolvedParameters p = resolveRunParameters(scenario, robot, false);
  return scenarioToJson(scenario, robot.model->description(), p.controller.asText(), p.gait.asText());
}

Session::ResolvedParameterText Session::resolvedParameters(const Scenario& scenario) {
  const ResolvedParameters p = resolveRunParameters(scenario, robot(scenario), false);
  return {p.controller.asText(), p.gait.asText()};
}

PreparedRun Session::prepare(const Scenario& scenario, SuppliedController supplied) {
  const RobotContext& robot = this->robot(scenario);
  const bool is_supplied = supplied.controller != nullptr;
  const ResolvedParameters resolved = resolveRunParameters(scenario, robot, is_supplied);
  PreparedRun p;
  p.robot = robot.model;
  p.gait = gait(robot, scenario, resolved.gait);
  p.controller = is_supplied ? std::move(supplied.controller)
                             : robot.controllers.find(scenario.controller).make(resolved.controller);
  if (scenario.torque_filter == TorqueFilter::Contact)
    p.controller = std::make_unique<ContactTorqueFilteredController>(std::move(p.controller), scenario.torque_filter_settings);
  p.levels = scenario.levels;
  p.simulation = limitTimeseries(*p.gait, robot.model->dof(), scenario.simulation);
  Scenario named = scenario;
  if (is_supplied) named.controller = supplied.name;
  p.configuration =
      scenarioToJson(named, robot.model->description(), resolved.controller.asText(), resolved.gait.asText());
  return p;
}

ScenarioRun scenarioRun(const PreparedRun& prepared, SimulationResult result) {
  ScenarioRun run;
  run.configuration = prepared.configuration;
  run.robot = prepared.robot;
  run.ground = prepared.simulation.ground;
  run.gait_ground = prepared.gait->designedGround();
  run.record_format = prepared.simulation.record_format;
  run.result = std::move(result);
  return run;
}

ScenarioRun Session::run(const Scenario& scenario, SuppliedController supplied, const StopRequest* stop) {
  PreparedRun p = prepare(scenario, std::move(supplied));
  p.simulation.stop_request = stop;
  return scenarioRun(p, simulateClosedLoop(p.robot, p.levels, *p.gait, *p.controller, p.simulation));
}

}  // namespace biped

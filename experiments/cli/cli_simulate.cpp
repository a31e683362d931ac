#include "experiments/cli/cli_simulate.hpp"
#include "experiments/cli/cli_common.hpp"

#include "biped/support/parameters.hpp"
#include "controllers/plugin_loader.hpp"
#include "experiments/cli/cli_animate.hpp"
#include "experiments/engine/scenario_runner.hpp"

#include <iostream>
#include <memory>
#include <sstream>

namespace biped {

namespace {

struct SimulateOptions {
  ScenarioOptions scenario;
  std::string out;
  std::string animate;  // FILE.html|.gif|.mp4 written after the run (cli_animate.hpp)
  std::string python = "/usr/bin/python3";
};

void runSimulate(const SimulateOptions& o) {
  const Scenario scenario = scenarioFromOptions(o.scenario);
  const RobotDescription robot = loadScenarioRobot(scenario);
  const ControllerRegistry controllers = controllersWithPlugins(robot, o.scenario.plugins);
  gaits::GaitRegistry gait_registry("gait");
  gaits::registerBuiltinGaits(gait_registry, robot);
  if (!o.animate.empty()) checkAnimationOutput(o.animate, o.python);
  requireWritableDirectory(o.out, "--out");  // before the run spends its time
  const ScenarioRun run = runScenario(scenario, controllers, gait_registry);
  writeRunOutputs(run, o.out);
  const SimulationResult& r = run.result;
  std::cerr << "simulate: " << scenario.controller << " on " << scenario.gait << ": status " << r.status
            << (r.error.empty() ? "" : " (" + r.error + ")") << ", " << r.steps_completed << " steps, t_end "
            << r.end_time << " s, real-time factor " << (r.wall_time_s > 0 ? r.end_time / r.wall_time_s : 0.0)
            << "; wrote " << o.out << "/timeseries.csv and summary.json\n";
  if (!o.animate.empty() && !r.records.empty()) {
    std::ostringstream title;
    title.precision(4);
    title << scenario.controller << ": gait " << scenario.gait << ", status " << r.status << ", t = 0 .. " << r.end_time << " s";
    writeAnimationFile(r.records, robot, title.str(), o.animate, 0.0, o.python);
    std::cerr << "simulate: wrote " << o.animate << "\n";
  }
  if (stoppedShortOfResult(r))
    throw std::runtime_error("run stopped: " + r.error + " (partial results written)");
}

}  // namespace

ControllerRegistry controllersWithPlugins(const RobotDescription& robot, const std::vector<std::string>& plugins) {
  ControllerRegistry registry("controller");
  registerBuiltinControllers(registry, robot);
  for (const auto& p : plugins) loadControllerPlugin(p, registry);
  return registry;
}

void addScenarioOptions(CLI::App& cmd, ScenarioOptions& o) {
  cmd.add_option("--config", o.config, "scenario file (TOML); default experiments/scenarios/paper.toml")
      ->check(CLI::ExistingFile);
  cmd.add_option("--set", o.sets,
                 "override a scenario key (alpha=0.5, sample_period=1e-4, mode=single-support) or a parameter "
                 "(controller.K1=..., gait.steps=6); repeatable");
  cmd.add_option("--plugin", o.plugins, "load controllers from this shared library; repeatable")->check(CLI::ExistingFile);
  cmd.add_option("--robot", o.robot, "robot file (TOML), the scenario key robot; default: the scenario's")
      ->check(CLI::ExistingFile);
  cmd.add_option("--seed", o.seed, "random seed (SRWNN initial weights); default: the scenario's")->check(integerIn(0, 4294967295.0));
}

std::string scenarioFilePath(const ScenarioOptions& o) { return o.config.empty() ? paperScenarioPath() : o.config; }

Scenario scenarioFromOptions(const ScenarioOptions& o) {
  Scenario scenario = loadScenario(scenarioFilePath(o));
  if (!o.robot.empty()) applyScenarioSetting(scenario, "robot", o.robot);
  if (!o.controller.empty()) applyScenarioSetting(scenario, "controller", o.controller);
  if (!o.gait.empty()) applyScenarioSetting(scenario, "gait", o.gait);
  for (const auto& s : o.sets) {
    const auto [key, value] = parseAssignment(s);
    applyScenarioSetting(scenario, key, value);
  }
  if (o.seed >= 0) applyScenarioSetting(scenario, "seed", std::to_string(o.seed));
  return scenario;
}

void addSimulateCommand(CLI::App& app) {
  auto o = std::make_shared<SimulateOptions>();
  CLI::App* cmd = app.add_subcommand("simulate", "Run one closed-loop scenario: actual plant, gait and controller");
  cmd->add_option("--controller", o->scenario.controller, "controller name (biped list); default: the scenario's");
  cmd->add_option("--gait", o->scenario.gait, "gait name (biped list); default: the scenario's");
  addScenarioOptions(*cmd, o->scenario);
  cmd->add_option("--out", o->out, "output directory for timeseries.csv and summary.json")->required();
  cmd->add_option("--animate", o->animate, "also write the animated walk: FILE.html, FILE.gif or FILE.mp4 (biped animate)");
  cmd->add_option("--python", o->python, "Python 3 interpreter for --animate FILE.gif|.mp4")->capture_default_str();
  cmd->callback([o] { runSimulate(*o); });
}

void addListCommand(CLI::App& app) {
  auto plugins = std::make_shared<std::vector<std::string>>();
  auto robot_path = std::make_shared<std::string>(defaultRobotPath());
  CLI::App* cmd = app.add_subcommand("list", "List every controller and gait with its parameters and defaults");
  cmd->add_option("--plugin", *plugins, "also list the controllers of this plugin; repeatable")->check(CLI::ExistingFile);
  cmd->add_option("--robot", *robot_path, "the robot whose gains are the controllers' defaults")
      ->check(CLI::ExistingFile)
      ->capture_default_str();
  cmd->callback([plugins, robot_path] {
    const RobotDescription robot = loadRobotDescription(*robot_path);
    const ControllerRegistry controllers = controllersWithPlugins(robot, *plugins);
    gaits::GaitRegistry gait_registry("gait");
    gaits::registerBuiltinGaits(gait_registry, robot);
    std::cout << "Robot " << robot.name << " (" << robot.source << "), joints:";
    for (const JointData& joint : robot.joints) std::cout << " " << joint.name;
    std::cout << "\n\n";
    std::cout << "Controllers (--controller NAME, parameters as --set controller.KEY=VALUE):\n";
    for (const auto& e : controllers.entries())
      std::cout << "\n  " << e.name << ": " << e.summary << "\n" << describeParameters(e.parameters, "    ");
    std::cout << "\nGaits (--gait NAME, parameters as --set gait.KEY=VALUE):\n";
    for (const auto& e : gait_registry.entries())
      std::cout << "\n  " << e.name << ": " << e.summary << "\n" << describeParameters(e.parameters, "    ");
    std::cout << "\nScenario keys (--set KEY=VALUE):";
    for (const auto& k : scenarioKeys()) std::cout << " " << k;
    std::cout << "\n";
  });
}

}  // namespace biped

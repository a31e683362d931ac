#include "experiments/cli/cli_simulate.hpp"
#include "experiments/cli/cli_common.hpp"

#include "biped/support/parameters.hpp"
#include "experiments/engine/run_outputs.hpp"
#include "experiments/engine/stop_request.hpp"
#include "experiments/report/animation_output.hpp"

#include <iostream>
#include <memory>
#include <sstream>

namespace biped {

namespace {

struct SimulateOptions {
  ScenarioOptions scenario;
  std::string out;
  std::string animate;  // FILE.html|.gif|.mp4 written after the run (report/animation_output.hpp)
  std::string python = "/usr/bin/python3";
};

void runSimulate(const SimulateOptions& o) {
  Session session(o.scenario.plugins);
  const Scenario scenario = session.scenario(scenarioRequest(o.scenario));
  if (!o.animate.empty()) checkAnimationOutput(o.animate, o.python);
  requireWritableDirectory(o.out, "--out");  // before the run spends its time
  // SIGINT/SIGTERM end the run at its next sample like max_wall_time: its partial results are
  // written, then the command exits 128 + the signal. Armed before the lock is taken, so that a
  // signal to a process whose lock is visible never kills it mid-way.
  StopRequest stop;
  const StopOnSignals signals(stop);
  const RunDirectoryLock lock(o.out, "biped simulate");
  const ScenarioRun run = session.run(scenario, {}, &stop);
  writeRunOutputs(run, o.out);
  if (run.gait_ground && *run.gait_ground != run.ground)
    std::cerr << "simulate: note: gait " << scenario.gait << " was designed for a ground of friction_coefficient "
              << run.gait_ground->friction_coefficient << " and min_normal_force " << run.gait_ground->min_normal_force_N
              << " N; this run's is " << run.ground.friction_coefficient << " and " << run.ground.min_normal_force_N
              << " N (summary.json: ground)\n";
  const SimulationResult& r = run.result;
  std::cerr << "simulate: " << scenario.controller << " on " << scenario.gait << ": status " << toString(r.status)
            << (r.error.empty() ? "" : " (" + r.error + ")") << ", " << r.steps_completed << " steps, t_end "
            << r.end_time << " s, real-time factor " << (r.wall_time_s > 0 ? r.end_time / r.wall_time_s : 0.0)
            << "; wrote " << timeseriesFile(o.out) << " and summary.json\n";
  if (!o.animate.empty() && !r.records.empty()) {
    std::ostringstream title;
    title.precision(4);
    title << scenario.controller << ": gait " << scenario.gait << ", status " << toString(r.status) << ", t = 0 .. "
          << r.end_time << " s";
    writeAnimationFile(r.records, session.robot(scenario).model->description(), title.str(), o.animate, 0.0, o.python);
    std::cerr << "simulate: wrote " << o.animate << "\n";
  }
  if (r.status == RunStatus::Interrupted) {
    std::cerr << "simulate: " << r.error << ": partial results written to " << o.out << "\n";
    throw CLI::RuntimeError(128 + stop.signal());
  }
  if (stoppedShortOfResult(r))
    throw std::runtime_error("run stopped: " + r.error + " (partial results written)");
}

void printList(const std::string& robot_path, const std::vector<std::string>& plugins) {
  Session session(plugins);
  const RobotContext& robot = session.robot(robot_path);
  const RobotDescription& description = robot.model->description();
  std::cout << "Robot " << description.name << " (" << description.source << "), joints:";
  for (const JointData& joint : description.joints) std::cout << " " << joint.name;
  std::cout << "\n\n";
  std::cout << "Controllers (--controller NAME, parameters as --set controller.KEY=VALUE):\n";
  for (const auto& e : robot.controllers.entries())
    std::cout << "\n  " << e.name << ": " << e.summary << "\n" << describeParameters(e.parameters, "    ");
  std::cout << "\nGaits (--gait NAME, parameters as --set gait.KEY=VALUE):\n";
  for (const auto& e : robot.gaits.entries())
    std::cout << "\n  " << e.name << ": " << e.summary << "\n" << describeParameters(e.parameters, "    ");
  std::cout << "\nScenario keys (--set KEY=VALUE):";
  for (const auto& k : scenarioKeys()) std::cout << " " << k;
  std::cout << "\n";
}

}  // namespace

void addSimulateCommand(CLI::App& app) {
  auto o = std::make_shared<SimulateOptions>();
  CLI::App* cmd = app.add_subcommand("simulate", "Run one closed-loop scenario: actual plant, gait and controller");
  cmd->add_option("--controller", o->scenario.controller, "controller name (biped list); default: the scenario's");
  cmd->add_option("--gait", o->scenario.gait, "gait name (biped list); default: the scenario's");
  addScenarioOptions(*cmd, o->scenario);
  cmd->add_option("--out", o->out, "output directory for timeseries.csv (or .h5) and summary.json")->required();
  cmd->add_option("--animate", o->animate, "also write the animated walk: FILE.html, FILE.gif or FILE.mp4 (biped animate)");
  cmd->add_option("--python", o->python, "Python 3 interpreter for --animate FILE.gif|.mp4")->capture_default_str();
  cmd->callback([o] { runSimulate(*o); });
}

void addListCommand(CLI::App& app) {
  auto plugins = std::make_shared<std::vector<std::string>>();
  auto robot_path = std::make_shared<std::string>(defaultRobotPath());
  CLI::App* cmd = app.add_subcommand("list", "List every controller and gait with its parameters and defaults");
  cmd->add_option("--plugin", *plugins, "also list the controllers of this plugin; repeatable")->check(CLI::ExistingFile);
  cmd->add_option("--robot", *robot_path, "the robot (file or shipped name) whose gains are the controllers' defaults")
      ->transform(dataFile(DataFileKind::Robot))
      ->capture_default_str();
  cmd->callback([plugins, robot_path] { printList(*robot_path, *plugins); });
}

}  // namespace biped

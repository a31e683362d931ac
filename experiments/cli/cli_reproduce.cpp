// `biped reproduce`: runs the scenario once per controller, keeps each run's outputs in
// DIR/<controller>/, draws the figures with experiments/report/plot_reproduction.py and the walk
// with SvgCanvas, and writes DIR/report.md (experiments/report/reproduction_report.hpp).
#include "experiments/cli/cli_reproduce.hpp"
#include "experiments/cli/shell_command.hpp"
#include "experiments/cli/cli_common.hpp"
#include "experiments/cli/cli_animate.hpp"
#include "biped/support/data_directory.hpp"
#include "biped/support/number_text.hpp"
#include "biped/support/text_file.hpp"

#include "biped/support/parameters.hpp"
#include "experiments/report/reproduction_report.hpp"
#include "experiments/engine/scenario_runner.hpp"
#include "gaits/zero_dynamics_gait.hpp"

#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <set>
#include <sstream>

namespace biped {

namespace {

namespace fs = std::filesystem;

// Before any run: the figures need the interpreter with matplotlib and numpy.
void checkPython(const std::string& python) {
  if (!fs::exists(python))
    throw std::runtime_error("reproduce: python interpreter '" + python +
                             "' not found; install the Debian package python3 (scripts/install-deps.sh) or name one with "
                             "--python");
  if (runShellCommand(shellCommand({python, "-c", "import matplotlib, numpy"}) + " > /dev/null 2>&1") != 0)
    throw std::runtime_error("reproduce: '" + python +
                             "' cannot import matplotlib and numpy; install the Debian packages python3-matplotlib and "
                             "python3-numpy (scripts/install-deps.sh)");
}

std::vector<std::string> splitList(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');) out.push_back(item);
  return out;
}

std::string readFile(const std::string& path) {
  std::optional<std::string> text = readTextFile(path);
  if (!text) throw std::runtime_error(path + ": cannot read");
  return std::move(*text);
}

// The scenario of one controller: the file, the controller, then the --set overrides that apply
// to it (a `controller.K` override goes to every selected controller that has parameter K).
Scenario controllerScenario(const ReproduceOptions& o, const std::string& name, const ControllerRegistry& registry) {
  ScenarioOptions per = o.scenario;
  per.controller = name;
  per.sets.clear();
  const auto& specs = registry.find(name).parameters;
  for (const auto& s : o.scenario.sets) {
    const auto [key, value] = parseAssignment(s);
    if (key.rfind("controller.", 0) == 0 &&
        std::none_of(specs.begin(), specs.end(), [&, k = key](const ParameterSpec& p) { return "controller." + p.name == k; }))
      continue;
    per.sets.push_back(s);
  }
  return scenarioFromOptions(per);
}

void checkOptions(const ReproduceOptions& o, const ControllerRegistry& registry) {
  if (o.controllers.empty()) throw std::invalid_argument("reproduce: --controllers is empty");
  std::set<std::string> seen;
  for (const auto& c : o.controllers) {
    registry.find(c);  // an unknown name lists the valid ones
    if (!seen.insert(c).second) throw std::invalid_argument("reproduce: --controllers names '" + c + "' twice");
  }
  for (const auto& s : o.scenario.sets) {
    const auto [key, value] = parseAssignment(s);
    if (key == "controller")
      throw std::invalid_argument("reproduce: --set controller=... is not allowed; choose the controllers with --controllers");
    if (key.rfind("controller.", 0) != 0) continue;
    const bool used = std::any_of(o.controllers.begin(), o.controllers.end(), [&, k = key](const std::string& c) {
      const auto& specs = registry.find(c).parameters;
      return std::any_of(specs.begin(), specs.end(), [&](const ParameterSpec& p) { return "controller." + p.name == k; });
    });
    if (!used) throw std::invalid_argument("reproduce: --set " + s + ": no selected controller has parameter '" + key.substr(11) + "'");
  }
}

std::string reproduceCommand(const ReproduceOptions& o) {
  std::vector<std::string> words = {"build/bin/biped", "reproduce", "--out", o.out};
  if (!o.scenario.config.empty()) words.insert(words.end(), {"--config", o.scenario.config});
  for (const auto& s : o.scenario.sets) words.insert(words.end(), {"--set", s});
  if (o.scenario.seed >= 0) words.insert(words.end(), {"--seed", std::to_string(o.scenario.seed)});
  for (const auto& p : o.scenario.plugins) words.insert(words.end(), {"--plugin", p});
  std::string controllers;
  for (const auto& c : o.controllers) controllers += (controllers.empty() ? "" : ",") + c;
  words.insert(words.end(), {"--controllers", controllers});
  return shellCommand(words);
}

}  // namespace

void runReproduce(const ReproduceOptions& o, std::ostream& progress) {
  const ControllerRegistry registry = controllersWithPlugins(loadScenarioRobot(scenarioFromOptions(o.scenario)), o.scenario.plugins);
  checkOptions(o, registry);
  checkPython(o.python);
  const std::string script = dataPath("experiments/report/plot_reproduction.py");

  // Every scenario and parameter is checked before the first run starts.
  std::vector<Scenario> scenarios;
  gaits::GaitRegistry gaits("gait");
  for (const auto& c : o.controllers) {
    scenarios.push_back(controllerScenario(o, c, registry));
    registry.resolve(c, scenarios.back().controller_parameters);
  }
  gaits::registerBuiltinGaits(gaits, loadScenarioRobot(scenarios.front()));
  for (const auto& s : scenarios) gaits.resolve(s.gait, s.gait_parameters);

  requireWritableDirectory(o.out, "--out");
  const fs::path out(o.out);
  fs::create_directories(out / "figures");
  std::vector<ReproducedRun> runs;
  ReportContext context;
  std::vector<std::string> plot = {o.python, script, "--out", (out / "figures").string(), "--dpi", std::to_string(o.dpi)};
  {
    // The stance contact's limits, for the contact figure (the runs differ by controller only).
    plot.insert(plot.end(), {"--friction-coefficient", shortestText(scenarios.front().simulation.friction_coefficient),
                              "--min-normal-force", shortestText(scenarios.front().simulation.min_normal_force_N)});
  }
  const RobotDescription robot = loadScenarioRobot(scenarios.front());
  {
    // A gait for the zero dynamics: its phase variable and its orbit over one step, for the phase
    // portrait and the Poincare iterates.
    const std::unique_ptr<gaits::Gait> gait =
        gaits.find(scenarios.front().gait).make(gaits.resolve(scenarios.front().gait, scenarios.front().gait_parameters));
    if (const auto* hzd = dynamic_cast<const gaits::ZeroDynamicsGait*>(gait.get())) {
      const fs::path orbit = out / "figures" / "orbit.csv";
      std::ofstream csv(orbit);
      csv << "time,theta,thetadot\n";
      const double period = hzd->period();
      for (int k = 0; k <= 400; ++k) {
        const gaits::GaitSample g = hzd->sample(1, period * k / 400.0);  // step 1: on the orbit
        csv << shortestText(period * k / 400.0) << ',' << shortestText(hzd->constraints().phase(g.q_d)) << ','
            << shortestText(hzd->constraints().phaseRate(g.qdot_d)) << '\n';
      }
      if (!csv) throw std::runtime_error(orbit.string() + ": cannot write");
      std::string phase;
      for (int j = 0; j < hzd->constraints().dof(); ++j) phase += (j ? "," : "") + shortestText(hzd->constraints().phaseRow()[j]);
      plot.insert(plot.end(), {"--phase", phase, "--orbit", orbit.string()});
    }
  }
  for (std::size_t i = 0; i < scenarios.size(); ++i) {
    const std::string& name = o.controllers[i];
    const std::string tag = "reproduce: [" + std::to_string(i + 1) + "/" + std::to_string(scenarios.size()) + "] " + name;
    progress << tag << ": running " << scenarios[i].gait << " (" << toString(scenarios[i].simulation.mode) << ")\n" << std::flush;
    const ScenarioRun run = runScenario(scenarios[i], registry, gaits);
    const fs::path dir = out / name;
    writeRunOutputs(run, dir.string());
    const SimulationResult& r = run.result;
    runs.push_back(reproducedRun(name, summaryJson(run), r));
    plot.insert(plot.end(), {"--run", name + "=" + (dir / "timeseries.csv").string()});
    if (runs.back().has_network) plot.insert(plot.end(), {"--network", name});
    if (!r.records.empty()) {
      const std::string walk = "figures/walk_" + name + ".svg";
      std::ostringstream title;
      title.precision(4);
      title << name << ": gait " << scenarios[i].gait << ", status " << r.status << ", t = 0 .. " << r.end_time << " s";
      writeWalkSvg(r, robot, title.str(), (out / walk).string());
      context.walk_pictures.push_back(walk);
      const std::string animation = "figures/walk_" + name + ".html";  // the animated walk (biped animate)
      writeAnimationFile(r.records, robot, title.str(), (out / animation).string(), 0.0);
      context.walk_animations.push_back(animation);
    }
    progress << tag << ": status " << r.status << ", " << r.steps_completed << " steps, t_end " << r.end_time << " s, "
             << r.wall_time_s << " s wall; wrote " << dir.string() << "/\n"
             << std::flush;
  }
  progress << "reproduce: drawing figures (" << script << ")\n" << std::flush;
  const std::string command = shellCommand(plot);
  if (const int status = runShellCommand(command); status != 0)
    throw std::runtime_error("reproduce: the plot script failed (exit status " + std::to_string(status) + "): " + command);
  context.figures = nlohmann::json::parse(readFile((out / "figures" / "figures.json").string()));
  for (auto& f : context.figures)  // the PNG (`file`) and its vector twins (`pdf`, `svg`), relative to the report
    for (const char* key : {"file", "pdf", "svg"})
      if (f.contains(key)) f[key] = "figures/" + f.at(key).get<std::string>();

  context.command = reproduceCommand(o);
  context.scenario_file = scenarioFilePath(o.scenario);
  context.scenario_text = readFile(context.scenario_file);
  context.overrides = o.scenario.sets;
  if (o.scenario.seed >= 0) context.overrides.push_back("--seed " + std::to_string(o.scenario.seed));
  context.robot = robot;
  const std::string report_path = (out / "report.md").string();
  std::ofstream report(report_path);
  if (!report) throw std::runtime_error(report_path + ": cannot write");
  report << reproductionReport(runs, context);
  if (!report) throw std::runtime_error(report_path + ": write failed");
  progress << "reproduce: wrote " << report_path << "\n";
}

void addReproduceCommand(CLI::App& app) {
  auto o = std::make_shared<ReproduceOptions>();
  auto controllers = std::make_shared<std::string>("iabc,ctc,backstepping,ctc_matched");
  CLI::App* cmd = app.add_subcommand(
      "reproduce", "Reproduce Section 4: run each controller on the scenario, write DIR/report.md with figures and tables");
  cmd->add_option("--out", o->out, "output directory (report.md, figures/, <controller>/)")->required();
  cmd->add_option("--controllers", *controllers, "comma-separated controller names (biped list)")->capture_default_str();
  addScenarioOptions(*cmd, o->scenario);
  cmd->add_option("--python", o->python, "Python 3 interpreter with matplotlib and numpy")->capture_default_str();
  cmd->add_option("--dpi", o->dpi, "resolution of the PNG figures (PDF and SVG are written beside them)")->capture_default_str()->check(integerIn(30, 600));
  cmd->callback([o, controllers] {
    o->controllers = splitList(*controllers);
    runReproduce(*o, std::cerr);
  });
}

}  // namespace biped

#include "experiments/report/reproduction.hpp"

#include "biped/support/atomic_file.hpp"
#include "biped/support/data_directory.hpp"
#include "biped/support/number_text.hpp"
#include "biped/support/text_file.hpp"
#include "biped/support/writable_path.hpp"
#include "experiments/engine/run_outputs.hpp"
#include "experiments/report/animation_output.hpp"
#include "experiments/report/reproduction_report.hpp"
#include "experiments/report/shell_command.hpp"
#include "gaits/zero_dynamics_gait.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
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

std::string readFile(const std::string& path) {
  std::optional<std::string> text = readTextFile(path);
  if (!text) throw std::runtime_error(path + ": cannot read");
  return std::move(*text);
}

bool hasParameter(const ControllerRegistry& registry, const std::string& controller, const std::string& key) {
  const auto& specs = registry.find(controller).parameters;
  return std::any_of(specs.begin(), specs.end(), [&](const ParameterSpec& p) { return "controller." + p.name == key; });
}

// The scenario of one controller: the request with that controller, and only the
// `controller.K` settings it has.
ScenarioRequest controllerRequest(const ReproductionRequest& r, const std::string& name, const ControllerRegistry& registry) {
  ScenarioRequest per = r.scenario;
  per.controller = name;
  per.settings.clear();
  for (const auto& [key, value] : r.scenario.settings)
    if (key.rfind("controller.", 0) != 0 || hasParameter(registry, name, key)) per.settings.emplace_back(key, value);
  return per;
}

void checkRequest(const ReproductionRequest& r, const ControllerRegistry& registry) {
  if (r.controllers.empty()) throw std::invalid_argument("reproduce: --controllers is empty");
  std::set<std::string> seen;
  for (const auto& c : r.controllers) {
    registry.find(c);  // an unknown name lists the valid ones
    if (!seen.insert(c).second) throw std::invalid_argument("reproduce: --controllers names '" + c + "' twice");
  }
  for (const auto& [key, value] : r.scenario.settings) {
    if (key == "controller")
      throw std::invalid_argument("reproduce: --set controller=... is not allowed; choose the controllers with --controllers");
    if (key.rfind("controller.", 0) != 0) continue;
    if (std::none_of(r.controllers.begin(), r.controllers.end(), [&, k = key](const std::string& c) { return hasParameter(registry, c, k); }))
      throw std::invalid_argument("reproduce: --set " + key + "=" + value + ": no selected controller has parameter '" +
                                  key.substr(11) + "'");
  }
}

// A gait for the zero dynamics: its phase variable and its orbit over one step, for the phase
// portrait and the Poincare iterates; nothing for another gait.
std::vector<std::string> orbitArguments(const gaits::Gait& gait, const fs::path& figures) {
  const auto* hzd = dynamic_cast<const gaits::ZeroDynamicsGait*>(&gait);
  if (!hzd) return {};
  const fs::path orbit = figures / "orbit.csv";
  AtomicFile file(orbit.string(), std::ios::out);
  std::ostream& csv = file.stream();
  csv << "time,theta,thetadot\n";
  const double period = hzd->period();
  for (int k = 0; k <= 400; ++k) {
    const gaits::GaitSample g = hzd->sample(1, period * k / 400.0);  // step 1: on the orbit
    csv << shortestText(period * k / 400.0) << ',' << shortestText(hzd->constraints().phase(g.q_d)) << ','
        << shortestText(hzd->constraints().phaseRate(g.qdot_d)) << '\n';
  }
  file.commit();
  std::string phase;
  for (int j = 0; j < hzd->constraints().dof(); ++j) phase += (j ? "," : "") + shortestText(hzd->constraints().phaseRow()[j]);
  return {"--phase", phase, "--orbit", orbit.string()};
}

// One controller's run: its outputs, its walk pictures; the plot script's arguments for it.
ReproducedRun reproduceOne(Session& session, const Scenario& scenario, const std::string& name, const fs::path& out,
                           ReportContext& context, std::vector<std::string>& plot) {
  const ScenarioRun run = session.run(scenario);
  const fs::path dir = out / name;
  writeRunOutputs(run, dir.string());
  const SimulationResult& r = run.result;
  ReproducedRun reproduced = reproducedRun(name, summaryJson(run), r);
  plot.insert(plot.end(), {"--run", name + "=" + timeseriesFile(dir.string())});
  if (reproduced.has_network) plot.insert(plot.end(), {"--network", name});
  if (!r.records.empty()) {
    const RobotDescription& robot = session.robot(scenario).model->description();
    std::ostringstream title;
    title.precision(4);
    title << name << ": gait " << scenario.gait << ", status " << toString(r.status) << ", t = 0 .. " << r.end_time << " s";
    const std::string walk = "figures/walk_" + name + ".svg";
    writeWalkSvg(r, robot, title.str(), (out / walk).string());
    context.walk_pictures.push_back(walk);
    const std::string animation = "figures/walk_" + name + ".html";  // the animated walk (biped animate)
    writeAnimationFile(r.records, robot, title.str(), (out / animation).string(), 0.0);
    context.walk_animations.push_back(animation);
  }
  return reproduced;
}

void drawFigures(const std::vector<std::string>& plot, const fs::path& out, ReportContext& context, std::ostream& progress) {
  progress << "reproduce: drawing figures (" << plot[1] << ")\n" << std::flush;
  const std::string command = shellCommand(plot);
  if (const int status = runShellCommand(command); status != 0)
    throw std::runtime_error("reproduce: the plot script failed (exit status " + std::to_string(status) + "): " + command);
  context.figures = nlohmann::json::parse(readFile((out / "figures" / "figures.json").string()));
  for (auto& f : context.figures)  // the PNG (`file`) and its vector twins (`pdf`, `svg`), relative to the report
    for (const char* key : {"file", "pdf", "svg"})
      if (f.contains(key)) f[key] = "figures/" + f.at(key).get<std::string>();
}

}  // namespace

void runReproduction(Session& session, const ReproductionRequest& request, std::ostream& progress) {
  const RobotContext& robot = session.robot(session.scenario(request.scenario));
  checkRequest(request, robot.controllers);
  checkPython(request.python);
  // Every scenario and parameter is checked before the first run starts.
  std::vector<Scenario> scenarios;
  for (const auto& c : request.controllers) {
    scenarios.push_back(session.scenario(controllerRequest(request, c, robot.controllers)));
    session.configuration(scenarios.back());
  }
  requireWritableDirectory(request.out, "--out");
  const RunDirectoryLock lock(request.out, "biped reproduce");
  const fs::path out(request.out);
  fs::create_directories(out / "figures");
  const Scenario& first = scenarios.front();
  // The stance contact's limits, for the contact figure (the runs differ by controller only).
  std::vector<std::string> plot = {request.python, dataPath("experiments/report/plot_reproduction.py"), "--out",
                                   (out / "figures").string(), "--dpi", std::to_string(request.dpi),
                                   "--friction-coefficient", shortestText(first.simulation.ground.friction_coefficient),
                                   "--min-normal-force", shortestText(first.simulation.ground.min_normal_force_N)};
  for (std::string& a : orbitArguments(*session.prepare(first).gait, out / "figures")) plot.push_back(std::move(a));
  // The robot file's torque limits, drawn in the torque figure.
  std::string limits;
  bool any_limit = false;
  for (const JointData& j : robot.model->description().joints) {
    any_limit |= std::isfinite(j.torque_limit_Nm);
    limits += (limits.empty() ? "" : ",") + (std::isfinite(j.torque_limit_Nm) ? shortestText(j.torque_limit_Nm) : "none");
  }
  if (any_limit) plot.insert(plot.end(), {"--torque-limits", limits});
  ReportContext context;
  std::vector<ReproducedRun> runs;
  for (std::size_t i = 0; i < scenarios.size(); ++i) {
    const std::string& name = request.controllers[i];
    const std::string tag = "reproduce: [" + std::to_string(i + 1) + "/" + std::to_string(scenarios.size()) + "] " + name;
    progress << tag << ": running " << scenarios[i].gait << " (" << toString(scenarios[i].simulation.mode) << ")\n" << std::flush;
    runs.push_back(reproduceOne(session, scenarios[i], name, out, context, plot));
    const nlohmann::ordered_json& s = runs.back().summary;
    progress << tag << ": status " << s.at("status").get<std::string>() << ", " << s.at("steps_completed") << " steps, t_end "
             << s.at("end_time").get<double>() << " s, " << s.at("wall_time").get<double>() << " s wall; wrote "
             << (out / name).string() << "/\n"
             << std::flush;
  }
  drawFigures(plot, out, context, progress);
  context.command = request.command;
  context.scenario_file = request.scenario.scenario_file.empty() ? paperScenarioPath() : request.scenario.scenario_file;
  context.scenario_text = readFile(context.scenario_file);
  for (const auto& [key, value] : request.scenario.settings) context.overrides.push_back(key + "=" + value);
  if (request.scenario.seed) context.overrides.push_back("--seed " + std::to_string(*request.scenario.seed));
  context.robot = robot.model->description();
  const std::string report_path = (out / "report.md").string();
  writeFileAtomically(report_path, reproductionReport(runs, context));
  progress << "reproduce: wrote " << report_path << "\n";
}

}  // namespace biped

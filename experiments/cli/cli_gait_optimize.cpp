#include "experiments/cli/cli_gait_optimize.hpp"
#include "experiments/cli/cli_common.hpp"

#include "biped/model/robot_description.hpp"
#include "biped/support/toml_reader.hpp"
#include "gaits/collocation_optimizer.hpp"
#include "gaits/gait_design_limits.hpp"
#include "gaits/gait_optimizer.hpp"
#include "gaits/periodic_gait_file.hpp"

#include <algorithm>
#include <cstdio>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace biped {

namespace {

struct OptimizeOptions {
  std::string robot_path;
  std::string config_path;
  double step_length_m = -1;  // < 0: the config's or the default
  double speed_mps = -1;
  int degree = 0;
  std::string out_path;
  std::string method = "slsqp";
  std::string warm_start_path;
  std::string objective;  // empty: the config's or the default
  bool quiet = false;
};

// The [design] table of a --config file (the keys of GaitDesignRequest) and its [ground] (the
// floor designed for). Its refusals (TomlInputError, a std::runtime_error) name the file, line and key.
void applyConfig(const std::string& path, gaits::GaitDesignRequest& r) {
  const std::optional<TomlTable> root = readTomlFile(path);
  if (!root) throw std::runtime_error(path + ": cannot open the design configuration");
  root->allowOnly({"design", "ground"});
  gaits::readDesignRequest(root->table("design"), r);
  if (const std::optional<TomlTable> ground = root->findTable("ground")) gaits::readGround(*ground, r.ground);
}

std::vector<std::string> objectiveChoices() {
  std::vector<std::string> names;
  for (gaits::GaitObjective objective : gaits::kGaitObjectives) names.emplace_back(gaits::objectiveName(objective));
  return names;
}

void runOptimize(const OptimizeOptions& o) {
  const RobotDescription robot = loadRobotDescription(o.robot_path);
  gaits::GaitDesignRequest request;
  if (!o.config_path.empty()) applyConfig(o.config_path, request);
  if (o.step_length_m >= 0) request.step_length_m = o.step_length_m;
  if (o.speed_mps >= 0) request.speed_mps = o.speed_mps;
  if (o.degree > 0) request.degree = o.degree;
  if (!o.objective.empty()) request.objective = *gaits::objectiveNamed(o.objective);
  const bool collocation = o.method == "collocation";
  if (!collocation && request.objective != gaits::GaitObjective::TorqueSquared)
    throw std::runtime_error(std::string("objective ") + gaits::objectiveName(request.objective) +
                             " is for --method collocation; slsqp minimises torque-squared only");
  if (!collocation && !o.warm_start_path.empty())
    throw std::runtime_error("--warm-start is for --method collocation; slsqp makes its own starts");
  // Progress: one line, rewritten, every few evaluations (SLSQP) or every iteration (IPOPT).
  const bool tty = !o.quiet;
  const char* counted = collocation ? "iteration" : "evaluation";
  const auto progress = [tty, collocation, counted](int count, double cost, double violation) {
    if (!tty || (!collocation && count % 5 != 0 && count != 1)) return;
    std::fprintf(stderr, "\rgait optimize: %s %5d  cost %.6g  max violation %.3g   ", counted, count, cost, violation);
    std::fflush(stderr);
  };
  const gaits::PeriodicGaitDesign design =
      !collocation                 ? gaits::optimizeGait(robot, request, progress)
      : o.warm_start_path.empty() ? gaits::optimizeGaitByCollocation(robot, request, progress).design
                                  : gaits::optimizeGaitByCollocation(
                                        robot, request, gaits::readGaitFile(o.warm_start_path, robot), progress)
                                        .design;
  if (tty) std::fprintf(stderr, "\n");
  gaits::writeGaitFile(design, robot, o.out_path);
  const gaits::OrbitSummary& orbit = design.orbit;
  std::printf("%s: %s after %d %ss in %.2f s; max violation %.3g\n", o.out_path.c_str(), design.solver.status.c_str(),
              design.solver.evaluations, counted, design.solver.time_s, design.solver.max_violation);
  std::printf("  orbit: step %.4g m in %.4g s (%.4g m/s), multiplier %.4g, peak friction ratio %.3g, min normal force %.4g N\n",
              orbit.step_length_m, orbit.step_period_s, orbit.speed_mps, orbit.multiplier, orbit.peak_friction_ratio,
              orbit.min_normal_force_N);
  double peak_torque = 0.0;
  for (double t : orbit.peak_torque_Nm) peak_torque = std::max(peak_torque, t);
  std::printf("  objective %s: cost %.6g N^2 m s, cost of transport %.4g, peak torque %.4g N m; mesh %d intervals\n",
              gaits::objectiveName(request.objective), orbit.cost, orbit.cost_of_transport, peak_torque,
              design.solver.mesh_intervals);
  std::printf("  active constraints: %s\n", design.solver.active_constraint.c_str());
  if (!orbit.between_grid_excess.empty())
    std::printf("  exceeded between the grid points (verified on %d intervals): %s\n", orbit.check_intervals,
                orbit.between_grid_excess.c_str());
  if (design.solver.max_violation > 10 * request.constraint_tolerance)
    throw std::runtime_error("no feasible gait found: " + design.solver.active_constraint + " (the point is written to " +
                             o.out_path + " for inspection)");
}

}  // namespace

void addGaitOptimizeCommand(CLI::App& gait_command) {
  auto options = std::make_shared<OptimizeOptions>();
  CLI::App* cmd = gait_command.add_subcommand(
      "optimize", "Design a periodic gait for the zero dynamics (virtual constraints, a stable orbit, feasible contact "
                  "forces) with NLopt's SLSQP or by direct collocation with IPOPT; write the gait file");
  cmd->add_option("--robot", options->robot_path, "robot file (TOML) or shipped robot name")->required()
      ->transform(dataFile(DataFileKind::Robot));
  cmd->add_option("--config", options->config_path, "design configuration TOML (a [design] table; docs/gaits.md)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--step-length", options->step_length_m, "m, step length (overrides the configuration)")
      ->check(numberIn(1e-3, 5.0));
  cmd->add_option("--speed", options->speed_mps, "m/s, average speed (0: free; overrides the configuration)")
      ->check(numberIn(0.0, 10.0));
  cmd->add_option("--degree", options->degree, "Bezier degree (overrides the configuration)")->check(integerIn(3, 12));
  cmd->add_option("--out", options->out_path, "gait file to write (TOML)")->required();
  cmd->add_option("--method", options->method,
                  "slsqp: NLopt's SLSQP over the Bezier coefficients, limits on a grid of the phase (default); "
                  "collocation: Hermite-Simpson collocation with IPOPT, limits at every node and midpoint")
      ->check(CLI::IsMember({"slsqp", "collocation"}));
  cmd->add_option("--warm-start", options->warm_start_path,
                  "gait file (or shipped gait name: rabbit) the collocation starts from (its orbit on the nodes); "
                  "without it, straight steps from the standing posture at a constant phase rate")
      ->transform(dataFile(DataFileKind::GaitFile));
  cmd->add_option("--objective", options->objective,
                  "what the collocation minimises (overrides the configuration): torque-squared (the integral of "
                  "|tau|^2 dt per metre, default), cost-of-transport (positive joint work / (m g d)), peak-torque "
                  "(the largest |tau| of any joint)")
      ->check(CLI::IsMember(objectiveChoices()));
  cmd->add_flag("--quiet", options->quiet, "no progress line");
  cmd->callback([options] {
    try {
      runOptimize(*options);
    } catch (const CLI::Error&) {
      throw;
    } catch (const std::exception& e) {
      throw CLI::ValidationError("gait optimize", e.what());
    }
  });
}

}  // namespace biped

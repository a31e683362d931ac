#include "experiments/cli/cli_gait_optimize.hpp"
#include "experiments/cli/cli_common.hpp"

#include "biped/model/robot_description.hpp"
#include "biped/support/text_file.hpp"
#include "biped/support/toml_keys.hpp"
#include "gaits/gait_optimizer.hpp"
#include "gaits/periodic_gait_file.hpp"

#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <sstream>

namespace biped {

namespace {

struct OptimizeOptions {
  std::string robot_path;
  std::string config_path;
  double step_length_m = -1;  // < 0: the config's or the default
  double speed_mps = -1;
  int degree = 0;
  std::string out_path;
  bool quiet = false;
};

// The [design] table of a --config file: the keys of GaitDesignRequest.
void applyConfig(const std::string& path, gaits::GaitDesignRequest& r) {
  const std::optional<std::string> text = readConfigurationFile(path);
  if (!text) throw std::runtime_error(path + ": cannot open the design configuration");
  toml::table root;
  try {
    root = toml::parse(*text, path);
  } catch (const toml::parse_error& e) {
    throw std::runtime_error(path + ": not valid TOML: " + std::string(e.description()));
  }
  if (auto unknown = findUnknownKey(root, {"design"})) throw std::runtime_error(path + ": " + unknown->key + ": " + unknown->message);
  const toml::table* design = root["design"].as_table();
  if (!design) throw std::runtime_error(path + ": design: missing table [design]");
  struct RealKey {
    const char* key;
    double* target;
    double lower, upper;
  };
  const RealKey reals[] = {
      {"step_length", &r.step_length_m, 1e-3, 5.0},
      {"speed", &r.speed_mps, 0.0, 10.0},
      {"multiplier_bound", &r.multiplier_bound, 1e-3, 0.999},
      {"friction_coefficient", &r.friction_coefficient, 1e-3, 5.0},
      {"min_normal_force_fraction", &r.min_normal_force_fraction, 0.0, 1.0},
      {"swing_clearance", &r.swing_clearance_m, 0.0, 1.0},
      {"min_phase_rate_fraction", &r.min_phase_rate_fraction, 0.0, 0.99},
      {"max_joint_speed", &r.max_joint_speed_radps, 0.1, 1000.0},
      {"max_torso_lean", &r.max_torso_lean_rad, 0.0, 3.1416},
      {"max_torque", &r.max_torque_Nm, 0.0, 1e6},
      {"tolerance", &r.tolerance, 1e-14, 1e-2},
      {"constraint_tolerance", &r.constraint_tolerance, 1e-12, 1e-2},
  };
  struct IntKey {
    const char* key;
    int* target;
    int lower, upper;
  };
  const IntKey ints[] = {{"degree", &r.degree, 3, 12}, {"grid_intervals", &r.grid_intervals, 4, 400},
                         {"max_evaluations", &r.max_evaluations, 1, 1000000}};
  std::set<std::string> allowed;
  for (const RealKey& k : reals) allowed.insert(k.key);
  for (const IntKey& k : ints) allowed.insert(k.key);
  if (auto unknown = findUnknownKey(*design, allowed))
    throw std::runtime_error(path + ": design." + unknown->key + ": " + unknown->message);
  for (const RealKey& k : reals) {
    if (!design->contains(k.key)) continue;
    const std::optional<double> v = (*design)[k.key].value<double>();
    if (!v || !std::isfinite(*v) || *v < k.lower || *v > k.upper) {
      std::ostringstream os;
      os << path << ": design." << k.key << ": must be a number in [" << k.lower << ", " << k.upper << "]";
      throw std::runtime_error(os.str());
    }
    *k.target = *v;
  }
  for (const IntKey& k : ints) {
    if (!design->contains(k.key)) continue;
    const std::optional<int64_t> v = (*design)[k.key].value<int64_t>();
    if (!v || *v < k.lower || *v > k.upper)
      throw std::runtime_error(path + ": design." + k.key + ": must be an integer in [" + std::to_string(k.lower) + ", " +
                               std::to_string(k.upper) + "]");
    *k.target = static_cast<int>(*v);
  }
  if (r.grid_intervals % 2)
    throw std::runtime_error(path + ": design.grid_intervals: must be even (Simpson's rule), not " +
                             std::to_string(r.grid_intervals));
}

void runOptimize(const OptimizeOptions& o) {
  const RobotDescription robot = loadRobotDescription(o.robot_path);
  gaits::GaitDesignRequest request;
  if (!o.config_path.empty()) applyConfig(o.config_path, request);
  if (o.step_length_m >= 0) request.step_length_m = o.step_length_m;
  if (o.speed_mps >= 0) request.speed_mps = o.speed_mps;
  if (o.degree > 0) request.degree = o.degree;
  // Progress: one line, rewritten, every few evaluations.
  const bool tty = !o.quiet;
  const auto progress = [tty](int evaluations, double cost, double violation) {
    if (!tty || (evaluations % 5 != 0 && evaluations != 1)) return;
    std::fprintf(stderr, "\rgait optimize: evaluation %5d  cost %.6g  max violation %.3g   ", evaluations, cost, violation);
    std::fflush(stderr);
  };
  const gaits::PeriodicGaitDesign design = gaits::optimizeGait(robot, request, progress);
  if (tty) std::fprintf(stderr, "\n");
  gaits::writeGaitFile(design, robot, o.out_path);
  const gaits::OrbitSummary& orbit = design.orbit;
  std::printf("%s: %s after %d evaluations in %.2f s; max violation %.3g\n", o.out_path.c_str(),
              design.solver.status.c_str(), design.solver.evaluations, design.solver.time_s, design.solver.max_violation);
  std::printf("  orbit: step %.4g m in %.4g s (%.4g m/s), multiplier %.4g, peak friction ratio %.3g, min normal force %.4g N\n",
              orbit.step_length_m, orbit.step_period_s, orbit.speed_mps, orbit.multiplier, orbit.peak_friction_ratio,
              orbit.min_normal_force_N);
  std::printf("  active constraints: %s\n", design.solver.active_constraint.c_str());
  if (design.solver.max_violation > 10 * request.constraint_tolerance)
    throw std::runtime_error("no feasible gait found: " + design.solver.active_constraint + " (the point is written to " +
                             o.out_path + " for inspection)");
}

}  // namespace

void addGaitOptimizeCommand(CLI::App& gait_command) {
  auto options = std::make_shared<OptimizeOptions>();
  CLI::App* cmd = gait_command.add_subcommand(
      "optimize", "Design a periodic gait for the zero dynamics (virtual constraints, a stable orbit, feasible contact "
                  "forces) with NLopt's SLSQP; write the gait file");
  cmd->add_option("--robot", options->robot_path, "robot description TOML")->required()->check(CLI::ExistingFile);
  cmd->add_option("--config", options->config_path, "design configuration TOML (a [design] table; docs/gaits.md)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--step-length", options->step_length_m, "m, step length (overrides the configuration)")
      ->check(numberIn(1e-3, 5.0));
  cmd->add_option("--speed", options->speed_mps, "m/s, average speed (0: free; overrides the configuration)")
      ->check(numberIn(0.0, 10.0));
  cmd->add_option("--degree", options->degree, "Bezier degree (overrides the configuration)")->check(integerIn(3, 12));
  cmd->add_option("--out", options->out_path, "gait file to write (TOML)")->required();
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

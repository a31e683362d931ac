#include "experiments/cli/cli_gait_check.hpp"
#include "experiments/cli/cli_common.hpp"

#include "biped/model/robot_description.hpp"
#include "gaits/frozen_mass_orbits.hpp"
#include "gaits/periodic_gait_file.hpp"

#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace biped {

namespace {

struct CheckOptions {
  std::string gait_path;
  std::string robot_path;
  std::vector<double> alphas{0.0, 0.02, 0.05, 0.1, 0.25, 0.5, 1.0};
  int instants = 32;
  double period_s = 2.0 * M_PI;
  std::string mass_policy;  // empty: the robot file's
  int grid_intervals = 480;
};

void runCheck(const CheckOptions& o) {
  RobotDescription robot = loadRobotDescription(o.robot_path);
  if (!o.mass_policy.empty()) robot.mass_policy = massPolicyFromString(o.mass_policy);
  const gaits::PeriodicGaitDesign design = gaits::readGaitFile(o.gait_path, robot);
  const double mu = design.request.ground.friction_coefficient;
  std::vector<double> times;
  for (int k = 0; k < o.instants; ++k) times.push_back(o.period_s * k / o.instants);
  std::printf("%s on %s: the orbit of its virtual constraints on the actual robot, masses frozen at %d instants of "
              "[0, %.4g) s, each leg in stance (mass policy %s; floor mu %.3g)\n",
              o.gait_path.c_str(), robot.name.c_str(), o.instants, o.period_s, toString(robot.mass_policy).c_str(), mu);
  std::printf("%6s  %-12s %-10s %-9s %-9s %-10s %-11s  %s\n", "alpha", "torque/limit", "(joint)", "friction", "impulse",
              "min F_y N", "lift m/s", "multiplier, exceeded");
  for (double alpha : o.alphas) {
    const std::vector<gaits::FrozenMassOrbit> orbits =
        gaits::frozenMassOrbits(robot, design, {alpha, 0.0}, times, o.grid_intervals);
    const gaits::FrozenMassWorst w = gaits::worstOf(robot, orbits, mu);
    std::size_t worst_joint = 1;
    for (std::size_t j = 1; j < w.torque_share.size(); ++j)
      if (w.torque_share[j] > w.torque_share[worst_joint]) worst_joint = j;
    std::string exceeded;
    for (const std::string& e : w.exceeded) exceeded += (exceeded.empty() ? "" : "; ") + e;
    // A robot without torque limits (RABBIT's file gives none) has no share to show.
    char share[32] = "-";
    if (w.torque_share[worst_joint] > 0) std::snprintf(share, sizeof share, "%.4g", w.torque_share[worst_joint]);
    std::printf("%6.3g  %-12s %-10s %-9.4g %-9.4g %-10.4g %-11.4g  %.4g%s%s\n", alpha, share,
                w.torque_share[worst_joint] > 0 ? robot.joints[worst_joint].name.c_str() : "(no limits)",
                w.peak_friction_ratio, w.impulse_friction_ratio,
                w.min_normal_force_N, w.min_old_contact_lift_mps, w.max_multiplier, exceeded.empty() ? "" : "; ",
                exceeded.empty() ? "" : exceeded.c_str());
  }
}

}  // namespace

void addGaitCheckCommand(CLI::App& gait_command) {
  auto options = std::make_shared<CheckOptions>();
  CLI::App* cmd = gait_command.add_subcommand(
      "check", "A gait file's orbit on the actual robot at uncertainty levels (masses frozen at instants of their "
               "variation, each leg in stance): the torques, ground forces and impact any controller tracking it "
               "needs, against the robot's limits");
  cmd->add_option("gait", options->gait_path, "gait file (or shipped gait name)")->required()
      ->transform(dataFile(DataFileKind::GaitFile));
  cmd->add_option("--robot", options->robot_path, "robot file (TOML) or shipped robot name")->required()
      ->transform(dataFile(DataFileKind::Robot));
  cmd->add_option("--alpha", options->alphas, "uncertainty levels (model deviation; comma-separated)")
      ->delimiter(',')
      ->check(numberIn(0.0, 100.0))
      ->capture_default_str();
  cmd->add_option("--instants", options->instants, "instants at which the time-varying masses are frozen")
      ->check(integerIn(1, 100000))
      ->capture_default_str();
  cmd->add_option("--period", options->period_s, "s, the instants span [0, period) (2 pi: Table 1's sines)")
      ->check(numberIn(1e-6, 1e6))
      ->capture_default_str();
  cmd->add_option("--mass-policy", options->mass_policy, "error, clamp or allow (default: the robot file's)")
      ->check(CLI::IsMember({"error", "clamp", "allow"}));
  cmd->add_option("--grid", options->grid_intervals, "intervals of the phase each orbit is evaluated on")
      ->check(integerIn(4, 100000))
      ->capture_default_str();
  cmd->callback([options] {
    try {
      runCheck(*options);
    } catch (const CLI::Error&) {
      throw;
    } catch (const std::exception& e) {
      throw CLI::ValidationError("gait check", e.what());
    }
  });
}

}  // namespace biped

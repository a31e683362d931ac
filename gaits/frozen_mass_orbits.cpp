#include "gaits/frozen_mass_orbits.hpp"

#include "gaits/gait_optimizer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace biped::gaits {

std::vector<FrozenMassOrbit> frozenMassOrbits(const RobotDescription& robot, const PeriodicGaitDesign& design,
                                              UncertaintyLevels levels, const std::vector<double>& times_s,
                                              int grid_intervals) {
  levels.beta = 0.0;
  const ChainModel reference = buildChainModel(robot, robot.reference_stance);
  std::vector<FrozenMassOrbit> out;
  for (Stance stance : {robot.reference_stance, otherStance(robot.reference_stance)}) {
    // The stance's tree position i holds the masses the orbit's reference tree reads at position i:
    // the gait is the same for either leg, the actual masses are not.
    const BipedDynamics dynamics(robot, stance, levels);
    for (double t : times_s) {
      const ActualMasses masses = dynamics.actualMasses(t);
      RobotDescription frozen = robot;
      for (int i = 0; i < reference.n; ++i)
        frozen.links[static_cast<std::size_t>(reference.physical_link[i])].mass_nominal_kg = masses.kg[i];
      FrozenMassOrbit o;
      o.t_s = t;
      o.stance = stance;
      o.orbit = checkOrbit(frozen, design, grid_intervals, &o.design_violations);
      out.push_back(std::move(o));
    }
  }
  return out;
}

FrozenMassWorst worstOf(const RobotDescription& robot, const std::vector<FrozenMassOrbit>& orbits, double mu) {
  FrozenMassWorst w;
  const std::size_t n = robot.joints.size();
  w.torque_share.assign(n, 0.0);
  w.min_normal_force_N = std::numeric_limits<double>::infinity();
  w.min_old_contact_lift_mps = std::numeric_limits<double>::infinity();
  std::vector<const FrozenMassOrbit*> worst_torque(n, nullptr);
  const FrozenMassOrbit *worst_friction = nullptr, *worst_impulse = nullptr, *least_force = nullptr,
                        *least_lift = nullptr, *worst_multiplier = nullptr;
  for (const FrozenMassOrbit& o : orbits) {
    for (std::size_t j = 1; j < n && j < o.orbit.peak_torque_Nm.size(); ++j) {
      const double limit = robot.joints[j].torque_limit_Nm;
      const double share = std::isfinite(limit) ? o.orbit.peak_torque_Nm[j] / limit : 0.0;
      if (share > w.torque_share[j]) w.torque_share[j] = share, worst_torque[j] = &o;
    }
    if (o.orbit.peak_friction_ratio > w.peak_friction_ratio) w.peak_friction_ratio = o.orbit.peak_friction_ratio, worst_friction = &o;
    if (o.orbit.impulse_friction_ratio > w.impulse_friction_ratio)
      w.impulse_friction_ratio = o.orbit.impulse_friction_ratio, worst_impulse = &o;
    if (o.orbit.min_normal_force_N < w.min_normal_force_N) w.min_normal_force_N = o.orbit.min_normal_force_N, least_force = &o;
    if (o.orbit.old_contact_lift_mps < w.min_old_contact_lift_mps)
      w.min_old_contact_lift_mps = o.orbit.old_contact_lift_mps, least_lift = &o;
    if (o.orbit.multiplier > w.max_multiplier) w.max_multiplier = o.orbit.multiplier, worst_multiplier = &o;
  }
  const auto at = [](double value, const FrozenMassOrbit* o) {
    char text[160];
    std::snprintf(text, sizeof text, " (%.4g at t = %.3g s, %s stance)", value, o->t_s, toString(o->stance).c_str());
    return std::string(text);
  };
  for (std::size_t j = 1; j < n; ++j)
    if (w.torque_share[j] > 1.0)
      w.exceeded.push_back("the torque limit of " + robot.joints[j].name + at(w.torque_share[j], worst_torque[j]));
  if (worst_friction && w.peak_friction_ratio > mu) w.exceeded.push_back("the friction cone" + at(w.peak_friction_ratio, worst_friction));
  if (worst_impulse && w.impulse_friction_ratio > mu)
    w.exceeded.push_back("the impulse's friction cone" + at(w.impulse_friction_ratio, worst_impulse));
  if (least_force && w.min_normal_force_N <= 0.0) w.exceeded.push_back("the normal force" + at(w.min_normal_force_N, least_force));
  if (least_lift && w.min_old_contact_lift_mps <= 0.0)
    w.exceeded.push_back("the old stance contact's lift-off" + at(w.min_old_contact_lift_mps, least_lift));
  if (worst_multiplier && w.max_multiplier >= 1.0)
    w.exceeded.push_back("a stable fixed point (multiplier" + at(w.max_multiplier, worst_multiplier) + ")");
  return w;
}

}  // namespace biped::gaits

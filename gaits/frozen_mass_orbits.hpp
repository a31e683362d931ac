// A gait's orbit on the actual robot: the hybrid zero dynamics of its virtual constraints with
// the actual model of an uncertainty level, the time-varying masses frozen at instants of their
// variation, for each leg in stance (docs/gaits.md, "The orbit on the actual robot").
//
// A controller that enforced the virtual constraints exactly and knew the actual model (what an
// ideal uncertainty observer would give IABC) would walk this orbit while the masses stay near
// those of the instant. Its torques, ground forces and impact are therefore what the actuators
// and the floor must supply for this gait under the uncertainty, whatever the controller: where
// one exceeds a limit, no law that tracks the gait can walk there, and that limit binds; where
// all hold, what fails in the closed loop is the control, not the gait. (With masses that change
// within a step the frozen orbit is a quasi-static reading: Table 1's fastest, the stance shank's
// 4.55 sin t kg, changes by under 2.3 kg in a 0.5 s step.)
#pragma once

#include "biped/dynamics/biped_dynamics.hpp"
#include "gaits/periodic_gait_design.hpp"

#include <string>
#include <vector>

namespace biped::gaits {

struct FrozenMassOrbit {
  double t_s = 0.0;     // the instant whose actual masses are frozen
  Stance stance = Stance::Right;
  OrbitSummary orbit;   // on `grid_intervals` intervals of the phase
  std::vector<std::string> design_violations;  // the gait's own design limits exceeded (checkOrbit)
};

// One orbit per instant of `times_s` and stance; the masses at level `levels.alpha` by the robot's
// mass policy (throws UnphysicalModelError like the plant when the policy is "error"). The
// disturbance (beta) is not part of an orbit: it is a torque, not a model.
std::vector<FrozenMassOrbit> frozenMassOrbits(const RobotDescription& robot, const PeriodicGaitDesign& design,
                                              UncertaintyLevels levels, const std::vector<double>& times_s,
                                              int grid_intervals);

// The worst of a set of frozen-mass orbits against the robot's own limits and a floor of friction
// coefficient `mu`: each joint's largest share of its torque limit, the largest friction ratios,
// the least normal force and lift-off speed, the largest multiplier, and the limits exceeded.
struct FrozenMassWorst {
  std::vector<double> torque_share;  // per joint, peak |tau| / torque_limit (0 without a limit)
  double peak_friction_ratio = 0.0, impulse_friction_ratio = 0.0;
  double min_normal_force_N = 0.0, min_old_contact_lift_mps = 0.0;
  double max_multiplier = 0.0;
  std::vector<std::string> exceeded;  // e.g. "the torque limit of stance_knee (1.12 at t = 3.14 s, left stance)"
};
FrozenMassWorst worstOf(const RobotDescription& robot, const std::vector<FrozenMassOrbit>& orbits, double mu);

}  // namespace biped::gaits

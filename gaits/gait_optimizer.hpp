// Gait optimisation for the zero dynamics: finds the Bezier coefficients of virtual constraints
// whose hybrid zero dynamics has a stable periodic orbit that a real floor can carry
// (docs/gaits.md; Westervelt, Grizzle and Koditschek 2003).
//
// The nonlinear program, on the nominal model of the reference stance:
//   variables  alpha_2..alpha_M (alpha_0, alpha_1 follow from impact invariance, built in),
//              theta- (with alpha_M it fixes the pre-impact configuration), zeta+ (the orbit's
//              zeta = sigma^2 / 2 just after an impact);
//   equalities the swing contact on the ground at the step length at theta-; zeta+ the fixed
//              point of the Poincare map, zeta+ = delta^2 (zeta+ - V_Z(theta-)); the speed when
//              one is asked for;
//   inequalities on a grid of the step: the normal force >= a fraction of the weight, |F_x| <=
//              mu F_y, zeta >= a margin (thetadot away from zero), kappa > 0, the swing contact
//              above a clearance profile and every joint above the ground, joint and torque
//              limits of the robot file; at the impact delta^2 <= the multiplier bound, the
//              impulse in the friction cone, the old contact lifting, the swing contact moving
//              down;
//   cost       integral over the step of |tau|^2 dt per step length.
// Along the orbit thetadot^2 = 2 (zeta+ - V_Z(theta)) / kappa^2 and thetaddot comes from row 0
// of the dynamics with tau_0 = 0, so torques and contact forces are those of the periodic motion.
//
// Solver: NLopt's SLSQP (sequential quadratic programming, dense; tens of variables and a few
// hundred constraints). Derivatives: forward-mode automatic differentiation (Eigen's
// AutoDiffScalar through biped/dynamics/generic_scalar_dynamics.hpp), exact to rounding. Same
// inputs, same output: nothing is random and the solver is deterministic.
#pragma once

#include "biped/model/robot_description.hpp"
#include "gaits/gait_design_limits.hpp"
#include "gaits/periodic_gait_design.hpp"

#include <functional>
#include <string>
#include <vector>

namespace biped::gaits {

// Progress: the evaluation count, the scaled cost and the largest scaled constraint violation.
using DesignProgress = std::function<void(int evaluations, double cost, double max_violation)>;

// Throws GaitDesignError when the request cannot be posed (a robot whose joint 0 is actuated, a
// step longer than the legs reach) or the solver fails without a point; a point that violates
// the constraints is returned with solver.max_violation and solver.active_constraint set, for the
// caller to refuse or report.
PeriodicGaitDesign optimizeGait(const RobotDescription& robot, const GaitDesignRequest& request,
                                const DesignProgress& progress = {});

// The orbit of virtual constraints on the nominal model, on a fine grid (the numbers a gait file
// reports, and its re-verification): zero dynamics, contact forces, torques, clearances.
// `violations` receives each kind of constraint of the design whose scaled value exceeds
// `tolerance` somewhere, named with its worst value (between the design grid's points a
// constraint can be exceeded slightly: docs/gaits.md).
OrbitSummary checkOrbit(const RobotDescription& robot, const PeriodicGaitDesign& design, int grid_intervals,
                        std::vector<std::string>* violations = nullptr, double tolerance = 1e-6);

// A start for a solver that needs one (the collocation's cold start), not a gait: the pre-impact
// posture nearest the standing posture with the swing contact on the ground at the step length and
// the hip at `hip_fraction` of it ahead of the stance contact, its stance exchange as the
// post-impact posture, the coefficients in a straight line between them (not impact-invariant).
// Sets phase, theta+, theta-, alpha and the request; no orbit.
PeriodicGaitDesign straightStepDesign(const RobotDescription& robot, const GaitDesignRequest& request,
                                      double hip_fraction);

// The phase variable this project uses: the absolute angle of the line from the stance contact to
// the hip (the proximal joint of the first unpaired link), linearised at the standing posture, so
// that theta = c q is linear (c_0 = the contact joint's sign).
std::vector<double> hipLinePhase(const RobotDescription& robot);

}  // namespace biped::gaits

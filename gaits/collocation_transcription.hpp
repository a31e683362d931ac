// The direct collocation of one periodic step of a gait for the hybrid zero dynamics
// (docs/gaits.md, "Direct collocation"), as a nonlinear program in plain functions of its
// variables with the exact sparse Jacobian of its constraints. collocation_optimizer.hpp hands it
// to IPOPT; the SLSQP design of gait_optimizer.hpp is the other method, over the same request.
//
// Hermite-Simpson in separated form on N = request.grid_intervals intervals of length h = T / N:
// points p = 0..2N, node k at p = 2k, the midpoint of interval k at p = 2k + 1.
// Variables:
//   every point  q, qdot, qddot (n each; rad, rad/s, rad/s^2), tau of the actuated joints (n - 1,
//                N m: tau_0 = 0 by having no variable)
//   once         T (s), theta+ and theta- (rad, held to c q at node 0 and node N by equalities),
//                sigma+ (kg m^2/s, the angular momentum about the contact at node 0, held to it
//                by an equality), the Bezier coefficients alpha_0..alpha_M of every actuated joint
// theta+, theta- and sigma+ are variables rather than expressions in node 0 and node N so that a
// constraint at point p touches point p and these few numbers only: the Jacobian stays sparse.
// Constraints, each block touching one point, one interval or the step's two ends:
//   point     M(q) qddot + C(q, qdot) + G(q) = (0, tau) on the nominal model of the reference
//             stance; the contact force F = m (a_com + g) with F_y >= the floor and
//             |F_x| <= mu F_y as two inequalities; the torso lean; every joint above the ground;
//             |sigma| >= min_phase_rate_fraction |sigma+| (the SLSQP design's zeta margin)
//   surface   y = H0 q - b(s) = 0, ydot = H0 qdot - b'(s) thetadot / (theta- - theta+) = 0 and
//             yddot = 0 with s = (c q - theta+) / (theta- - theta+): the motion lies on the surface
//             of the virtual constraints at every point, so it is the orbit of the `hzd` gait; the
//             phase rate at least min_phase_rate_fraction of its mean |theta- - theta+| / T, in
//             the step's direction; the swing contact above the clearance profile (inside points)
//   interval  the Hermite-Simpson defects along the phase, x = (theta, thetadot) with
//             xdot = (thetadot, thetaddot), theta = c q. On the surface the other n - 1
//             directions of the state are functions of theta at every point; their defects as
//             well would be more equalities than variables (n + 2(n-1) + 2n per point against
//             3n + n - 1 variables), and IPOPT refuses that. This is the collocation of the zero
//             dynamics with the full model's dynamics and limits at every point.
//   boundary  theta+ = c q_0, theta- = c q_N, the phase spanning at least 0.05 rad; periodicity
//             through the impact and the stance exchange, q_0 = Delta_q(q_N),
//             qdot_0 = Delta_qdot(q_N) qdot_N; the swing contact on the ground at the step length
//             at node N, moving down; the impulse pointing up and in the friction cone; the old
//             contact lifting; the multiplier (sigma+ / sigma-)^2 within its bound; the speed
//             when one is asked for
// Bounds on the variables hold the joint limits (q), the joint speeds (qdot, the contact's too)
// and the torque limits (tau) at every point exactly.
//   objective (cost-of-transport) each actuated joint's positive power tau_j qdot_j under its slack;
//             (peak-torque) each |tau_j| under the epigraph variable, at every point
// Cost, by the request's objective (docs/gaits.md, "Objectives"), Simpson's rule on each interval:
// torque-squared, the integral of |tau|^2 dt per step length (the SLSQP design's cost);
// cost-of-transport, the slacks' integral per m g L (at a solution each slack is max(tau qdot, 0):
// the smooth form of the positive work); peak-torque, the epigraph variable. The last two add a
// thousandth of the first.
// Every constraint is scaled to order one (by the weight, the hip height, sqrt(g l)); an equality
// is held at 0, an inequality written value <= 0.
#pragma once

#include "biped/model/robot_description.hpp"
#include "biped/model/types.hpp"
#include "gaits/periodic_gait_design.hpp"

#include <memory>
#include <string>
#include <vector>

namespace biped::gaits {

class CollocationTranscription {
 public:
  // `phase_direction`: +1 when theta grows along the step, -1 when it falls (the warm start's).
  // Throws GaitDesignError (gait_design_limits.hpp) for what the design cannot pose.
  CollocationTranscription(const RobotDescription& robot, const GaitDesignRequest& request, double phase_direction);
  ~CollocationTranscription();
  CollocationTranscription(const CollocationTranscription&) = delete;
  CollocationTranscription& operator=(const CollocationTranscription&) = delete;

  int dof() const;
  int intervals() const;
  int points() const { return 2 * intervals() + 1; }
  int degree() const;
  const RowN& phase() const;  // c: theta = c q
  double phaseDirection() const;

  // The layout of x.
  int variables() const;
  int qVariable(int point) const;                     // q at point p; qdot at +n, qddot at +2n
  int tauVariable(int point) const;                   // tau_1..tau_{n-1}
  int durationVariable() const;                       // T
  int thetaPlusVariable() const;
  int thetaMinusVariable() const;
  int sigmaPlusVariable() const;
  int alphaVariable(int actuated_joint, int k) const;  // joint r + 1's alpha_k
  // The objective's own variables after the coefficients: for cost-of-transport a slack per point and
  // actuated joint (W, >= its positive power), for peak-torque one epigraph variable (N m, >= every
  // |tau|); none for torque-squared.

  int constraints() const;
  int jacobianNonzeros() const;

  void variableBounds(double* lower, double* upper) const;
  // The solver's scale of each variable, 1 / its typical size: 1/rad for angles and coefficients,
  // by sqrt(g / l) and g / l for rates and accelerations, the weight times l for torques, the
  // momentum of the robot turning at 1 rad/s for sigma+, sqrt(l / g) for T (l the hip height).
  void variableScales(double* scale) const;
  void constraintBounds(double* lower, double* upper) const;

  // The scaled cost (what the solver minimises) and its gradient; costPerMetre is the same in
  // N^2 m s, the number an OrbitSummary's cost holds.
  double objective(const double* x) const;
  void objectiveGradient(const double* x, double* gradient) const;
  double costPerMetre(const double* x) const;
  // Every actuated joint's positive work over the step (Simpson on the points) / (m g L).
  double costOfTransport(const double* x) const;
  // The objective's own variables set from the rest of x: each slack to its positive power, the
  // peak to the largest |tau| (a start's, before the solve).
  void setObjectiveVariables(double* x) const;

  void evaluateConstraints(const double* x, double* g) const;
  // The constraint Jacobian in triplets: the structure is fixed at construction, each block's
  // rows dense in that block's variables; the values come from forward-mode automatic
  // differentiation of each block alone.
  void jacobianStructure(int* rows, int* columns) const;
  void jacobianValues(const double* x, double* values) const;

  // The Hessian of the Lagrangian cost_factor f + sum_i lambda_i g_i, lower triangle in triplets
  // without duplicates: for each block, central differences (step 1e-5 of each variable's size) of
  // the automatic gradient of its weighted rows in the variables it is nonlinear in, the rest by
  // symmetry; the cost's exactly.
  int hessianNonzeros() const;
  void hessianStructure(int* rows, int* columns) const;
  void hessianValues(const double* x, double cost_factor, const double* lambda, double* values) const;

  // What row `row` is, e.g. "the friction cone (forward) at point 13".
  std::string constraintName(int row) const;
  // The largest excess over its bounds of any scaled constraint or variable (by its typical size,
  // 1 / variableScales) at x, and which.
  double maxViolation(const double* x, std::string* worst = nullptr) const;
  // The inequalities within `band` of their bound at x and the joint, speed and torque limits
  // within `band` (relative for speeds and torques), by kind with how many points
  // ("the friction cone (forward) (3 points); the torque limit of stance_knee"), or "none".
  std::string activeConstraints(const double* x, double band) const;

  struct Model;

 private:
  std::unique_ptr<Model> model_;
};

}  // namespace biped::gaits

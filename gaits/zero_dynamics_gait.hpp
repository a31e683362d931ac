// The `hzd` gait: a periodic gait designed for the zero dynamics (gait_optimizer.hpp), read from
// its gait file and walked for a number of steps, alternating the stance, every step the same
// virtual constraints in the stance's own coordinates.
//
// The reference follows the measured state: theta = c q, thetadot = c qdot, and
//   q_d = q(theta),  qdot_d = Lambda(theta) thetadot,
//   qddot_d = Lambda(theta) thetaddot + Lambda'(theta) thetadot^2,
// with thetaddot the phase's acceleration if the actuated joints followed the constraints exactly
// from the measured state with tau_0 = 0: row 0 of the nominal M qdd + C + G = 0 with
// qdd = Lambda thetaddot + Lambda' thetadot^2 gives
//   thetaddot = -(M_0 . Lambda' thetadot^2 + C_0(q, qdot) + G_0(q)) / (M_0 . Lambda).
// On the orbit this is the zero dynamics' own acceleration; off it, the controllers' feedback
// corrects what it misses. Entry 0 of q_d is q0 on the surface at the measured theta.
//
// In time (sample(), for the start state, plots and the CSV) the gait is the orbit itself: theta(t)
// from the fixed point of the Poincare map, by integrating dt = dtheta / thetadot(theta).
#pragma once

#include "biped/model/chain_geometry.hpp"
#include "gaits/gait.hpp"
#include "gaits/periodic_gait_design.hpp"
#include "gaits/virtual_constraints.hpp"

#include <vector>

namespace biped::gaits {

class ZeroDynamicsGait : public Gait {
 public:
  // Throws std::invalid_argument (naming the gait file) when the design has no periodic orbit
  // (multiplier >= 1, or thetadot reaching zero).
  ZeroDynamicsGait(const RobotDescription& robot, const PeriodicGaitDesign& design, int steps, std::string source);

  int stepCount() const override { return steps_; }
  double stepDuration(int) const override { return period_s_; }
  Stance stance(int step) const override { return step % 2 == 0 ? first_stance_ : otherStance(first_stance_); }
  Point2 pivot(int step) const override { return Point2(step * step_length_m_, 0.0); }
  GaitSample sample(int step, double s) const override;
  CartesianSample cartesian(int step, double s) const override;
  bool stateDependent() const override { return true; }
  GaitSample sampleAtState(int step, double s, const VectorN& q, const VectorN& qdot,
                           const BipedDynamics& model) const override;

  const VirtualConstraints& constraints() const { return constraints_; }
  // The orbit: zeta+ at the fixed point, the multiplier, the phase rate just after an impact.
  double zetaFixed() const { return zeta_fixed_; }
  double multiplier() const { return multiplier_; }
  double stepLength() const { return step_length_m_; }

 private:
  // theta, thetadot, thetaddot on the orbit s seconds into a step.
  void orbitPhase(double s, double& theta, double& thetadot, double& thetaddot) const;

  VirtualConstraints constraints_;
  ChainModel right_, left_;
  Stance first_stance_ = Stance::Right;
  int steps_ = 1;
  double period_s_ = 0.0, step_length_m_ = 0.0, zeta_fixed_ = 0.0, multiplier_ = 0.0;
  // The orbit tabulated over the step: time, theta, thetadot, thetaddot (monotone in time).
  std::vector<double> table_t_, table_theta_, table_thetadot_, table_thetaddot_;
  mutable DynamicsTerms terms_;  // scratch of sampleAtState (a gait serves one simulation)
};

}  // namespace biped::gaits

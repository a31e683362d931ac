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
//
// Two starts. `orbit`: step 0 starts just after an impact at the fixed point's velocity.
// `rest`: the robot is held at rest on the step's own constraint surface at theta_0, the first
// phase past the top of V_Z where V_Z has fallen by 5% of its drop to theta- (the centre of mass
// just past the contact, so gravity turns it forward), and released: zeta = V_Z(theta_0) - V_Z
// grows from 0 through the rest of step 0, and the Poincare map brings the post-impact zeta to
// zeta* by the factor delta^2 per step. No separate transition gait is designed; step 0 is the
// remainder of the periodic step, from theta_0.
#pragma once

#include "biped/dynamics/robot_model.hpp"
#include "gaits/gait.hpp"
#include "gaits/periodic_gait_design.hpp"
#include "gaits/virtual_constraints.hpp"

#include <vector>

namespace biped::gaits {

class ZeroDynamicsGait : public Gait {
 public:
  // Throws std::invalid_argument (naming the gait file) when the design has no periodic orbit
  // (multiplier >= 1, or thetadot reaching zero).
  enum class Start { Orbit, Rest };
  ZeroDynamicsGait(std::shared_ptr<const RobotModel> robot, const PeriodicGaitDesign& design, int steps,
                   std::string source, Start start = Start::Orbit);

  int stepCount() const override { return steps_; }
  double stepDuration(int step) const override { return table(step).t.back(); }
  Stance stance(int step) const override { return step % 2 == 0 ? first_stance_ : otherStance(first_stance_); }
  Point2 pivot(int step) const override { return Point2(step * step_length_m_, 0.0); }
  GaitSample sample(int step, double s) const override;
  CartesianSample cartesian(int step, double s) const override;
  bool stateDependent() const override { return true; }
  std::optional<Ground> designedGround() const override { return ground_; }
  GaitSample sampleAtState(int step, double s, const VectorN& q, const VectorN& qdot,
                           const DynamicsTerms& nominal) const override;

  const VirtualConstraints& constraints() const { return constraints_; }
  // The orbit: zeta+ at the fixed point, the multiplier, the phase rate just after an impact.
  double zetaFixed() const { return zeta_fixed_; }
  double multiplier() const { return multiplier_; }
  double stepLength() const { return step_length_m_; }
  double period() const { return orbit_.t.back(); }
  double releasePhase() const { return first_.theta.front(); }  // theta at t = 0

 private:
  // The phase along a step, tabulated: time, theta, thetadot, thetaddot (monotone in time).
  struct PhaseTable {
    std::vector<double> t, theta, thetadot, thetaddot;
  };
  const PhaseTable& table(int step) const { return step == 0 ? first_ : orbit_; }
  // The reference at the surface's point p at theta (constraints_.surface(theta)) with the
  // phase's rate and acceleration.
  GaitSample onSurface(int step, double theta, const VirtualConstraints::SurfacePoint& p, double thetadot,
                       double thetaddot) const;
  // theta, thetadot, thetaddot s seconds into the step of `table`.
  static void phaseAt(const PhaseTable& table, double s, double& theta, double& thetadot, double& thetaddot);

  VirtualConstraints constraints_;
  std::shared_ptr<const RobotModel> robot_;
  Ground ground_;  // designed for
  Stance first_stance_ = Stance::Right;
  int steps_ = 1;
  double step_length_m_ = 0.0, zeta_fixed_ = 0.0, multiplier_ = 0.0;
  PhaseTable orbit_, first_;
};

}  // namespace biped::gaits

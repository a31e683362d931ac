#include "gaits/zero_dynamics_gait.hpp"

#include "gaits/hybrid_zero_dynamics.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace biped::gaits {

namespace {

VirtualConstraints constraintsOf(const PeriodicGaitDesign& d) {
  return VirtualConstraints(Eigen::Map<const RowN>(d.phase.data(), static_cast<Eigen::Index>(d.phase.size())),
                            d.theta_plus_rad, d.theta_minus_rad, BezierCurve(d.alpha));
}

// thetaddot of the zero dynamics: row 0 of the nominal dynamics with qdd = Lambda thetaddot +
// Lambda' thetadot^2 and tau_0 = 0, given the terms at the state.
double phaseAcceleration(const DynamicsTerms& terms, const VirtualConstraints::SurfacePoint& p, double thetadot) {
  const double kappa = terms.M.row(0).dot(p.lambda);
  return -(terms.M.row(0).dot(p.dlambda) * thetadot * thetadot + terms.C[0] + terms.G[0] + terms.F[0]) / kappa;
}

}  // namespace

ZeroDynamicsGait::ZeroDynamicsGait(const RobotDescription& robot, const PeriodicGaitDesign& design, int steps,
                                   std::string source)
    : constraints_(constraintsOf(design)),
      right_(buildChainModel(robot, Stance::Right)),
      left_(buildChainModel(robot, Stance::Left)),
      steps_(steps),
      terms_(robot.dof()) {
  const BipedDynamics nominal(robot, robot.reference_stance, UncertaintyLevels{0.0, 0.0});
  const ZeroDynamics z = analyzeZeroDynamics(nominal, constraints_);
  if (!z.exists)
    throw std::invalid_argument(source + ": the gait has no periodic orbit on robot '" + robot.name + "' (multiplier " +
                                std::to_string(z.multiplier) + ", zeta* " + std::to_string(z.zeta_fixed) +
                                ", max V_Z " + std::to_string(z.v_z_max) + ")");
  zeta_fixed_ = z.zeta_fixed;
  multiplier_ = z.multiplier;
  first_stance_ = robot.reference_stance;
  // The orbit on a fine grid of theta: V_Z by cumulative Simpson over half-steps, thetadot from
  // zeta* - V_Z, the time by Simpson on dt/dtheta = 1/thetadot.
  const int intervals = 400;
  const double a = constraints_.thetaPlus(), b = constraints_.thetaMinus(), h = (b - a) / intervals;
  const double sign = b > a ? 1.0 : -1.0;
  DynamicsTerms terms(robot.dof());
  struct Point {
    double kappa_g0, thetadot, thetaddot;
  };
  const auto at = [&](double theta, double zeta) {
    const auto p = constraints_.surface(theta);
    nominal.nominal(p.q, VectorN::Zero(robot.dof()), terms);
    const double kappa = terms.M.row(0).dot(p.lambda);
    Point out{kappa * terms.G[0], 0.0, 0.0};
    if (zeta >= 0) {
      out.thetadot = sign * std::sqrt(2.0 * std::max(zeta, 0.0)) / kappa;
      nominal.nominal(p.q, p.lambda * out.thetadot, terms);
      out.thetaddot = phaseAcceleration(terms, p, out.thetadot);
    }
    return out;
  };
  std::vector<double> v(intervals + 1, 0.0);
  double previous = at(a, -1).kappa_g0;
  for (int i = 0; i < intervals; ++i) {
    const double mid = at(a + (i + 0.5) * h, -1).kappa_g0, next = at(a + (i + 1) * h, -1).kappa_g0;
    v[i + 1] = v[i] + h / 6.0 * (previous + 4.0 * mid + next);
    previous = next;
  }
  table_t_.assign(intervals + 1, 0.0);
  table_theta_.resize(intervals + 1);
  table_thetadot_.resize(intervals + 1);
  table_thetaddot_.resize(intervals + 1);
  for (int i = 0; i <= intervals; ++i) {
    const Point p = at(a + i * h, zeta_fixed_ - v[i]);
    table_theta_[i] = a + i * h;
    table_thetadot_[i] = p.thetadot;
    table_thetaddot_[i] = p.thetaddot;
  }
  for (int i = 0; i < intervals; ++i) {
    // The trapezoid of dt/dtheta = 1/thetadot with its end slopes (corrected trapezoid, fourth order).
    const double f0 = 1.0 / table_thetadot_[i], f1 = 1.0 / table_thetadot_[i + 1];
    const double d0 = -table_thetaddot_[i] / std::pow(table_thetadot_[i], 3);  // d(1/thetadot)/dtheta
    const double d1 = -table_thetaddot_[i + 1] / std::pow(table_thetadot_[i + 1], 3);
    table_t_[i + 1] = table_t_[i] + h * (f0 + f1) / 2.0 + h * h * (d0 - d1) / 12.0;
  }
  period_s_ = table_t_.back();
  const Posture end = forwardKinematics(right_, constraints_.surface(b).q);
  step_length_m_ = end.swing_contact.x();
}

void ZeroDynamicsGait::orbitPhase(double s, double& theta, double& thetadot, double& thetaddot) const {
  const int last = static_cast<int>(table_t_.size()) - 1;
  if (s > period_s_) {  // a late touchdown: the phase goes on at its last rate and acceleration
    const double late = s - period_s_;
    thetaddot = table_thetaddot_[last];
    thetadot = table_thetadot_[last] + thetaddot * late;
    theta = table_theta_[last] + table_thetadot_[last] * late + 0.5 * thetaddot * late * late;
    return;
  }
  s = std::max(s, 0.0);
  const int i = std::clamp(static_cast<int>(std::upper_bound(table_t_.begin(), table_t_.end(), s) - table_t_.begin()) - 1,
                           0, last - 1);
  // Cubic Hermite in time between the two table points (values theta, slopes thetadot).
  const double dt = table_t_[i + 1] - table_t_[i], u = (s - table_t_[i]) / dt;
  const double h00 = 2 * u * u * u - 3 * u * u + 1, h10 = u * u * u - 2 * u * u + u, h01 = -2 * u * u * u + 3 * u * u,
               h11 = u * u * u - u * u;
  theta = h00 * table_theta_[i] + h10 * dt * table_thetadot_[i] + h01 * table_theta_[i + 1] + h11 * dt * table_thetadot_[i + 1];
  thetadot = (1 - u) * table_thetadot_[i] + u * table_thetadot_[i + 1];
  thetaddot = (1 - u) * table_thetaddot_[i] + u * table_thetaddot_[i + 1];
}

GaitSample ZeroDynamicsGait::sample(int step, double s) const {
  double theta = 0.0, thetadot = 0.0, thetaddot = 0.0;
  orbitPhase(s, theta, thetadot, thetaddot);
  const auto p = constraints_.surface(theta);
  GaitSample out;
  out.q_d = p.q;
  out.qdot_d = p.lambda * thetadot;
  out.qddot_d = p.lambda * thetaddot + p.dlambda * (thetadot * thetadot);
  out.stance = stance(step);
  out.step = step;
  out.phase = std::clamp(constraints_.normalizedPhase(theta), 0.0, 1.0);
  return out;
}

GaitSample ZeroDynamicsGait::sampleAtState(int step, double, const VectorN& q, const VectorN& qdot,
                                           const BipedDynamics& model) const {
  const double theta = constraints_.phase(q), thetadot = constraints_.phaseRate(qdot);
  const auto p = constraints_.surface(theta);
  model.nominal(q, qdot, terms_);
  const double thetaddot = phaseAcceleration(terms_, p, thetadot);
  GaitSample out;
  out.q_d = p.q;
  out.qdot_d = p.lambda * thetadot;
  out.qddot_d = p.lambda * thetaddot + p.dlambda * (thetadot * thetadot);
  out.stance = stance(step);
  out.step = step;
  out.phase = constraints_.normalizedPhase(theta);  // unclamped: beyond 1 the step is late
  return out;
}

CartesianSample ZeroDynamicsGait::cartesian(int step, double s) const {
  const GaitSample g = sample(step, s);
  const ChainModel& chain = g.stance == Stance::Right ? right_ : left_;
  const Posture p = forwardKinematics(chain, g.q_d);
  int hip = 0;
  while (hip + 1 < p.n && p.part[hip] != 't') ++hip;
  const Point2 origin = pivot(step);
  CartesianSample out;
  out.pivot = origin;
  out.stance_ankle = origin;
  out.hip = origin + p.joint[hip];
  out.swing_ankle = origin + p.swing_contact;
  out.swing_toe_tip = origin + p.swing_contact;
  out.hip_velocity = pointJacobian(chain, chain.joint(hip), g.q_d) * g.qdot_d;
  out.swing_toe_tip_velocity = pointJacobian(chain, chain.swing_contact, g.q_d) * g.qdot_d;
  out.torso_angle = absoluteAngles(chain, g.q_d)[hip];
  return out;
}

}  // namespace biped::gaits

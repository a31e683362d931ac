#include "gaits/zero_dynamics_gait.hpp"

#include "biped/dynamics/nominal_model.hpp"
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

ZeroDynamicsGait::ZeroDynamicsGait(std::shared_ptr<const RobotModel> model, const PeriodicGaitDesign& design, int steps,
                                   std::string source, Start start)
    : constraints_(constraintsOf(design)), robot_(std::move(model)), ground_(design.request.ground), steps_(steps) {
  const RobotDescription& robot = robot_->description();
  const NominalModel nominal(robot_, robot.reference_stance);
  const ZeroDynamics z = analyzeZeroDynamics(nominal, constraints_);
  if (!z.exists)
    throw std::invalid_argument(source + ": the gait has no periodic orbit on robot '" + robot.name + "' (multiplier " +
                                std::to_string(z.multiplier) + ", zeta* " + std::to_string(z.zeta_fixed) +
                                ", max V_Z " + std::to_string(z.v_z_max) + ")");
  zeta_fixed_ = z.zeta_fixed;
  multiplier_ = z.multiplier;
  first_stance_ = robot.reference_stance;
  // V_Z on a fine grid of theta by cumulative Simpson over half-steps; thetadot from zeta; the
  // time by the corrected trapezoid of dt/dtheta = 1/thetadot.
  const int intervals = 400;
  const double a = constraints_.thetaPlus(), b = constraints_.thetaMinus(), h = (b - a) / intervals;
  const double sign = b > a ? 1.0 : -1.0;
  DynamicsTerms terms(robot.dof());
  const auto kappaG0 = [&](double theta, double& kappa) {
    const auto p = constraints_.surface(theta);
    nominal.terms(p.q, VectorN::Zero(robot.dof()), terms);
    kappa = terms.M.row(0).dot(p.lambda);
    return kappa * terms.G[0];
  };
  std::vector<double> v(intervals + 1, 0.0), kappa(intervals + 1, 0.0);
  double unused = 0.0, previous = kappaG0(a, kappa[0]);
  for (int i = 0; i < intervals; ++i) {
    const double mid = kappaG0(a + (i + 0.5) * h, unused), next = kappaG0(a + (i + 1) * h, kappa[i + 1]);
    v[i + 1] = v[i] + h / 6.0 * (previous + 4.0 * mid + next);
    previous = next;
  }
  // The phase from grid index `from` with zeta(theta) = zeta_from - (V_Z(theta) - V_Z(theta_from)).
  const auto tabulate = [&](int from, double zeta_from) {
    PhaseTable t;
    for (int i = from; i <= intervals; ++i) {
      const double theta = a + i * h, zeta = zeta_from - (v[i] - v[from]);
      const auto p = constraints_.surface(theta);
      const double thetadot = sign * std::sqrt(2.0 * std::max(zeta, 0.0)) / kappa[i];
      nominal.terms(p.q, p.lambda * thetadot, terms);
      t.theta.push_back(theta);
      t.thetadot.push_back(thetadot);
      t.thetaddot.push_back(phaseAcceleration(terms, p, thetadot));
    }
    t.t.assign(t.theta.size(), 0.0);
    for (std::size_t i = 0; i + 1 < t.theta.size(); ++i) {
      if (t.thetadot[i] == 0.0) {
        // From rest: thetadot ~ thetaddot0 t, theta - theta0 ~ thetaddot0 t^2 / 2 over the first interval.
        t.t[i + 1] = t.t[i] + std::sqrt(2.0 * h / t.thetaddot[i]);
        continue;
      }
      const double f0 = 1.0 / t.thetadot[i], f1 = 1.0 / t.thetadot[i + 1];
      const double d0 = -t.thetaddot[i] / std::pow(t.thetadot[i], 3);  // d(1/thetadot)/dtheta
      const double d1 = -t.thetaddot[i + 1] / std::pow(t.thetadot[i + 1], 3);
      t.t[i + 1] = t.t[i] + h * (f0 + f1) / 2.0 + h * h * (d0 - d1) / 12.0;
    }
    return t;
  };
  orbit_ = tabulate(0, zeta_fixed_);
  if (start == Start::Orbit) {
    first_ = orbit_;
  } else {
    // Released at rest past the top of V_Z: V_Z must fall from there to theta- without rising back.
    const int top = static_cast<int>(std::max_element(v.begin(), v.end()) - v.begin());
    const double drop = v[top] - v[intervals];
    int from = top;
    while (from < intervals && v[from] > v[top] - 0.05 * drop) ++from;
    const bool falls = drop > 0 && from < intervals &&
                       std::all_of(v.begin() + from + 1, v.end(), [&](double x) { return x < v[from]; });
    if (!falls)
      throw std::invalid_argument(source + ": start = rest: released at rest anywhere on this step the robot does not "
                                  "fall forward through its end (V_Z does not fall to theta-)");
    first_ = tabulate(from, 0.0);
  }
  const Posture end = forwardKinematics(robot_->chain(Stance::Right), constraints_.surface(b).q);
  step_length_m_ = end.swing_contact.x();
}

void ZeroDynamicsGait::phaseAt(const PhaseTable& table, double s, double& theta, double& thetadot, double& thetaddot) {
  const int last = static_cast<int>(table.t.size()) - 1;
  const double duration = table.t.back();
  if (s > duration) {  // a late touchdown: the phase goes on at its last rate and acceleration
    const double late = s - duration;
    thetaddot = table.thetaddot[last];
    thetadot = table.thetadot[last] + thetaddot * late;
    theta = table.theta[last] + table.thetadot[last] * late + 0.5 * thetaddot * late * late;
    return;
  }
  s = std::max(s, 0.0);
  const int i = std::clamp(static_cast<int>(std::upper_bound(table.t.begin(), table.t.end(), s) - table.t.begin()) - 1,
                           0, last - 1);
  // Cubic Hermite in time between the two table points (values theta, slopes thetadot).
  const double dt = table.t[i + 1] - table.t[i], u = (s - table.t[i]) / dt;
  const double h00 = 2 * u * u * u - 3 * u * u + 1, h10 = u * u * u - 2 * u * u + u, h01 = -2 * u * u * u + 3 * u * u,
               h11 = u * u * u - u * u;
  theta = h00 * table.theta[i] + h10 * dt * table.thetadot[i] + h01 * table.theta[i + 1] + h11 * dt * table.thetadot[i + 1];
  thetadot = (1 - u) * table.thetadot[i] + u * table.thetadot[i + 1];
  thetaddot = (1 - u) * table.thetaddot[i] + u * table.thetaddot[i + 1];
}

GaitSample ZeroDynamicsGait::onSurface(int step, double theta, const VirtualConstraints::SurfacePoint& p, double thetadot,
                                       double thetaddot) const {
  GaitSample out;
  out.q_d = p.q;
  out.qdot_d = p.lambda * thetadot;
  out.qddot_d = p.lambda * thetaddot + p.dlambda * (thetadot * thetadot);
  out.stance = stance(step);
  out.step = step;
  out.phase = constraints_.normalizedPhase(theta);
  return out;
}

GaitSample ZeroDynamicsGait::sample(int step, double s) const {
  double theta = 0.0, thetadot = 0.0, thetaddot = 0.0;
  phaseAt(table(step), s, theta, thetadot, thetaddot);
  GaitSample out = onSurface(step, theta, constraints_.surface(theta), thetadot, thetaddot);
  out.phase = std::clamp(out.phase, 0.0, 1.0);
  return out;
}

GaitSample ZeroDynamicsGait::sampleAtState(int step, double, const VectorN& q, const VectorN& qdot,
                                           const DynamicsTerms& nominal) const {
  const double theta = constraints_.phase(q), thetadot = constraints_.phaseRate(qdot);
  // The phase is left unclamped: beyond 1 the step is late.
  const VirtualConstraints::SurfacePoint p = constraints_.surface(theta);
  return onSurface(step, theta, p, thetadot, phaseAcceleration(nominal, p, thetadot));
}

CartesianSample ZeroDynamicsGait::cartesian(int step, double s) const {
  const GaitSample g = sample(step, s);
  const ChainModel& chain = robot_->chain(g.stance);
  const Posture p = forwardKinematics(chain, g.q_d);
  const int hip = hipLink(chain);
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

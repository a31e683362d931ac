#include "biped/dynamics/robot_model.hpp"

#include "biped/dynamics/generic_scalar_dynamics.hpp"

#include <cmath>
#include <utility>

namespace biped {

namespace {

StanceModel buildStanceModel(const RobotDescription& robot, Stance stance) {
  StanceModel s;
  s.chain = buildChainModel(robot, stance);
  const int n = s.chain.n;
  s.nominal_distribution = massDistribution(s.chain, s.chain.mass_nominal_kg);
  for (int p = 0; p < n; ++p) {
    VectorN unit = VectorN::Zero(n);
    unit[p] = 1.0;
    s.link_unit[p] = massDistribution(s.chain, unit);
  }
  VectorN viscous = VectorN::Zero(n), coulomb = VectorN::Zero(n);
  for (int j = 0; j < n; ++j) {
    const JointData& joint = robot.joints[s.chain.physical_joint[j]];
    viscous[j] = joint.viscous_nominal_Nms;
    coulomb[j] = joint.coulomb_nominal_Nm;
  }
  s.nominal_friction = JointFriction(viscous, coulomb);
  return s;
}

}  // namespace

JointFriction::JointFriction(VectorN viscous, VectorN coulomb)
    : viscous_Nms_(std::move(viscous)),
      coulomb_Nm_(std::move(coulomb)),
      frictionless_((viscous_Nms_.array() == 0.0).all() && (coulomb_Nm_.array() == 0.0).all()) {}

VectorN jointFrictionTorque(const JointFriction& friction, double coulomb_velocity_radps, const VectorN& qdot) {
  const int n = static_cast<int>(qdot.size());
  if (friction.frictionless()) return VectorN::Zero(n);
  VectorN f(n);
  for (int j = 0; j < n; ++j) {
    // A frictionless joint (Table 1's robot has only those) skips the tanh, a third of a plant
    // evaluation's transcendental functions.
    const double coulomb_Nm = friction.coulomb_Nm()[j];
    const double coulomb = coulomb_Nm == 0.0 ? 0.0 : coulomb_Nm * std::tanh(qdot[j] / coulomb_velocity_radps);
    f[j] = friction.viscous_Nms()[j] * qdot[j] + coulomb;
  }
  return f;
}

RobotModel::RobotModel(RobotDescription description)
    : description_(std::move(description)),
      stances_{buildStanceModel(description_, Stance::Right), buildStanceModel(description_, Stance::Left)} {}

std::shared_ptr<const RobotModel> RobotModel::make(RobotDescription description) {
  return std::make_shared<const RobotModel>(std::move(description));
}

void RobotModel::nominalTerms(Stance s, const VectorN& q, const VectorN& qdot, DynamicsTerms& out) const {
  const StanceModel& m = stance(s);
  computeChainDynamics(m.chain, m.nominal_distribution, description_.gravity_mps2, q, qdot, out);
  out.F = jointFrictionTorque(m.nominal_friction, description_.coulomb_velocity_radps, qdot);
}

void RobotModel::nominalTerms(Stance s, const AngleTrig& trig, const VectorN& qdot, DynamicsTerms& out) const {
  const StanceModel& m = stance(s);
  computeChainDynamics(m.chain, m.nominal_distribution, description_.gravity_mps2, trig, qdot, out);
  out.F = jointFrictionTorque(m.nominal_friction, description_.coulomb_velocity_radps, qdot);
}

void RobotModel::nominalContactForceMap(Stance s, const VectorN& q, const VectorN& qdot, ContactForceMap& out) const {
  const StanceModel& m = stance(s);
  const ChainModel& chain = m.chain;
  const MassDistribution& md = m.nominal_distribution;
  const int n = chain.n;
  const generic::Trig<double> t = generic::trig<double>(chain, q);
  const generic::Vec<double> w = generic::angleMapApply<double>(chain, qdot);
  // The centre of mass's acceleration term by term (generic::pointAcceleration): the absolute
  // angular accelerations wdot = A qdd enter linearly, the rates w squared.
  Eigen::Matrix<double, 2, Eigen::Dynamic, Eigen::ColMajor, 2, kMaxDof> per_angle(2, n);
  out.f = Eigen::Vector2d(0.0, chain.mass_nominal_kg.sum() * description_.gravity_mps2);
  for (int k = 0; k < n; ++k) {
    const double across = chain.has_across ? md.h_across[k] : 0.0;
    const double px = md.h[k] * t.c[k] - across * t.s[k];
    const double py = md.h[k] * t.s[k] + across * t.c[k];
    per_angle(0, k) = -py;
    per_angle(1, k) = px;
    out.f[0] -= px * w[k] * w[k];
    out.f[1] -= py * w[k] * w[k];
  }
  out.J.noalias() = per_angle * chain.angle_map;
}

}  // namespace biped

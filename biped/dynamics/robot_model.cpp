#include "biped/dynamics/robot_model.hpp"

#include <cmath>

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
  s.nominal_friction.viscous_Nms = VectorN::Zero(n);
  s.nominal_friction.coulomb_Nm = VectorN::Zero(n);
  for (int j = 0; j < n; ++j) {
    const JointData& joint = robot.joints[s.chain.physical_joint[j]];
    s.nominal_friction.viscous_Nms[j] = joint.viscous_nominal_Nms;
    s.nominal_friction.coulomb_Nm[j] = joint.coulomb_nominal_Nm;
  }
  return s;
}

}  // namespace

VectorN jointFrictionTorque(const JointFriction& friction, double coulomb_velocity_radps, const VectorN& qdot) {
  const int n = static_cast<int>(qdot.size());
  VectorN f(n);
  for (int j = 0; j < n; ++j) {
    // A frictionless joint (Table 1's robot has only those) skips the tanh, a third of a plant
    // evaluation's transcendental functions.
    const double coulomb =
        friction.coulomb_Nm[j] == 0.0 ? 0.0 : friction.coulomb_Nm[j] * std::tanh(qdot[j] / coulomb_velocity_radps);
    f[j] = friction.viscous_Nms[j] * qdot[j] + coulomb;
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

}  // namespace biped

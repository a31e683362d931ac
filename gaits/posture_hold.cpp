#include "gaits/posture_hold.hpp"

#include "biped/support/parameters.hpp"

#include <algorithm>

namespace biped::gaits {

PostureHold::PostureHold(const RobotDescription& robot, const VectorN& posture, double duration_s, Stance stance)
    : chain_(buildChainModel(robot, stance)), posture_(posture), duration_s_(duration_s), stance_(stance) {
  if (posture.size() != robot.dof())
    throw ParameterError("gait 'hold': posture has " + std::to_string(posture.size()) + " angles; robot '" + robot.name +
                         "' (" + robot.source + ") has " + std::to_string(robot.dof()) + " joints");
}

GaitSample PostureHold::sample(int step, double s) const {
  GaitSample out;
  out.q_d = posture_;
  out.qdot_d = VectorN::Zero(posture_.size());
  out.qddot_d = VectorN::Zero(posture_.size());
  out.stance = stance_;
  out.step = step;
  out.phase = std::min(1.0, s / duration_s_);
  return out;
}

CartesianSample PostureHold::cartesian(int, double) const {
  const Posture p = forwardKinematics(chain_, posture_);
  const int hip = hipLink(chain_);
  CartesianSample out;
  out.hip = p.joint[hip];
  out.stance_ankle = Point2::Zero();
  out.swing_ankle = p.swing_contact;
  out.swing_toe_tip = p.swing_contact;
  out.torso_angle = absoluteAngles(chain_, posture_)[hip];
  return out;
}

}  // namespace biped::gaits

#include "gaits/gait_design_limits.hpp"

#include "biped/support/number_text.hpp"

#include <algorithm>
#include <limits>
#include <string>

namespace biped::gaits {

void checkDesignableRobot(const RobotDescription& robot, int degree) {
  if (robot.dof() < 3) throw GaitDesignError("gait design: robot '" + robot.name + "' (" + robot.source + ") has " +
                                             std::to_string(robot.dof()) + " joints; at least 3 are needed");
  if (robot.joints[0].actuated)
    throw GaitDesignError("gait design: joint 0 ('" + robot.joints[0].name + "') of robot '" + robot.name + "' (" +
                          robot.source + ") is actuated; the zero dynamics need the passive stance contact");
  if (degree < 3 || degree > 12)
    throw GaitDesignError("gait design: degree " + std::to_string(degree) + " is not valid; valid: 3..12");
  for (const JointData& j : robot.joints)
    if (j.viscous_nominal_Nms != 0.0 || j.coulomb_nominal_Nm != 0.0)
      throw GaitDesignError("gait design: joint '" + j.name + "' of robot '" + robot.name +
                            "' has nominal friction; the zero dynamics here are frictionless");
}

void checkDesignRequest(const GaitDesignRequest& request) {
  if (!(request.step_length_m > 0))
    throw GaitDesignError("gait design: step_length " + std::to_string(request.step_length_m) +
                          " m is not valid; valid: > 0");
  if (request.max_friction_ratio > request.ground.friction_coefficient)
    throw GaitDesignError("gait design: max_friction_ratio " + shortestText(request.max_friction_ratio) +
                          " exceeds the ground's friction_coefficient " +
                          shortestText(request.ground.friction_coefficient) +
                          "; a design may use at most the friction the floor has");
}

int hipTreeIndex(const ChainModel& chain) {
  const int hip = hipLink(chain);
  if (chain.part[hip] != 't')
    throw GaitDesignError("gait design: the robot has no unpaired link (torso) whose proximal joint is the hip");
  return hip;
}

double standingHipHeight(const RobotDescription& robot, const ChainModel& chain) {
  if (static_cast<int>(robot.standing_posture_rad.size()) != chain.n)
    throw GaitDesignError("gait design: robot '" + robot.name + "' (" + robot.source +
                          ") has no standing_posture; it is the design's starting point");
  const VectorN q_stand = Eigen::Map<const VectorN>(robot.standing_posture_rad.data(), chain.n);
  const Posture posture = forwardKinematics(chain, q_stand);
  double top = 0.0;
  for (int i = 0; i < chain.n; ++i) top = std::max(top, posture.joint[i].y());
  return std::max(0.1, top);
}

JointRange designJointRange(const JointData& joint, const GaitDesignRequest& request) {
  return {joint.lower_rad + request.joint_limit_margin_rad, joint.upper_rad - request.joint_limit_margin_rad};
}

double jointTorqueLimit(const JointData& joint, const GaitDesignRequest& request) {
  const double robot_limit =
      request.robot_torque_limits ? joint.torque_limit_Nm : std::numeric_limits<double>::infinity();
  const double limit = request.max_torque_Nm > 0 ? std::min(request.max_torque_Nm, robot_limit) : robot_limit;
  return limit * (1.0 - request.torque_limit_margin);
}

double minNormalForce(const GaitDesignRequest& request, double weight_N) {
  return std::max(request.min_normal_force_fraction * weight_N, request.ground.min_normal_force_N);
}

const char* objectiveName(GaitObjective objective) {
  switch (objective) {
    case GaitObjective::TorqueSquared: return "torque-squared";
    case GaitObjective::CostOfTransport: return "cost-of-transport";
    case GaitObjective::PeakTorque: return "peak-torque";
  }
  return "torque-squared";  // every objective is named above
}

std::optional<GaitObjective> objectiveNamed(const std::string& name) {
  for (GaitObjective o : kGaitObjectives)
    if (name == objectiveName(o)) return o;
  return std::nullopt;
}

std::string objectiveNames() {
  std::string names;
  for (GaitObjective o : kGaitObjectives) names += (names.empty() ? "" : ", ") + std::string(objectiveName(o));
  return names;
}

const char* landingConstraintName(LandingConstraint constraint) {
  switch (constraint) {
    case LandingConstraint::SwingOnGround: return "the swing contact on the ground at the impact";
    case LandingConstraint::StepLength: return "the step length";
    case LandingConstraint::SwingMovingDown: return "the swing contact moving down at the impact";
    case LandingConstraint::ImpulseUp: return "the impact impulse pointing up";
    case LandingConstraint::ImpulseFrictionForward: return "the impulse in the friction cone (forward)";
    case LandingConstraint::ImpulseFrictionBackward: return "the impulse in the friction cone (backward)";
    case LandingConstraint::OldContactLifting: return "the old stance contact lifting at the impact";
  }
  return "an unnamed landing constraint";  // every one is named above
}

}  // namespace biped::gaits

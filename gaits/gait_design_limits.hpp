// What both gait designers hold a design to: the SLSQP design over Bezier coefficients
// (gait_optimizer.hpp) and the direct collocation of one step (collocation_optimizer.hpp) read the
// same robot file and GaitDesignRequest through these functions, so that their gaits satisfy the
// same limits and can be compared.
#pragma once

#include "biped/model/chain_geometry.hpp"
#include "biped/model/robot_description.hpp"
#include "gaits/periodic_gait_design.hpp"

#include <optional>
#include <stdexcept>
#include <string>

namespace biped::gaits {

class GaitDesignError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Throws GaitDesignError naming what the zero dynamics cannot take: fewer than 3 joints, an
// actuated joint 0, a Bezier degree outside 3..12, nominal joint friction.
void checkDesignableRobot(const RobotDescription& robot, int degree);
// Throws GaitDesignError for a step length <= 0 or a design friction ratio above the floor's.
void checkDesignRequest(const GaitDesignRequest& request);

// The objective's name in files and on the command line ("torque-squared", "cost-of-transport",
// "peak-torque"), and back: nullopt for any other text.
constexpr GaitObjective kGaitObjectives[] = {GaitObjective::TorqueSquared, GaitObjective::CostOfTransport,
                                             GaitObjective::PeakTorque};
const char* objectiveName(GaitObjective objective);
std::optional<GaitObjective> objectiveNamed(const std::string& name);
// Every valid name, for messages: "torque-squared, cost-of-transport, peak-torque".
std::string objectiveNames();

// The verification grid of a design solved on `mesh_intervals`: 20 times finer, where every
// constraint is evaluated again on the orbit of the coefficients found (checkOrbit).
inline int verificationIntervals(int mesh_intervals) { return 20 * mesh_intervals; }
// A constraint exceeding its bound by more than this (scaled) on the verification grid makes the
// collocation refine its mesh.
constexpr double kMeshRefinementExcess = 0.01;

// The tree index of the unpaired link (torso), whose proximal joint is the hip.
int hipTreeIndex(const ChainModel& chain);
// m: the hip height at the standing posture (at least 0.1), the length the constraints are scaled by.
double standingHipHeight(const RobotDescription& robot, const ChainModel& chain);

// rad: the range the design keeps joint j in: the robot file's limits moved inwards by the
// request's joint_limit_margin (infinite where the file gives none).
struct JointRange {
  double lower, upper;
};
JointRange designJointRange(const JointData& joint, const GaitDesignRequest& request);

// N m: the bound on |tau_j| of actuated joint j, the robot file's torque_limit and the request's
// max_torque (when > 0), whichever is lower, less the request's torque_limit_margin of it;
// infinite when neither is given (the robot file's left out when robot_torque_limits is false).
double jointTorqueLimit(const JointData& joint, const GaitDesignRequest& request);
// N: the least normal force along the step, a fraction of the weight or the floor's own minimum.
double minNormalForce(const GaitDesignRequest& request, double weight_N);
// m: the height the swing contact must clear at phase s in [0, 1], peaking mid-step (any scalar:
// the collocation differentiates it in s).
template <class S>
S swingClearanceFloor(const GaitDesignRequest& request, const S& s) {
  return request.swing_clearance_m * 4.0 * s * (1.0 - s);
}

// The constraints at the impact, which both designers impose and name alike in their reports.
enum class LandingConstraint {
  SwingOnGround,
  StepLength,
  SwingMovingDown,
  ImpulseUp,
  ImpulseFrictionForward,
  ImpulseFrictionBackward,
  OldContactLifting,
};
const char* landingConstraintName(LandingConstraint constraint);

}  // namespace biped::gaits

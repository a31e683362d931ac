// What a controller or a gait may know about the robot (the paper's Assumption 1): the nominal
// M, C, G, F of the current stance's tree, the robot's description (names, limits; no actual
// model), and whether the stance contact can take a moment. Small on purpose: a law or a gait
// sees the robot through this and the nominal terms the closed loop evaluates once per sample
// (ControlInput::nominal), never through Simbody or the actual plant.
#pragma once

#include "biped/dynamics/robot_model.hpp"
#include "biped/support/enum_names.hpp"

#include <memory>
#include <string>

namespace biped {

// Whether the stance toe (joint 0) can take a moment at its ground contact. An extension of the
// paper, whose toe is an unactuated pin (eqs. 36-37, the default): with a flat stance foot whose
// zero-moment point stays inside the support, the ground can supply a moment at the toe, and then
// joint 0 follows its reference like the others (docs/controllers.md, "The actuated stance toe").
enum class StanceToe {
  Passive,   // the paper: tau_0 = 0, joint 0 moves by the zero dynamics
  Actuated,  // the contact takes a moment: u_0 = q0d'' + kd (q0d' - q0') + kp (q0d - q0)
};
inline constexpr std::array<EnumName<StanceToe>, 2> kStanceToeNames{
    {{StanceToe::Passive, "passive"}, {StanceToe::Actuated, "actuated"}}};
inline std::string toString(StanceToe s) { return enumName(kStanceToeNames, s); }
// Throws std::invalid_argument listing the valid names.
inline StanceToe stanceToeFromString(const std::string& text) { return parseEnum(kStanceToeNames, text, "stance_toe"); }

class NominalModel {
 public:
  NominalModel(std::shared_ptr<const RobotModel> model, Stance stance, StanceToe stance_toe = StanceToe::Passive)
      : model_(std::move(model)), stance_(stance), stance_toe_(stance_toe) {}
  // Over a model of its own (tests, one-off evaluations).
  NominalModel(const RobotDescription& robot, Stance stance, StanceToe stance_toe = StanceToe::Passive)
      : NominalModel(RobotModel::make(robot), stance, stance_toe) {}

  void terms(const VectorN& q, const VectorN& qdot, DynamicsTerms& out) const { model_->nominalTerms(stance_, q, qdot, out); }
  // The nominal ground force on the stance contact at (q, qdot) as a map of the accelerations.
  void contactForceMap(const VectorN& q, const VectorN& qdot, ContactForceMap& out) const {
    model_->nominalContactForceMap(stance_, q, qdot, out);
  }
  int dof() const { return model_->dof(); }                                  // n: joints 0..n-1
  const RobotDescription& robot() const { return model_->description(); }  // names, limits (no actual model)
  // N m, what actuator `joint` can apply (the robot file's torque_limit; infinite without one).
  // The closed loop clamps commands to it with actuator_limits = "saturate" (the default).
  double torqueLimit(int joint) const { return robot().joints[static_cast<std::size_t>(joint)].torque_limit_Nm; }
  const ChainModel& chain() const { return model_->chain(stance_); }      // the stance's tree, nominal masses
  const std::shared_ptr<const RobotModel>& model() const { return model_; }
  Stance stance() const { return stance_; }
  StanceToe stanceToe() const { return stance_toe_; }

 private:
  std::shared_ptr<const RobotModel> model_;
  Stance stance_;
  StanceToe stance_toe_;
};

}  // namespace biped

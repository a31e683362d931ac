#include "controllers/computed_torque.hpp"

#include "controllers/controller_checks.hpp"

namespace biped {

ComputedTorqueGains matchedComputedTorqueGains(const ActuatedVector& K1, const ActuatedVector& K2,
                                               const StanceToeGains& toe) {
  return {(K1.cwiseProduct(K2).array() + 1.0).matrix(), K1 + K2, toe};
}

ComputedTorqueController::ComputedTorqueController(const ComputedTorqueGains& gains, std::string name)
    : gains_(gains), owner_("controller '" + name + "'"), diagnostic_names_{"U0"} {}

void ComputedTorqueController::reset(const NominalModel& model, bool /*first_run: CTC has no state*/) {
  checkGainCount(model, gains_.Kp.size(), owner_.c_str());
  checkGainCount(model, gains_.Kd.size(), owner_.c_str());
  model_ = model;
  toe_command_ = 0.0;
}

void ComputedTorqueController::computeControl(const ControlInput& in, ControlOutput& out) {
  checkSample(model_, in, owner_.c_str());
  const JointReference& r = in.reference;
  const ActuatedVector u = actuatedPart(r.qddot) +
                           gains_.Kd.cwiseProduct(actuatedPart(r.qdot) - actuatedPart(in.qdot)) +
                           gains_.Kp.cwiseProduct(actuatedPart(r.q) - actuatedPart(in.q));
  const UnderactuatedTorque torque = torqueWithStanceToe(in.nominal, model_->stanceToe(), gains_.toe, in, u);
  toe_command_ = torque.U[0];
  out.tau = torque.tau;
  out.toe_moment_required = torque.toe_moment_required;
}

void ComputedTorqueController::diagnostics(std::vector<double>& values) const { values.assign({toe_command_}); }

}  // namespace biped

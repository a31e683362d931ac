#include "controllers/computed_torque.hpp"

#include "controllers/controller_checks.hpp"

namespace biped {

ComputedTorqueGains matchedComputedTorqueGains(const ActuatedVector& K1, const ActuatedVector& K2,
                                               const StanceToeGains& toe) {
  return {(K1.cwiseProduct(K2).array() + 1.0).matrix(), K1 + K2, toe};
}

ComputedTorqueController::ComputedTorqueController(const ComputedTorqueGains& gains, std::string name)
    : gains_(gains), owner_("controller '" + name + "'"), diagnostic_names_{"U0", "toe_moment_required"} {}

void ComputedTorqueController::reset(const NominalModel& model, bool /*first_run: CTC has no state*/) {
  checkGainCount(model, gains_.Kp.size(), owner_.c_str());
  checkGainCount(model, gains_.Kd.size(), owner_.c_str());
  model_ = model;
  toe_command_ = 0.0;
  toe_moment_required_ = 0.0;
}

VectorN ComputedTorqueController::computeTorque(const ControlInput& in) {
  checkSample(model_, in, owner_.c_str());
  DynamicsTerms terms(model_->dof());
  model_->terms(in.q, in.qdot, terms);
  const JointReference& r = in.reference;
  const ActuatedVector u = actuatedPart(r.qddot) +
                           gains_.Kd.cwiseProduct(actuatedPart(r.qdot) - actuatedPart(in.qdot)) +
                           gains_.Kp.cwiseProduct(actuatedPart(r.q) - actuatedPart(in.q));
  const UnderactuatedTorque out = torqueWithStanceToe(terms, model_->stanceToe(), gains_.toe, in, u);
  toe_command_ = out.U[0];
  toe_moment_required_ = out.toe_moment_required;
  return out.tau;
}

void ComputedTorqueController::diagnostics(std::vector<double>& values) const {
  values.assign({toe_command_, toe_moment_required_});
}

}  // namespace biped

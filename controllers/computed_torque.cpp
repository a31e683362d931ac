#include "controllers/computed_torque.hpp"

#include "controllers/controller_checks.hpp"

namespace biped {

ComputedTorqueController::ComputedTorqueController(const ComputedTorqueGains& gains)
    : gains_(gains), diagnostic_names_{"U0", "toe_moment_required"} {}

void ComputedTorqueController::reset(const NominalModel& model, bool /*first_run: CTC has no state*/) {
  checkGainCount(model, gains_.Kp.size(), "controller 'ctc'");
  checkGainCount(model, gains_.Kd.size(), "controller 'ctc'");
  model_ = model;
  toe_command_ = 0.0;
  toe_moment_required_ = 0.0;
}

VectorN ComputedTorqueController::computeTorque(const ControlInput& in) {
  checkSample(model_, in, "controller 'ctc'");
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

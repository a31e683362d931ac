#include "controllers/adaptive_backstepping.hpp"

#include "controllers/controller_checks.hpp"

#include <cmath>
#include <stdexcept>

namespace biped {

SrwnnInputScaling srwnnInputScalingFromString(const std::string& text) {
  return parseEnum(kSrwnnInputScalingNames, text, "SRWNN input scaling");
}

AdaptiveBacksteppingController::AdaptiveBacksteppingController(const AdaptiveBacksteppingSettings& settings)
    : settings_(settings),
      actuated_(static_cast<int>(settings.K1.size())),
      networks_(actuated_, Srwnn(settings.derivative)),
      adaptation_(actuated_),
      pending_rate_(actuated_) {
  if (settings_.K2.size() != actuated_ || (settings_.observer && settings_.lambda.size() != actuated_))
    throw std::invalid_argument("controller 'iabc': K1, K2 and lambda must have one entry per actuated joint (" +
                                std::to_string(actuated_) + ")");
  if (settings_.output_scale.size() == 0) output_scale_ = ActuatedVector::Ones(actuated_);
  else if (settings_.output_scale.size() == 1) output_scale_ = ActuatedVector::Constant(actuated_, settings_.output_scale[0]);
  else if (settings_.output_scale.size() == actuated_) output_scale_ = settings_.output_scale;
  else
    throw std::invalid_argument("controller 'iabc': output_scale must have 1 or " + std::to_string(actuated_) +
                                " entries (one per actuated joint), not " + std::to_string(settings_.output_scale.size()));
  input_center_ = ActuatedVector::Zero(actuated_);
  input_half_range_ = ActuatedVector::Ones(actuated_);
  for (int i = 0; i < actuated_; ++i) {
    adaptation_[i] = settings_.adaptation;
    adaptation_[i].lambda = settings_.observer ? settings_.lambda[i] : 0.0;
  }
  diagnostic_names_.push_back("U0");
  initializeNetworks();
}

void AdaptiveBacksteppingController::initializeNetworks() {
  // One generator for all the networks, drawn in joint order: the seed fixes every weight.
  SeededUniform uniform(settings_.seed);
  for (int i = 0; i < actuated_; ++i) {
    networks_[i].setWeights(drawInitialWeights(settings_.initialization, settings_.adaptation.d_floor, uniform));
    networks_[i].clearMemory();
    pending_rate_[i].setZero();
  }
  gamma_hat_ = ActuatedVector::Zero(actuated_);
}

void AdaptiveBacksteppingController::reset(const NominalModel& model, bool first_run) {
  checkGainCount(model, actuated_, settings_.observer ? "controller 'iabc'" : "controller 'backstepping'");
  model_ = model;
  // Input scaling from the limits of chain joint l (the same role, stance ball ..., in either stance).
  for (int i = 0; i < actuated_; ++i) {
    input_center_[i] = 0.0;
    input_half_range_[i] = 1.0;
    if (settings_.input_scaling != SrwnnInputScaling::JointRange) continue;
    const JointData& joint = model.robot().joints[static_cast<std::size_t>(i + 1)];
    if (std::isfinite(joint.lower_rad) && std::isfinite(joint.upper_rad) && joint.upper_rad > joint.lower_rad) {
      input_center_[i] = 0.5 * (joint.lower_rad + joint.upper_rad);
      input_half_range_[i] = 0.5 * (joint.upper_rad - joint.lower_rad);
    }
  }
  if (first_run || settings_.reinitialize_on_exchange) initializeNetworks();
  toe_command_ = 0.0;
}

void AdaptiveBacksteppingController::computeControl(const ControlInput& in, ControlOutput& out) {
  checkSample(model_, in, settings_.observer ? "controller 'iabc'" : "controller 'backstepping'");
  const JointReference& r = in.reference;
  const ActuatedVector Z1 = actuatedPart(in.q) - actuatedPart(r.q);
  const ActuatedVector Z1_dot = actuatedPart(in.qdot) - actuatedPart(r.qdot);
  const ActuatedVector Z2 = Z1_dot + settings_.K1.cwiseProduct(Z1);

  if (settings_.observer) {
    for (int i = 0; i < actuated_; ++i) {
      const int l = i + 1;
      Srwnn& net = networks_[i];
      net.setWeights(advanceWeights(net.weights(), pending_rate_[i], in.dt, adaptation_[i]));
      const Srwnn::Input x = settings_.input_scaling == SrwnnInputScaling::None
                                 ? Srwnn::Input(in.q[l], in.qdot[l])
                                 : Srwnn::Input((in.q[l] - input_center_[i]) / input_half_range_[i],
                                                in.qdot[l] / input_half_range_[i]);
      // s_l = 1 (the default) multiplies exactly: the paper's numbers bit for bit.
      gamma_hat_[i] = output_scale_[i] * net.step(x);
      const Srwnn::Weights gradient = output_scale_[i] * net.gradient();  // dGamma_hat_l / dW
      pending_rate_[i] = adaptationRate(net.weights(), gradient, Z2[i], adaptation_[i]);
    }
  }

  const ActuatedVector u = -gamma_hat_ - settings_.K1.cwiseProduct(Z1_dot) + actuatedPart(r.qddot) -
                           settings_.K2.cwiseProduct(Z2) - Z1;
  const UnderactuatedTorque torque = torqueWithStanceToe(in.nominal, model_->stanceToe(), settings_.toe, in, u);
  toe_command_ = torque.U[0];
  out.tau = torque.tau;
  out.toe_moment_required = torque.toe_moment_required;
  const int n = actuated_ + 1;
  out.gamma_hat.resize(n);
  out.gamma_hat[0] = 0.0;
  out.gamma_hat.tail(actuated_) = gamma_hat_;
  if (!settings_.observer) return;
  out.weight_norm.resize(n);
  out.weight_norm[0] = 0.0;
  for (int i = 0; i < actuated_; ++i) out.weight_norm[i + 1] = networks_[i].weights().norm();
}

void AdaptiveBacksteppingController::diagnostics(std::vector<double>& values) const { values.assign({toe_command_}); }

const Srwnn& AdaptiveBacksteppingController::network(int joint) const {
  if (!settings_.observer) throw std::logic_error("controller 'backstepping' has no SRWNN (Gamma_hat = 0)");
  if (joint < 1 || joint > actuated_)
    throw std::out_of_range("SRWNN of joint " + std::to_string(joint) + " requested; valid: 1.." +
                            std::to_string(actuated_));
  return networks_[joint - 1];
}

}  // namespace biped

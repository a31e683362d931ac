// The paper's intelligent adaptive backstepping controller (IABC, Section 3) and its ablation.
//
// For each actuated joint l = 1..8 (chain coordinates of the current stance):
//   Z1_l = q_l - q_d,l                               (eq. 6)
//   s_l  = -K1_l Z1_l + q_d,l'                       (eq. 8)
//   Z2_l = q_l' - s_l = Z1_l' + K1_l Z1_l
//   u_l  = -Gamma_hat_l - K1_l Z1_l' + q_d,l'' - K2_l Z2_l - Z1_l      (eqs. 22, 38)
// then U_0 from eq. (37) (or the actuated-toe law, stance_toe.hpp) and tau = M U + C + G + F
// (eq. 36) with the nominal terms.
// Gamma_hat_l is the output of SRWNN l (srwnn.hpp) with inputs X1_l = q_l, X2_l = q_l'; its nine
// weights follow eq. (23) or a Remark-1 variant (srwnn_adaptation.hpp), integrated with forward
// Euler at the controller rate.
//
// With the observer off, Gamma_hat = 0 and the law is plain backstepping (eq. 14 without the
// unknown Gamma): the `backstepping` ablation, which shows what the network adds.
//
// One computeTorque call is one sample: the weights advance over the interval dt that just
// ended, each network's recurrence runs once, and the new rate is kept for the next sample.
//
// Options of a research implementation (not the paper's; the defaults are the paper's law):
//   input scaling  joint_range: network l sees x = ((q_l - c_l) / h_l, q_l' / h_l) with c_l, h_l the
//                  centre and half-width of joint l's limits in the robot file (q_l' in half-ranges
//                  per second); a joint without two finite limits keeps its raw inputs.
//   output scale   Gamma_hat_l = s_l y_l, so the adaptation uses the gradient s_l Theta_l of Gamma_hat_l.
//   normalization  srwnn_adaptation.hpp (lambda Theta Z2 / (1 + |Theta|^2)).
#pragma once

#include "controllers/controller.hpp"
#include "controllers/srwnn.hpp"
#include "controllers/srwnn_adaptation.hpp"
#include "controllers/underactuation.hpp"

#include <array>
#include <cstdint>
#include <optional>

namespace biped {

enum class SrwnnInputScaling { None, JointRange };
inline constexpr std::array<EnumName<SrwnnInputScaling>, 2> kSrwnnInputScalingNames{
    {{SrwnnInputScaling::None, "none"}, {SrwnnInputScaling::JointRange, "joint_range"}}};
// "none" | "joint_range"; throws std::invalid_argument naming the valid ones.
SrwnnInputScaling srwnnInputScalingFromString(const std::string& text);

struct AdaptiveBacksteppingSettings {
  ActuatedVector K1;  // 1/s, one per actuated joint
  ActuatedVector K2;  // 1/s
  StanceToeGains toe;                          // joint 0, with an actuated stance toe only
  bool observer = true;                        // false: Gamma_hat = 0 (the ablation)
  // Used only with the observer:
  ActuatedVector lambda;  // lambda_l of eq. (23)
  AdaptationSettings adaptation;                   // its lambda is replaced by lambda_l per joint
  SrwnnDerivative derivative = SrwnnDerivative::Truncated;
  SrwnnInitialization initialization;
  std::uint64_t seed = 1;
  bool reinitialize_on_exchange = false;  // at a stance exchange: back to the seeded weights
  SrwnnInputScaling input_scaling = SrwnnInputScaling::None;  // None: x = (q_l, q_l'), the paper's
  ActuatedVector output_scale;  // s_l, Gamma_hat_l = s_l y_l; empty: 1 for every joint (the paper)
};

class AdaptiveBacksteppingController : public Controller {
 public:
  explicit AdaptiveBacksteppingController(const AdaptiveBacksteppingSettings& settings);

  // first_run (or reinitialize_on_exchange): weights drawn again from the seed, memory cleared.
  // Otherwise the networks keep weights, memory and the pending adaptation step: network l
  // stays with chain joint l, whose role (stance ball, ..., swing ball) is the same in every step.
  void reset(const NominalModel& model, bool first_run) override;
  // Reports Gamma_hat_l (rad/s^2; 0 in the ablation, whose law uses exactly that) and, with the
  // observer, ||W_hat_l|| (L2).
  void computeControl(const ControlInput& in, ControlOutput& out) override;
  ControlOutputs outputs() const override { return {true, true, settings_.observer}; }
  // U0 (rad/s^2).
  const std::vector<std::string>& diagnosticNames() const override { return diagnostic_names_; }
  void diagnostics(std::vector<double>& values) const override;

  // Network of joint l = 1..n-1 (for tests and inspection; requires the observer).
  const Srwnn& network(int joint) const;

 private:
  void initializeNetworks();

  AdaptiveBacksteppingSettings settings_;
  std::optional<NominalModel> model_;
  int actuated_ = 0;                          // n - 1, from the gains
  std::vector<Srwnn> networks_;                // one per actuated joint
  std::vector<AdaptationSettings> adaptation_;  // per joint (lambda_l)
  std::vector<Srwnn::Weights> pending_rate_;    // W' at the last sample
  ActuatedVector output_scale_;                 // s_l (1: the paper)
  ActuatedVector input_center_, input_half_range_;  // c_l, h_l of input_scaling = joint_range (0, 1: raw)
  ActuatedVector gamma_hat_;
  double toe_command_ = 0.0;  // U[0] of the last sample, rad/s^2
  std::vector<std::string> diagnostic_names_;
};

}  // namespace biped

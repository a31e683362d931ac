// Computed-torque control (CTC), the paper's baseline in Section 4:
//   u_l = q_d,l'' + Kd_l (q_d,l' - q_l') + Kp_l (q_d,l - q_l),  l = 1..8,
// with joint 0's command from eq. (37) (or the actuated-toe law, stance_toe.hpp) and
// tau = M U + C + G + F (eq. 36), nominal terms only. Reports the toe moment (underactuation.hpp);
// diagnostic U0 (rad/s^2).
#pragma once

#include "controllers/controller.hpp"
#include "controllers/underactuation.hpp"

#include <optional>
#include <string>

namespace biped {

struct ComputedTorqueGains {
  ActuatedVector Kp;  // 1/s^2, one per actuated joint
  ActuatedVector Kd;  // 1/s
  StanceToeGains toe;                          // joint 0, with an actuated stance toe only
};

// The CTC gains whose error dynamics on the nominal model equal the backstepping law's
// (adaptive_backstepping.hpp with Gamma_hat = 0): with e = q - q_d, Z2 = e' + K1 e and
// u = q_d'' - K1 e' - K2 Z2 - e give e'' + (K1 + K2) e' + (K1 K2 + 1) e = 0, so
// Kp = K1 K2 + 1 (1/s^2) and Kd = K1 + K2 (1/s), joint by joint. The controller `ctc_matched`
// uses them: the comparison of CTC and IABC at equal closed-loop poles.
ComputedTorqueGains matchedComputedTorqueGains(const ActuatedVector& K1, const ActuatedVector& K2,
                                               const StanceToeGains& toe);

class ComputedTorqueController : public Controller {
 public:
  // `name` is the registry's name, for messages ("ctc" or "ctc_matched").
  ComputedTorqueController(const ComputedTorqueGains& gains, std::string name);

  void reset(const NominalModel& model, bool first_run) override;
  void computeControl(const ControlInput& in, ControlOutput& out) override;
  ControlOutputs outputs() const override { return {true, false, false}; }
  const std::vector<std::string>& diagnosticNames() const override { return diagnostic_names_; }
  void diagnostics(std::vector<double>& values) const override;

 private:
  ComputedTorqueGains gains_;
  std::string owner_;  // "controller '<name>'"
  std::optional<NominalModel> model_;
  double toe_command_ = 0.0;  // U[0] of the last sample, rad/s^2
  std::vector<std::string> diagnostic_names_;
};

}  // namespace biped

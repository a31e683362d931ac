// Computed-torque control (CTC), the paper's baseline in Section 4:
//   u_l = q_d,l'' + Kd_l (q_d,l' - q_l') + Kp_l (q_d,l - q_l),  l = 1..8,
// with joint 0's command from eq. (37) (or the actuated-toe law, stance_toe.hpp) and
// tau = M U + C + G + F (eq. 36), nominal terms only. Diagnostics: U0 (rad/s^2) and
// toe_moment_required (N m, underactuation.hpp).
#pragma once

#include "controllers/controller.hpp"
#include "controllers/underactuation.hpp"

#include <optional>

namespace biped {

struct ComputedTorqueGains {
  ActuatedVector Kp;  // 1/s^2, one per actuated joint
  ActuatedVector Kd;  // 1/s
  StanceToeGains toe;                          // joint 0, with an actuated stance toe only
};

class ComputedTorqueController : public Controller {
 public:
  explicit ComputedTorqueController(const ComputedTorqueGains& gains);

  void reset(const NominalModel& model, bool first_run) override;
  VectorN computeTorque(const ControlInput& in) override;
  const std::vector<std::string>& diagnosticNames() const override { return diagnostic_names_; }
  void diagnostics(std::vector<double>& values) const override;

 private:
  ComputedTorqueGains gains_;
  std::optional<NominalModel> model_;
  double toe_command_ = 0.0;          // U[0] of the last sample, rad/s^2
  double toe_moment_required_ = 0.0;  // N m (underactuation.hpp)
  std::vector<std::string> diagnostic_names_;
};

}  // namespace biped

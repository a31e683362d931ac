// The gains of the one law that tracks q0's reference when the stance toe can take a moment
// (StanceToe::Actuated, biped/dynamics/nominal_model.hpp: a property of the robot's contact, told
// to the controller by NominalModel::stanceToe()). The gains are the controller's own parameters
// (toe_kp, toe_kd; defaults from controllers/gains/<robot>_stance_toe.toml); the law is in
// controllers/underactuation.hpp.
#pragma once

#include "biped/dynamics/nominal_model.hpp"

namespace biped {

struct StanceToeGains {
  double kp = 0.0;  // 1/s^2
  double kd = 0.0;  // 1/s
};

}  // namespace biped

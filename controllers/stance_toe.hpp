// Whether the stance toe (joint 0) can take a moment at its ground contact, and the gains of the
// one law that tracks q0's reference when it can. An extension of the paper, whose toe is an
// unactuated pin (eqs. 36-37, the default): with a flat stance foot whose zero-moment point stays
// inside the support, the ground can supply a moment at the toe, and then joint 0 follows its
// reference like the others (docs/controllers.md, "The actuated stance toe"). The contact mode is
// a property of the robot's contact, told to the controller by NominalModel::stanceToe(); the
// gains are the controller's own parameters (toe_kp, toe_kd; defaults from
// controllers/gains/<robot>_stance_toe.toml); the law is in controllers/underactuation.hpp.
#pragma once

#include <stdexcept>
#include <string>

namespace biped {

enum class StanceToe {
  Passive,   // the paper: tau_0 = 0, joint 0 moves by the zero dynamics
  Actuated,  // the contact takes a moment: u_0 = q0d'' + kd (q0d' - q0') + kp (q0d - q0)
};

std::string toString(StanceToe s);
StanceToe stanceToeFromString(const std::string& text);  // throws std::invalid_argument listing the valid names

struct StanceToeGains {
  double kp = 0.0;  // 1/s^2
  double kd = 0.0;  // 1/s
};

}  // namespace biped

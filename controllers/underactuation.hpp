// The unactuated stance toe (joint 0) in every control law, eqs. (36)-(37) of the paper.
//
// A law chooses the acceleration command U_1..U_8 for the eight actuated joints. The torque is
// tau = M U + C + G + F (eq. 36), and the command of joint 0 is picked by eq. (37) so that the
// first row of that torque vanishes: the toe is a pin, it cannot push. With the nominal plant
// the joints 1..8 then accelerate exactly as U says, whatever joint 0 does (its motion is the
// zero dynamics of the closed loop).
#pragma once

#include "biped/planar_dynamics.hpp"
#include "biped/types.hpp"

namespace biped {

inline constexpr int kActuated = kDof - 1;  // joints 1..8
using ActuatedVector = Eigen::Matrix<double, kActuated, 1>;

struct UnderactuatedTorque {
  Vector9 tau = Vector9::Zero();  // N m, tau[0] == 0.0 exactly
  Vector9 U = Vector9::Zero();    // rad/s^2, U[0] from eq. (37), U[1..8] the law's command
};

// `terms`: nominal M, C, G, F at the sampled state. `u_actuated[l-1]` is the command of joint l.
UnderactuatedTorque torqueWithPassiveToe(const DynamicsTerms& terms, const ActuatedVector& u_actuated);

// Entries 1..8 of a nine-vector (joint l at index l-1).
inline ActuatedVector actuatedPart(const Vector9& v) { return v.tail<kActuated>(); }

}  // namespace biped

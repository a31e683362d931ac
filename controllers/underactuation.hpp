// The stance toe (joint 0) in every control law: eqs. (36)-(37) of the paper, and the actuated
// extension of stance_toe.hpp.
//
// A law chooses the acceleration command U_1..U_8 for the eight actuated joints. The torque is
// tau = M U + C + G + F (eq. 36). With the paper's passive toe the command of joint 0 is picked
// by eq. (37) so that the first row of that torque vanishes: the toe is a pin, it cannot push.
// With the nominal plant the joints 1..8 then accelerate exactly as U says, whatever joint 0 does
// (its motion is the zero dynamics of the closed loop). With an actuated toe, U_0 is the shared
// tracking law of q0 and all nine rows of tau are applied.
#pragma once

#include "biped/dynamics/planar_dynamics.hpp"
#include "biped/model/types.hpp"
#include "controllers/controller.hpp"
#include "controllers/stance_toe.hpp"

namespace biped {

// The actuated joints 1..n-1 (every joint but the stance contact), joint l at index l-1.
using ActuatedVector = VectorN;

struct UnderactuatedTorque {
  VectorN tau;  // N m; tau[0] == 0.0 exactly with a passive toe
  VectorN U;    // rad/s^2, U[0] from eq. (37) or the toe law, U[1..n-1] the law's command
  // Row 0 of M U + C + G + F with U_0 = the toe law's command: the moment the ground must supply
  // at the toe for joint 0 to follow its reference (N m). Equal to tau[0] with an actuated toe;
  // with a passive one it is what eq. (37) leaves out (a diagnostic, never applied).
  double toe_moment_required = 0.0;
};

// `terms`: nominal M, C, G, F at the sampled state. `u_actuated[l-1]` is the command of joint l.
UnderactuatedTorque torqueWithPassiveToe(const DynamicsTerms& terms, const ActuatedVector& u_actuated);

// The joint-0 law: u_0 = q0d'' + kd (q0d' - q0') + kp (q0d - q0), rad/s^2.
double stanceToeCommand(const StanceToeGains& gains, const ControlInput& in);

// The shared step of every acceleration-level law: eq. (37) with a passive toe, the toe law with
// an actuated one; then tau = M U + C + G + F.
UnderactuatedTorque torqueWithStanceToe(const DynamicsTerms& terms, StanceToe contact, const StanceToeGains& gains,
                                        const ControlInput& in, const ActuatedVector& u_actuated);

// For torque-level laws (e.g. the example plugin), which choose tau_1..8 directly: the toe torque
// that makes joint 0 accelerate as the toe law says on the nominal plant, given those torques
// (0 with a passive toe). Solves the actuated block of M; no allocation.
double stanceToeTorque(const DynamicsTerms& terms, StanceToe contact, const StanceToeGains& gains,
                       const ControlInput& in, const ActuatedVector& tau_actuated);

// Entries 1..n-1 of a joint vector (joint l at index l-1).
inline ActuatedVector actuatedPart(const VectorN& v) { return v.tail(v.size() - 1); }

}  // namespace biped

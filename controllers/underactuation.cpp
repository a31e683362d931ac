#include "controllers/underactuation.hpp"

namespace biped {

UnderactuatedTorque torqueWithPassiveToe(const DynamicsTerms& terms, const ActuatedVector& u_actuated) {
  UnderactuatedTorque out;
  out.U.tail<kActuated>() = u_actuated;
  // Eq. (37): row 0 of M U + C + G + F is zero. M(0,0) > 0 because M is positive definite.
  const double row0_without_u0 =
      terms.M.row(0).tail<kActuated>().dot(u_actuated) + terms.C[0] + terms.G[0] + terms.F[0];
  out.U[0] = -row0_without_u0 / terms.M(0, 0);
  out.tau.noalias() = terms.M * out.U;
  out.tau += terms.C + terms.G + terms.F;
  // Analytically zero; what remains is rounding, and the toe must receive no torque at all.
  out.tau[0] = 0.0;
  return out;
}

}  // namespace biped

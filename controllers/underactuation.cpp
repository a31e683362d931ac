#include "controllers/underactuation.hpp"

#include <Eigen/Cholesky>

namespace biped {

std::string toString(StanceToe s) { return s == StanceToe::Passive ? "passive" : "actuated"; }

StanceToe stanceToeFromString(const std::string& text) {
  if (text == "passive") return StanceToe::Passive;
  if (text == "actuated") return StanceToe::Actuated;
  throw std::invalid_argument("stance_toe '" + text + "' is not valid; valid: passive, actuated");
}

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

double stanceToeCommand(const StanceToeGains& gains, const ControlInput& in) {
  const JointReference& r = in.reference;
  return r.qddot[0] + gains.kd * (r.qdot[0] - in.qdot[0]) + gains.kp * (r.q[0] - in.q[0]);
}

UnderactuatedTorque torqueWithStanceToe(const DynamicsTerms& terms, StanceToe contact, const StanceToeGains& gains,
                                        const ControlInput& in, const ActuatedVector& u_actuated) {
  const double u0 = stanceToeCommand(gains, in);
  if (contact == StanceToe::Passive) {
    UnderactuatedTorque out = torqueWithPassiveToe(terms, u_actuated);
    // Row 0 vanishes at eq. (37)'s U_0 and is linear in U_0 with slope M_00.
    out.toe_moment_required = terms.M(0, 0) * (u0 - out.U[0]);
    return out;
  }
  UnderactuatedTorque out;
  out.U[0] = u0;
  out.U.tail<kActuated>() = u_actuated;
  out.tau.noalias() = terms.M * out.U;
  out.tau += terms.C + terms.G + terms.F;
  out.toe_moment_required = out.tau[0];
  return out;
}

double stanceToeTorque(const DynamicsTerms& terms, StanceToe contact, const StanceToeGains& gains,
                       const ControlInput& in, const ActuatedVector& tau_actuated) {
  if (contact == StanceToe::Passive) return 0.0;
  // Rows 1..8 of M U + C + G + F = tau with U_0 = u_0 fixed give U_1..8; row 0 then gives tau_0.
  const double u0 = stanceToeCommand(gains, in);
  const Vector9 bias = terms.C + terms.G + terms.F;
  const Eigen::Matrix<double, kActuated, kActuated> M_aa = terms.M.bottomRightCorner<kActuated, kActuated>();
  const ActuatedVector rhs = tau_actuated - bias.tail<kActuated>() - terms.M.col(0).tail<kActuated>() * u0;
  const ActuatedVector U_a = M_aa.llt().solve(rhs);
  return terms.M(0, 0) * u0 + terms.M.row(0).tail<kActuated>().dot(U_a) + bias[0];
}

}  // namespace biped

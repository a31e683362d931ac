#include "controllers/underactuation.hpp"

#include "biped/model/fixed_size.hpp"

#include <Eigen/Cholesky>

namespace biped {

namespace {

// The products of eqs. (36)-(37) at the compile-time size of M (biped/model/fixed_size.hpp).
// Row 0 of M times the actuated part of U, and tau = M U + C + G + F.
double rowZeroTimesActuated(const MatrixN& m, const ActuatedVector& u_actuated) {
  return dispatchSize(static_cast<int>(m.rows()), [&](auto size) {
    constexpr int N = decltype(size)::value;
    const auto row = fixedView<N>(m).row(0);
    if constexpr (N == Eigen::Dynamic) {
      return row.tail(m.rows() - 1).dot(u_actuated);
    } else {
      const Eigen::Map<const VecT<N - 1>> u(u_actuated.data());
      return row.template tail<N - 1>().dot(u);
    }
  });
}

VectorN jointTorque(const DynamicsTerms& terms, const VectorN& U) {
  return dispatchSize(static_cast<int>(terms.M.rows()), [&](auto size) {
    constexpr int N = decltype(size)::value;
    VecT<N> tau;
    tau.noalias() = fixedView<N>(terms.M) * fixedView<N>(U);
    tau += fixedView<N>(terms.C) + fixedView<N>(terms.G) + fixedView<N>(terms.F);
    return VectorN(tau);
  });
}

}  // namespace

UnderactuatedTorque torqueWithPassiveToe(const DynamicsTerms& terms, const ActuatedVector& u_actuated) {
  const int n = static_cast<int>(terms.M.rows());
  const int na = n - 1;
  UnderactuatedTorque out;
  out.U.resize(n);
  out.U.tail(na) = u_actuated;
  // Eq. (37): row 0 of M U + C + G + F is zero. M(0,0) > 0 because M is positive definite.
  const double row0_without_u0 = rowZeroTimesActuated(terms.M, u_actuated) + terms.C[0] + terms.G[0] + terms.F[0];
  out.U[0] = -row0_without_u0 / terms.M(0, 0);
  out.tau = jointTorque(terms, out.U);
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
  const int n = static_cast<int>(terms.M.rows());
  UnderactuatedTorque out;
  out.U.resize(n);
  out.U[0] = u0;
  out.U.tail(n - 1) = u_actuated;
  out.tau = jointTorque(terms, out.U);
  out.toe_moment_required = out.tau[0];
  return out;
}

double stanceToeTorque(const DynamicsTerms& terms, StanceToe contact, const StanceToeGains& gains,
                       const ControlInput& in, const ActuatedVector& tau_actuated) {
  if (contact == StanceToe::Passive) return 0.0;
  // Rows 1..8 of M U + C + G + F = tau with U_0 = u_0 fixed give U_1..8; row 0 then gives tau_0.
  const double u0 = stanceToeCommand(gains, in);
  const int na = static_cast<int>(terms.M.rows()) - 1;
  const VectorN bias = terms.C + terms.G + terms.F;
  const MatrixN M_aa = terms.M.bottomRightCorner(na, na);
  const ActuatedVector rhs = tau_actuated - bias.tail(na) - terms.M.col(0).tail(na) * u0;
  const ActuatedVector U_a = M_aa.llt().solve(rhs);
  return terms.M(0, 0) * u0 + terms.M.row(0).tail(na).dot(U_a) + bias[0];
}

}  // namespace biped

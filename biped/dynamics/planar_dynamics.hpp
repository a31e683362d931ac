// Closed-form Lagrangian dynamics of the planar chain, for any link masses.
//
// The biped's links are rigid bodies whose centres of mass are constant combinations of the
// unit vectors u(phi_k) (chain_geometry.hpp). In absolute angles the kinetic energy is
//   T = 1/2 sum_jk K_jk cos(phi_j - phi_k) phidot_j phidot_k + 1/2 sum_j I_j phidot_j^2,
// with K = Ccom^T diag(m) Ccom, so
//   M_phi = K o cos(phi_j - phi_k) + diag(I),
//   C_phi_j = sum_k K_jk sin(phi_j - phi_k) phidot_k^2,
//   G_phi_j = g cos(phi_j) sum_i m_i Ccom_ij,
// and, phi being affine in q, M = A^T M_phi A, C = A^T C_phi, G = A^T G_phi.
//
// Why a closed form beside Simbody: the actual plant needs M, C, G for masses that change with
// time, and Simbody's mass properties are fixed at topology time. Evaluating them here costs
// about a microsecond (docs/performance.md) against tens for Simbody's calcM and station
// Jacobians. Both are checked against the same independent SymPy derivation
// (tests/symbolic/derive_dynamics.py), and against each other.
#pragma once

#include "biped/model/chain_geometry.hpp"
#include "biped/model/types.hpp"

namespace biped {

// M(q) qdd + C(q, qdot) + G(q) + F(qdot) = tau
struct DynamicsTerms {
  Matrix9 M = Matrix9::Zero();
  Vector9 C = Vector9::Zero();
  Vector9 G = Vector9::Zero();
  Vector9 F = Vector9::Zero();
};

// What of the closed form depends on the masses alone: K = Ccom^T diag(m) Ccom and the gravity
// weights h = Ccom^T m. Constant for the nominal model, and shared by every evaluation at one
// instant of the actual one, so it is computed once and passed in.
struct MassDistribution {
  Matrix9 K = Matrix9::Zero();
  Vector9 h = Vector9::Zero();
};
MassDistribution massDistribution(const ChainModel& chain, const Vector9& masses_kg);

// Fills M, C and G (not F) of the chain with the given mass distribution.
void computeChainDynamics(const ChainModel& chain, const MassDistribution& masses, double gravity_mps2,
                          const Vector9& q, const Vector9& qdot, DynamicsTerms& out);
// The same with the masses (chain order, kg).
void computeChainDynamics(const ChainModel& chain, const Vector9& masses_kg, double gravity_mps2,
                          const Vector9& q, const Vector9& qdot, DynamicsTerms& out);

// (dM/dt) qdot when only the link masses change, at the rates mass_rates_kgps (chain order,
// kg/s): M is linear in the masses with the inertias fixed, so dM/dt is M's mass part with the
// rates in place of the masses, A^T (K(mdot) o cos(phi_j - phi_k)) A. Links with a zero rate
// cost nothing; all zero gives exactly zero.
Vector9 chainMassRateTerm(const ChainModel& chain, const Vector9& mass_rates_kgps, const Vector9& q, const Vector9& qdot);

double chainKineticEnergy(const ChainModel& chain, const Vector9& masses_kg, const Vector9& q, const Vector9& qdot);
double chainPotentialEnergy(const ChainModel& chain, const Vector9& masses_kg, double gravity_mps2, const Vector9& q);

}  // namespace biped

// Closed-form Lagrangian dynamics of a planar tree of rigid links, for any link masses.
//
// Every centre of mass is a constant combination of the unit vectors u(phi_k) = (cos, sin) and
// v(phi_k) = (-sin, cos) of its link and the link's ancestors (biped/model/chain_geometry.hpp):
// com_i = sum_k R(phi_k) r_ik with r_ik = (along_ik, across_ik). In absolute angles the kinetic
// energy is T = 1/2 phidot^T M_phi phidot with
//   M_phi(j, k) = K_jk cos(phi_j - phi_k) + S_jk sin(phi_j - phi_k) + diag(I),
//   K = sum_i m_i r_ij . r_ik,   S = sum_i m_i r_ij x r_ik   (S = 0 when every point lies on
//   its link's axis, as for the nine-link robot and RABBIT), so that
//   C_phi_j = sum_k (K_jk sin(phi_j - phi_k) - S_jk cos(phi_j - phi_k)) phidot_k^2,
//   G_phi_j = g (h_j cos(phi_j) - h~_j sin(phi_j)),  h = sum_i m_i along_i, h~ = sum_i m_i across_i,
// and, phi being affine in q, M = A^T M_phi A + diag(a), C = A^T C_phi, G = A^T G_phi, with a the
// joints' reflected rotor inertias (chain.armature_kgm2, constant: no C or G of their own).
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
  MatrixN M;
  VectorN C;
  VectorN G;
  VectorN F;
  explicit DynamicsTerms(int n = 0) : M(MatrixN::Zero(n, n)), C(VectorN::Zero(n)), G(VectorN::Zero(n)), F(VectorN::Zero(n)) {}
};

// What of the closed form depends on the masses alone: K, S and the gravity weights h, h~.
// Constant for the nominal model, and shared by every evaluation at one instant of the actual
// one, so it is computed once and passed in.
struct MassDistribution {
  MatrixN K;
  MatrixN S;        // empty unless chain.has_across
  VectorN h;
  VectorN h_across;  // empty unless chain.has_across
};
MassDistribution massDistribution(const ChainModel& chain, const VectorN& masses_kg);

// Fills M, C and G (not F) of the chain with the given mass distribution.
void computeChainDynamics(const ChainModel& chain, const MassDistribution& masses, double gravity_mps2,
                          const VectorN& q, const VectorN& qdot, DynamicsTerms& out);
// The ground's force on the stance contact (N, world x forward, y up): the rate of the total
// linear momentum plus the weight, F = m a_com + m g y^, at the configuration of `trig` moving at
// qdot and accelerating at qdd (the distribution's centre-of-mass part h, h~; masses constant over
// the instant). The same bits as generic::contactForce.
Point2 chainContactForce(const ChainModel& chain, const MassDistribution& masses, double total_mass_kg,
                         double gravity_mps2, const AngleTrig& trig, const VectorN& qdot, const VectorN& qdd);

// The same at the configuration whose absolute angles' trigonometry is `trig` (the same bits).
void computeChainDynamics(const ChainModel& chain, const MassDistribution& masses, double gravity_mps2,
                          const AngleTrig& trig, const VectorN& qdot, DynamicsTerms& out);
// The same with the masses (tree order, kg).
void computeChainDynamics(const ChainModel& chain, const VectorN& masses_kg, double gravity_mps2,
                          const VectorN& q, const VectorN& qdot, DynamicsTerms& out);

// (dM/dt) qdot when only the link masses change, at the rates mass_rates_kgps (tree order,
// kg/s): M is linear in the masses with the inertias fixed, so dM/dt is M's mass part with the
// rates in place of the masses. Links with a zero rate cost nothing; all zero gives exactly zero.
VectorN chainMassRateTerm(const ChainModel& chain, const VectorN& mass_rates_kgps, const VectorN& q, const VectorN& qdot);

double chainKineticEnergy(const ChainModel& chain, const VectorN& masses_kg, const VectorN& q, const VectorN& qdot);
double chainPotentialEnergy(const ChainModel& chain, const VectorN& masses_kg, double gravity_mps2, const VectorN& q);

}  // namespace biped

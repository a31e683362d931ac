#include "biped/dynamics/planar_dynamics.hpp"

#include <cmath>

namespace biped {

// The products below are 9x9: Eigen's blocked GEMM/GEMV kernels (its default above
// 20 = rows + cols + depth) cost more than the arithmetic, so every product is a lazyProduct
// (coefficient-wise, inlined, docs/performance.md) into an evaluated temporary, and those with
// the angle map A use its structure (chain_geometry.hpp).

namespace {

// cos and sin of the absolute angles phi = A q + b.
void absoluteAngleTrig(const Vector9& q, Vector9& cs, Vector9& sn) {
  const Vector9 phi = absoluteAngles(q);
  for (int k = 0; k < kDof; ++k) {
    cs[k] = std::cos(phi[k]);
    sn[k] = std::sin(phi[k]);
  }
}

// M in absolute angles: K o cos(phi_j - phi_k) + diag(I), with cos(phi_j - phi_k) = c_j c_k + s_j s_k.
void massMatrixAbsolute(const ChainModel& chain, const Matrix9& K, const Vector9& cs, const Vector9& sn, Matrix9& m_phi) {
  m_phi = K.cwiseProduct(cs.lazyProduct(cs.transpose()) + sn.lazyProduct(sn.transpose()));
  m_phi.diagonal() += chain.inertia_kgm2;
}

}  // namespace

MassDistribution massDistribution(const ChainModel& chain, const Vector9& masses_kg) {
  MassDistribution md;
  const Matrix9 weighted = masses_kg.asDiagonal() * chain.com_coeff;
  md.K = chain.com_coeff.transpose().lazyProduct(weighted);
  md.h = chain.com_coeff.transpose().lazyProduct(masses_kg);
  return md;
}

void computeChainDynamics(const ChainModel& chain, const MassDistribution& masses, double gravity_mps2,
                          const Vector9& q, const Vector9& qdot, DynamicsTerms& out) {
  Vector9 cs, sn;
  absoluteAngleTrig(q, cs, sn);
  const Vector9 w = angleMapTimes(qdot);
  Matrix9 m_phi;
  massMatrixAbsolute(chain, masses.K, cs, sn, m_phi);
  angleMapCongruence(m_phi, out.M);
  // C_phi_j = sum_k K_jk sin(phi_j - phi_k) w_k^2, sin(phi_j - phi_k) = s_j c_k - c_j s_k.
  const Vector9 w2 = w.cwiseProduct(w);
  const Vector9 kc = masses.K.lazyProduct(cs.cwiseProduct(w2));
  const Vector9 ks = masses.K.lazyProduct(sn.cwiseProduct(w2));
  const Vector9 c_phi = sn.cwiseProduct(kc) - cs.cwiseProduct(ks);
  out.C = angleMapTransposeTimes(c_phi);
  const Vector9 g_phi = gravity_mps2 * masses.h.cwiseProduct(cs);
  out.G = angleMapTransposeTimes(g_phi);
}

void computeChainDynamics(const ChainModel& chain, const Vector9& masses_kg, double gravity_mps2,
                          const Vector9& q, const Vector9& qdot, DynamicsTerms& out) {
  computeChainDynamics(chain, massDistribution(chain, masses_kg), gravity_mps2, q, qdot, out);
}

Vector9 chainMassRateTerm(const ChainModel& chain, const Vector9& mass_rates_kgps, const Vector9& q, const Vector9& qdot) {
  if ((mass_rates_kgps.array() == 0.0).all()) return Vector9::Zero();
  Vector9 cs, sn;
  absoluteAngleTrig(q, cs, sn);
  const Vector9 w = angleMapTimes(qdot);
  const Vector9 cw = cs.cwiseProduct(w), sw = sn.cwiseProduct(w);
  // K(mdot) = sum_p mdot_p c_p c_p^T (c_p: row p of Ccom), and
  // (K o cos(phi_j - phi_k)) w = cs o K (cs o w) + sn o K (sn o w), one link at a time.
  Vector9 v_phi = Vector9::Zero();
  for (int p = 0; p < kLinks; ++p) {
    const double rate = mass_rates_kgps[p];
    if (rate == 0.0) continue;
    const Vector9 c = chain.com_coeff.row(p).transpose();
    v_phi += (rate * c.dot(cw)) * c.cwiseProduct(cs) + (rate * c.dot(sw)) * c.cwiseProduct(sn);
  }
  return angleMapTransposeTimes(v_phi);
}

double chainKineticEnergy(const ChainModel& chain, const Vector9& masses_kg, const Vector9& q, const Vector9& qdot) {
  Vector9 cs, sn;
  absoluteAngleTrig(q, cs, sn);
  const Vector9 w = angleMap() * qdot;
  Matrix9 m_phi;
  massMatrixAbsolute(chain, massDistribution(chain, masses_kg).K, cs, sn, m_phi);
  return 0.5 * w.dot(m_phi * w);
}

double chainPotentialEnergy(const ChainModel& chain, const Vector9& masses_kg, double gravity_mps2, const Vector9& q) {
  const Vector9 sn = absoluteAngles(q).array().sin();
  return gravity_mps2 * masses_kg.dot(chain.com_coeff * sn);
}

}  // namespace biped

#include "biped/planar_dynamics.hpp"

namespace biped {

namespace {

// M in absolute angles; also returns cos/sin of phi for reuse.
void massMatrixAbsolute(const ChainModel& chain, const Vector9& masses_kg, const Vector9& phi, Matrix9& K,
                        Matrix9& m_phi, Vector9& cs, Vector9& sn) {
  cs = phi.array().cos();
  sn = phi.array().sin();
  K.noalias() = chain.com_coeff.transpose() * masses_kg.asDiagonal() * chain.com_coeff;
  // cos(phi_j - phi_k) = c_j c_k + s_j s_k
  m_phi = K.cwiseProduct(cs * cs.transpose() + sn * sn.transpose());
  m_phi.diagonal() += chain.inertia_kgm2;
}

}  // namespace

void computeChainDynamics(const ChainModel& chain, const Vector9& masses_kg, double gravity_mps2,
                          const Vector9& q, const Vector9& qdot, DynamicsTerms& out) {
  const Matrix9& a = angleMap();
  const Vector9 phi = a * q + angleOffset();
  const Vector9 w = a * qdot;
  Matrix9 K, m_phi;
  Vector9 cs, sn;
  massMatrixAbsolute(chain, masses_kg, phi, K, m_phi, cs, sn);
  out.M.noalias() = a.transpose() * m_phi * a;
  // sin(phi_j - phi_k) = s_j c_k - c_j s_k
  const Vector9 w2 = w.cwiseProduct(w);
  const Vector9 c_phi = sn.cwiseProduct(K * cs.cwiseProduct(w2)) - cs.cwiseProduct(K * sn.cwiseProduct(w2));
  out.C.noalias() = a.transpose() * c_phi;
  const Vector9 h = chain.com_coeff.transpose() * masses_kg;
  out.G.noalias() = a.transpose() * (gravity_mps2 * h.cwiseProduct(cs));
}

double chainKineticEnergy(const ChainModel& chain, const Vector9& masses_kg, const Vector9& q, const Vector9& qdot) {
  const Vector9 phi = absoluteAngles(q);
  const Vector9 w = angleMap() * qdot;
  Matrix9 K, m_phi;
  Vector9 cs, sn;
  massMatrixAbsolute(chain, masses_kg, phi, K, m_phi, cs, sn);
  return 0.5 * w.dot(m_phi * w);
}

double chainPotentialEnergy(const ChainModel& chain, const Vector9& masses_kg, double gravity_mps2, const Vector9& q) {
  const Vector9 sn = absoluteAngles(q).array().sin();
  return gravity_mps2 * masses_kg.dot(chain.com_coeff * sn);
}

}  // namespace biped

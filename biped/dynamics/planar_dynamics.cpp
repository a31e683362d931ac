#include "biped/dynamics/planar_dynamics.hpp"

#include "biped/model/angle_map_kernels.hpp"
#include "biped/model/fixed_size.hpp"

#include <cmath>

namespace biped {

// The products below are small (n <= kMaxDof): Eigen's blocked GEMM/GEMV kernels cost more than
// the arithmetic, so every product is a lazyProduct (coefficient-wise, inlined,
// docs/performance.md) into an evaluated temporary, and those with the angle map A use its tree
// structure (chain_geometry.hpp). The terms of points off their link's axis (S, h~) are computed
// only for a chain that has such points.

namespace {

// cos and sin of the absolute angles phi = A q + b.
void absoluteAngleTrig(const ChainModel& chain, const VectorN& q, VectorN& cs, VectorN& sn) {
  const VectorN phi = absoluteAngles(chain, q);
  cs.resize(chain.n);
  sn.resize(chain.n);
  for (int k = 0; k < chain.n; ++k) {
    cs[k] = std::cos(phi[k]);
    sn[k] = std::sin(phi[k]);
  }
}

// M in absolute angles without the link inertias: K o cos(phi_j - phi_k) + S o sin(phi_j - phi_k),
// with cos(phi_j - phi_k) = c_j c_k + s_j s_k and sin(phi_j - phi_k) = s_j c_k - c_j s_k.
void massMatrixAbsolute(const ChainModel& chain, const MassDistribution& md, const VectorN& cs, const VectorN& sn,
                        MatrixN& m_phi) {
  m_phi = md.K.cwiseProduct(cs.lazyProduct(cs.transpose()) + sn.lazyProduct(sn.transpose()));
  if (chain.has_across) m_phi += md.S.cwiseProduct(sn.lazyProduct(cs.transpose()) - cs.lazyProduct(sn.transpose()));
}

}  // namespace

// The evaluation at compile-time size N (fixed_size.hpp).
template <int N>
struct ChainKernel {
  using Vec = VecT<N>;
  using Mat = MatT<N>;

  static MassDistribution distribution(const ChainModel& chain, const VectorN& masses_kg) {
    const auto along = fixedView<N>(chain.com_along);
    const auto masses = fixedView<N>(masses_kg);
    MassDistribution md;
    const Mat weighted = masses.asDiagonal() * along;
    md.K = along.transpose().lazyProduct(weighted);
    md.h = Vec(along.transpose().lazyProduct(masses));
    if (chain.has_across) {
      const auto across = fixedView<N>(chain.com_across);
      const Mat weighted_across = masses.asDiagonal() * across;
      md.K += Mat(across.transpose().lazyProduct(weighted_across));
      md.S = Mat(along.transpose().lazyProduct(weighted_across) - across.transpose().lazyProduct(weighted));
      md.h_across = Vec(across.transpose().lazyProduct(masses));
    }  // else S and h~ stay empty: nothing reads them, and copies of an instant stay small
    return md;
  }

  static void dynamics(const ChainModel& chain, const MassDistribution& masses, double gravity_mps2, const VectorN& q,
                       const VectorN& qdot, DynamicsTerms& out) {
    Vec cs, sn;
    trig(chain, q, cs, sn);
    dynamics(chain, masses, gravity_mps2, cs, sn, qdot, out);
  }

  static void dynamics(const ChainModel& chain, const MassDistribution& masses, double gravity_mps2, const Vec& cs,
                       const Vec& sn, const VectorN& qdot, DynamicsTerms& out) {
    const Vec w = angle_map::times<N>(chain, qdot);
    const auto K = fixedView<N>(masses.K);
    Mat m_phi = K.cwiseProduct(cs.lazyProduct(cs.transpose()) + sn.lazyProduct(sn.transpose()));
    if (chain.has_across)
      m_phi += fixedView<N>(masses.S).cwiseProduct(sn.lazyProduct(cs.transpose()) - cs.lazyProduct(sn.transpose()));
    m_phi.diagonal() += fixedView<N>(chain.inertia_kgm2);
    angle_map::congruence<N>(chain, m_phi, out.M);
    // A rotor turns at its gear ratio times a joint rate qdot_i, not an absolute one: its
    // reflected inertia adds to M in q, after the congruence. Constant, so no C or G term.
    fixedView<N>(out.M).diagonal() += fixedView<N>(chain.armature_kgm2);
    // C_phi_j = sum_k (K_jk sin(phi_j - phi_k) - S_jk cos(phi_j - phi_k)) w_k^2.
    const Vec w2 = w.cwiseProduct(w);
    const Vec cw2 = cs.cwiseProduct(w2), sw2 = sn.cwiseProduct(w2);
    const Vec kc = K.lazyProduct(cw2);
    const Vec ks = K.lazyProduct(sw2);
    Vec c_phi = sn.cwiseProduct(kc) - cs.cwiseProduct(ks);
    Vec g_phi = gravity_mps2 * fixedView<N>(masses.h).cwiseProduct(cs);
    if (chain.has_across) {
      const auto S = fixedView<N>(masses.S);
      const Vec sc = S.lazyProduct(cw2);
      const Vec ss = S.lazyProduct(sw2);
      c_phi -= cs.cwiseProduct(sc) + sn.cwiseProduct(ss);
      g_phi -= gravity_mps2 * fixedView<N>(masses.h_across).cwiseProduct(sn);
    }
    out.C = angle_map::transposeTimes<N>(chain, c_phi);
    out.G = angle_map::transposeTimes<N>(chain, g_phi);
  }

  // In generic::pointAcceleration's order of operations, so that the force is the same to the bit.
  static Point2 contactForce(const ChainModel& chain, const MassDistribution& masses, double total_mass_kg,
                             double gravity_mps2, const AngleTrig& trig, const VectorN& qdot, const VectorN& qdd) {
    const Vec w = angle_map::times<N>(chain, qdot);
    const Vec wdot = angle_map::times<N>(chain, qdd);
    const auto cs = fixedView<N>(trig.cs), sn = fixedView<N>(trig.sn), h = fixedView<N>(masses.h);
    double fx = 0.0, fy = 0.0;
    const int n = angle_map::size<N>(chain);
    for (int k = 0; k < n; ++k) {
      double px = h[k] * cs[k], py = h[k] * sn[k];
      if (chain.has_across) {
        px -= masses.h_across[k] * sn[k];
        py += masses.h_across[k] * cs[k];
      }
      const double w2 = w[k] * w[k];
      fx += -py * wdot[k] - px * w2;
      fy += px * wdot[k] - py * w2;
    }
    return Point2(fx, fy + total_mass_kg * gravity_mps2);
  }

  static void trig(const ChainModel& chain, const VectorN& q, Vec& cs, Vec& sn) {
    const Vec phi = angle_map::times<N>(chain, q) + fixedView<N>(chain.angle_offset_rad);
    cs.resize(chain.n);
    sn.resize(chain.n);
    for (int k = 0; k < chain.n; ++k) {
      cs[k] = std::cos(phi[k]);
      sn[k] = std::sin(phi[k]);
    }
  }
};

MassDistribution massDistribution(const ChainModel& chain, const VectorN& masses_kg) {
  return dispatchSize(chain.n, [&](auto size) { return ChainKernel<decltype(size)::value>::distribution(chain, masses_kg); });
}

void computeChainDynamics(const ChainModel& chain, const MassDistribution& masses, double gravity_mps2,
                          const VectorN& q, const VectorN& qdot, DynamicsTerms& out) {
  dispatchSize(chain.n, [&](auto size) {
    ChainKernel<decltype(size)::value>::dynamics(chain, masses, gravity_mps2, q, qdot, out);
  });
}

Point2 chainContactForce(const ChainModel& chain, const MassDistribution& masses, double total_mass_kg,
                         double gravity_mps2, const AngleTrig& trig, const VectorN& qdot, const VectorN& qdd) {
  return dispatchSize(chain.n, [&](auto size) {
    return ChainKernel<decltype(size)::value>::contactForce(chain, masses, total_mass_kg, gravity_mps2, trig, qdot, qdd);
  });
}

void computeChainDynamics(const ChainModel& chain, const MassDistribution& masses, double gravity_mps2,
                          const AngleTrig& trig, const VectorN& qdot, DynamicsTerms& out) {
  dispatchSize(chain.n, [&](auto size) {
    constexpr int N = decltype(size)::value;
    ChainKernel<N>::dynamics(chain, masses, gravity_mps2, fixedView<N>(trig.cs), fixedView<N>(trig.sn), qdot, out);
  });
}

void computeChainDynamics(const ChainModel& chain, const VectorN& masses_kg, double gravity_mps2,
                          const VectorN& q, const VectorN& qdot, DynamicsTerms& out) {
  computeChainDynamics(chain, massDistribution(chain, masses_kg), gravity_mps2, q, qdot, out);
}

VectorN chainMassRateTerm(const ChainModel& chain, const VectorN& mass_rates_kgps, const VectorN& q, const VectorN& qdot) {
  if ((mass_rates_kgps.array() == 0.0).all()) return VectorN::Zero(chain.n);
  VectorN cs, sn;
  absoluteAngleTrig(chain, q, cs, sn);
  const VectorN w = angleMapTimes(chain, qdot);
  if (chain.has_across) {
    MatrixN m_phi;
    massMatrixAbsolute(chain, massDistribution(chain, mass_rates_kgps), cs, sn, m_phi);
    return angleMapTransposeTimes(chain, m_phi * w);
  }
  const VectorN cw = cs.cwiseProduct(w), sw = sn.cwiseProduct(w);
  // K(mdot) = sum_p mdot_p c_p c_p^T (c_p: row p of the centre-of-mass coefficients), and
  // (K o cos(phi_j - phi_k)) w = cs o K (cs o w) + sn o K (sn o w), one link at a time.
  VectorN v_phi = VectorN::Zero(chain.n);
  for (int p = 0; p < chain.n; ++p) {
    const double rate = mass_rates_kgps[p];
    if (rate == 0.0) continue;
    const VectorN c = chain.com_along.row(p).transpose();
    v_phi += (rate * c.dot(cw)) * c.cwiseProduct(cs) + (rate * c.dot(sw)) * c.cwiseProduct(sn);
  }
  return angleMapTransposeTimes(chain, v_phi);
}

double chainKineticEnergy(const ChainModel& chain, const VectorN& masses_kg, const VectorN& q, const VectorN& qdot) {
  VectorN cs, sn;
  absoluteAngleTrig(chain, q, cs, sn);
  const VectorN w = angleMapTimes(chain, qdot);
  MatrixN m_phi;
  massMatrixAbsolute(chain, massDistribution(chain, masses_kg), cs, sn, m_phi);
  m_phi.diagonal() += chain.inertia_kgm2;
  // Energies are for checks and reports: no fixed-size kernel. The rotors: 1/2 a_i qdot_i^2.
  return 0.5 * w.dot(m_phi * w) + 0.5 * qdot.dot(chain.armature_kgm2.cwiseProduct(qdot));
}

double chainPotentialEnergy(const ChainModel& chain, const VectorN& masses_kg, double gravity_mps2, const VectorN& q) {
  const VectorN phi = absoluteAngles(chain, q);
  const VectorN sn = phi.array().sin();
  double y = masses_kg.dot(chain.com_along * sn);
  if (chain.has_across) y += masses_kg.dot(chain.com_across * VectorN(phi.array().cos()));
  return gravity_mps2 * y;
}

}  // namespace biped

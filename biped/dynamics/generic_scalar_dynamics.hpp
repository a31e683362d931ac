// The closed form of planar_dynamics.hpp, the points of chain_geometry.hpp, the stance contact's
// reaction force and the touchdown impact of impact_map.hpp, for any scalar type: double, or a
// forward-mode automatic-differentiation scalar (Eigen's AutoDiffScalar), so that the gait
// optimizer (gaits/gait_optimizer.hpp) gets exact first derivatives of everything it constrains
// through the same formulas it evaluates.
//
// Why a second form beside the fixed-size kernels: those are unrolled for double at the shipped
// robots' sizes and pinned to the last bit by the baseline test; templating them on the scalar
// would put an AD type through the per-step path. These loops are plain and runtime-sized; the
// tests check them against the fixed-size kernels, touchdownImpact and Simbody (to rounding).
//
// All in absolute angles phi = A q + b (A from the tree, chain.angle_map): with u(phi) =
// (cos, sin) and v(phi) = (-sin, cos), a point with coefficient rows (along, across) is
// p = sum_k along_k u(phi_k) + across_k v(phi_k), and the mass-weighted centre of mass is the
// point with rows (h, h~) of the mass distribution.
#pragma once

#include "biped/dynamics/planar_dynamics.hpp"
#include "biped/model/chain_geometry.hpp"

#include <cmath>

namespace biped::generic {

template <class S>
using Vec = Eigen::Matrix<S, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxDof + 2, 1>;
template <class S>
using Mat = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxDof + 2, kMaxDof + 2>;
template <class S>
using Vec2 = Eigen::Matrix<S, 2, 1>;

// The value of a scalar, for decisions (pivoting, wrapping) that must not carry derivatives.
inline double valueOf(double x) { return x; }
template <class S>
double valueOf(const S& x) {
  return x.value();
}

// cos and sin of the absolute angles, and A x for velocities and accelerations.
template <class S>
struct Trig {
  Vec<S> c, s;
};

template <class S, class V>
Vec<S> angleMapApply(const ChainModel& chain, const V& x) {
  Vec<S> y(chain.n);
  for (int i = 0; i < chain.n; ++i) {
    y[i] = S(0.0);
    for (int j = 0; j <= i; ++j)
      if (chain.angle_map(i, j) != 0.0) y[i] += chain.angle_map(i, j) * x[j];
  }
  return y;
}

template <class S, class V>
Trig<S> trig(const ChainModel& chain, const V& q) {
  const Vec<S> phi = angleMapApply<S>(chain, q);
  Trig<S> t;
  t.c.resize(chain.n);
  t.s.resize(chain.n);
  using std::cos;
  using std::sin;
  for (int k = 0; k < chain.n; ++k) {
    const S angle = phi[k] + chain.angle_offset_rad[k];
    t.c[k] = cos(angle);
    t.s[k] = sin(angle);
  }
  return t;
}

// A^T v.
template <class S>
Vec<S> angleMapTransposeApply(const ChainModel& chain, const Vec<S>& v) {
  Vec<S> y(chain.n);
  for (int j = 0; j < chain.n; ++j) {
    y[j] = S(0.0);
    for (int i = j; i < chain.n; ++i)
      if (chain.angle_map(i, j) != 0.0) y[j] += chain.angle_map(i, j) * v[i];
  }
  return y;
}

// A point from its coefficient rows, and its Jacobian in q (2 x n).
template <class S, class Row>
Vec2<S> point(const Trig<S>& t, const Row& along, const Row& across) {
  Vec2<S> p(S(0.0), S(0.0));
  for (int k = 0; k < t.c.size(); ++k) {
    p[0] += along[k] * t.c[k] - across[k] * t.s[k];
    p[1] += along[k] * t.s[k] + across[k] * t.c[k];
  }
  return p;
}

template <class S, class Row>
Mat<S> pointJacobian(const ChainModel& chain, const Trig<S>& t, const Row& along, const Row& across) {
  const int n = chain.n;
  Mat<S> j_phi(2, n), j(2, n);
  for (int k = 0; k < n; ++k) {
    j_phi(0, k) = -along[k] * t.s[k] - across[k] * t.c[k];
    j_phi(1, k) = along[k] * t.c[k] - across[k] * t.s[k];
  }
  for (int r = 0; r < 2; ++r)
    for (int col = 0; col < n; ++col) {
      j(r, col) = S(0.0);
      for (int k = col; k < n; ++k)
        if (chain.angle_map(k, col) != 0.0) j(r, col) += chain.angle_map(k, col) * j_phi(r, k);
    }
  return j;
}

// The acceleration of a point given phidot and phiddot: sum_k J_phi_k phiddot_k - p_k phidot_k^2
// (p_k: link k's part of the point).
template <class S, class Row>
Vec2<S> pointAcceleration(const Trig<S>& t, const Row& along, const Row& across, const Vec<S>& w, const Vec<S>& wdot) {
  Vec2<S> a(S(0.0), S(0.0));
  for (int k = 0; k < t.c.size(); ++k) {
    const S px = along[k] * t.c[k] - across[k] * t.s[k];
    const S py = along[k] * t.s[k] + across[k] * t.c[k];
    const S w2 = w[k] * w[k];
    a[0] += -py * wdot[k] - px * w2;
    a[1] += px * wdot[k] - py * w2;
  }
  return a;
}

// M, the velocity term C(q, qdot) and G of the closed form (planar_dynamics.hpp) for the mass
// distribution `md`.
template <class S>
struct Terms {
  Mat<S> M;
  Vec<S> C, G;
};

template <class S, class V>
Terms<S> dynamicsTerms(const ChainModel& chain, const MassDistribution& md, double gravity_mps2, const Trig<S>& t,
                       const V& qdot) {
  const int n = chain.n;
  Mat<S> m_phi(n, n);
  for (int j = 0; j < n; ++j)
    for (int k = 0; k < n; ++k) {
      const S cos_jk = t.c[j] * t.c[k] + t.s[j] * t.s[k];
      S entry = md.K(j, k) * cos_jk;
      if (chain.has_across) entry += md.S(j, k) * (t.s[j] * t.c[k] - t.c[j] * t.s[k]);
      m_phi(j, k) = entry;
    }
  for (int k = 0; k < n; ++k) m_phi(k, k) += chain.inertia_kgm2[k];
  const Vec<S> w = angleMapApply<S>(chain, qdot);
  Vec<S> c_phi(n), g_phi(n);
  for (int j = 0; j < n; ++j) {
    c_phi[j] = S(0.0);
    for (int k = 0; k < n; ++k) {
      const S sin_jk = t.s[j] * t.c[k] - t.c[j] * t.s[k];
      S coefficient = md.K(j, k) * sin_jk;
      if (chain.has_across) coefficient -= md.S(j, k) * (t.c[j] * t.c[k] + t.s[j] * t.s[k]);
      c_phi[j] += coefficient * w[k] * w[k];
    }
    g_phi[j] = gravity_mps2 * md.h[j] * t.c[j];
    if (chain.has_across) g_phi[j] -= gravity_mps2 * md.h_across[j] * t.s[j];
  }
  Terms<S> out;
  out.M.resize(n, n);
  // A^T M_phi A, column by column.
  Mat<S> m_a(n, n);
  for (int col = 0; col < n; ++col) {
    Vec<S> unit = Vec<S>::Zero(n);
    for (int i = 0; i < n; ++i) unit[i] = S(chain.angle_map(i, col));
    m_a.col(col) = angleMapTransposeApply<S>(chain, Vec<S>(m_phi * unit));
  }
  out.M = m_a;
  for (int k = 0; k < n; ++k) out.M(k, k) += chain.armature_kgm2[k];  // the rotors, in q (planar_dynamics.cpp)
  out.C = angleMapTransposeApply<S>(chain, c_phi);
  out.G = angleMapTransposeApply<S>(chain, g_phi);
  return out;
}

// The ground's force on the stance contact (N, world x forward, y up): the rate of the total
// linear momentum plus the weight, F = m a_com + m g y^ (the distribution's h, h~ are the
// mass-weighted centre of mass; masses constant over the instant).
template <class S, class V>
Vec2<S> contactForce(const ChainModel& chain, const MassDistribution& md, double total_mass_kg, double gravity_mps2,
                     const Trig<S>& t, const V& qdot, const V& qddot) {
  const Vec<S> w = angleMapApply<S>(chain, qdot);
  const Vec<S> wdot = angleMapApply<S>(chain, qddot);
  RowN h_across = chain.has_across ? RowN(md.h_across.transpose()) : RowN::Zero(chain.n);
  Vec2<S> f = pointAcceleration<S>(t, RowN(md.h.transpose()), h_across, w, wdot);
  f[1] += total_mass_kg * gravity_mps2;
  return f;
}

// The stance exchange of biped::exchangeStance for any scalar: rows 1.. of P with their offsets;
// row 0 reads the new pivot link's direction, wrapped to (-pi, pi] on its value (the wrap is a
// constant shift, so it carries no derivative).
template <class S>
Vec<S> exchangeConfiguration(const ChainModel& chain, const Vec<S>& q) {
  const int n = chain.n;
  Vec<S> out(n);
  for (int p = 0; p < n; ++p) {
    S sum = S(0.0);
    for (int k = 0; k < n; ++k)
      if (chain.exchange_map(p, k) != 0.0) sum += chain.exchange_map(p, k) * q[k];
    out[p] = sum + chain.exchange_offset_rad[p];
  }
  const S unwrapped = chain.angle_sign[0] * (out[0] + chain.exchange_turn_rad - chain.joint_offset_rad[0]);
  const double value = valueOf(unwrapped);
  out[0] = unwrapped + (wrapAngle(value) - value);
  return out;
}

template <class S>
Vec<S> exchangeVelocity(const ChainModel& chain, const Vec<S>& qdot) {
  const int n = chain.n;
  Vec<S> out(n);
  for (int p = 0; p < n; ++p) {
    S sum = S(0.0);
    for (int k = 0; k < n; ++k)
      if (chain.exchange_map(p, k) != 0.0) sum += chain.exchange_map(p, k) * qdot[k];
    out[p] = p == 0 ? chain.angle_sign[0] * sum : sum;
  }
  return out;
}

// Solves A X = B in place (B becomes X) by Gaussian elimination with partial pivoting on the
// values; small dense systems only.
template <class S>
void solveInPlace(Mat<S>& a, Mat<S>& b) {
  const int n = static_cast<int>(a.rows());
  for (int col = 0; col < n; ++col) {
    int pivot = col;
    for (int r = col + 1; r < n; ++r)
      if (std::abs(valueOf(a(r, col))) > std::abs(valueOf(a(pivot, col)))) pivot = r;
    if (pivot != col) {
      a.row(col).swap(a.row(pivot));
      b.row(col).swap(b.row(pivot));
    }
    for (int r = col + 1; r < n; ++r) {
      const S factor = a(r, col) / a(col, col);
      for (int k = col; k < n; ++k) a(r, k) -= factor * a(col, k);
      for (int k = 0; k < b.cols(); ++k) b(r, k) -= factor * b(col, k);
    }
  }
  for (int r = n - 1; r >= 0; --r)
    for (int k = 0; k < b.cols(); ++k) {
      S sum = b(r, k);
      for (int j = r + 1; j < n; ++j) sum -= a(r, j) * b(j, k);
      b(r, k) = sum / a(r, r);
    }
}

// The touchdown impact of impact_map.hpp (rigid, the new contact sticks, no impulse at the old
// one) in the extended coordinates (old pivot velocity, qdot).
template <class S>
struct Impact {
  Vec<S> qdot_plus;   // old labels
  Vec2<S> base_velocity;  // of the old pivot after the impact, m/s
  Vec2<S> impulse;        // on the new contact, N s
};

template <class S, class V>
Impact<S> touchdown(const ChainModel& chain, const MassDistribution& md, double total_mass_kg, const Trig<S>& t,
                    const V& qdot_minus) {
  const int n = chain.n, ne = n + 2;
  const Terms<S> terms = dynamicsTerms<S>(chain, md, 0.0, t, Vec<S>::Zero(n));
  RowN h_across = chain.has_across ? RowN(md.h_across.transpose()) : RowN::Zero(n);
  const Mat<S> w_com = pointJacobian<S>(chain, t, RowN(md.h.transpose()), h_across);  // d(m p_com)/dq
  const Mat<S> j_swing = pointJacobian<S>(chain, t, chain.swing_contact.along, chain.swing_contact.across);
  Mat<S> me = Mat<S>::Zero(ne, ne);
  me(0, 0) = me(1, 1) = S(total_mass_kg);
  me.block(0, 2, 2, n) = w_com;
  me.block(2, 0, n, 2) = w_com.transpose();
  me.block(2, 2, n, n) = terms.M;
  // Me x+ = Me x- + E^T lambda, E x+ = 0: lambda = -(E Me^-1 E^T)^-1 E x-.
  Mat<S> e(2, ne);
  e.setZero();
  e(0, 0) = e(1, 1) = S(1.0);
  e.block(0, 2, 2, n) = j_swing;
  Mat<S> me_inv_et = e.transpose();
  Mat<S> me_copy = me;
  solveInPlace<S>(me_copy, me_inv_et);
  Mat<S> schur = e * me_inv_et;
  Vec<S> x_minus = Vec<S>::Zero(ne);
  for (int i = 0; i < n; ++i) x_minus[2 + i] = qdot_minus[i];
  Mat<S> rhs = -(e * x_minus);
  solveInPlace<S>(schur, rhs);
  const Vec<S> x_plus = x_minus + me_inv_et * rhs.col(0);
  Impact<S> out;
  out.qdot_plus = x_plus.tail(n);
  out.base_velocity = x_plus.head(2);
  out.impulse = rhs.col(0).head(2);
  return out;
}

}  // namespace biped::generic

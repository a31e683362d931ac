#include "biped/dynamics/impact_map.hpp"

#include "biped/model/fixed_size.hpp"

#include <Eigen/LU>

namespace biped {

namespace {

// The impact at compile-time size N (biped/model/fixed_size.hpp): base x, y velocity + joints
// (E = N + 2), and the two impulse components (E + 2).
template <int N>
ImpactResult impactKernel(const ChainModel& chain, const VectorN& masses_kg, const VectorN& q,
                          const VectorN& qdot_minus) {
  constexpr int E = N == Eigen::Dynamic ? Eigen::Dynamic : N + 2;
  constexpr int K = N == Eigen::Dynamic ? Eigen::Dynamic : N + 4;
  constexpr int kMaxE = kMaxOf<N> + 2;
  using Extended = Eigen::Matrix<double, E, E, Eigen::ColMajor, kMaxE, kMaxE>;
  using Kkt = Eigen::Matrix<double, K, K, Eigen::ColMajor, kMaxE + 2, kMaxE + 2>;
  using KktVector = Eigen::Matrix<double, K, 1, Eigen::ColMajor, kMaxE + 2, 1>;
  using ExtendedVector = Eigen::Matrix<double, E, 1, Eigen::ColMajor, kMaxE, 1>;
  using Jacobian = Eigen::Matrix<double, 2, N, Eigen::ColMajor, 2, kMaxOf<N>>;
  const int n = chain.n;
  const int extended = n + 2;
  // Extended mass matrix from the centres of mass: T = 1/2 sum m |vb + J_i qdot|^2 + 1/2 I w^2
  // (+ the rotors, below).
  Extended me = Extended::Zero(extended, extended);
  const auto a = fixedView<N>(chain.angle_map);
  for (int i = 0; i < n; ++i) {
    const Jacobian j = pointJacobian(chain, chain.com(i), q);
    const double m = masses_kg[i];
    me.template topLeftCorner<2, 2>() += m * Eigen::Matrix2d::Identity();
    me.template block<2, N>(0, 2, 2, n) += m * j;
    me.template bottomRightCorner<N, N>(n, n) +=
        m * j.transpose() * j + chain.inertia_kgm2[i] * a.row(i).transpose() * a.row(i);
  }
  me.template block<N, 2>(2, 0, n, 2) = me.template block<2, N>(0, 2, 2, n).transpose();
  // The rotors: + 1/2 a_i qdot_i^2, on the joint coordinates only (a rotor turns with its joint,
  // not with the base), so the base rows and the momentum about the contact keep their form.
  me.template bottomRightCorner<N, N>(n, n).diagonal() += fixedView<N>(chain.armature_kgm2);

  Eigen::Matrix<double, 2, E, Eigen::ColMajor, 2, kMaxE> e(2, extended);
  e.template leftCols<2>().setIdentity();
  e.template rightCols<N>(n) = pointJacobian(chain, chain.swing_contact, q);

  // [Me -E^T; E 0] [x+; Lambda] = [Me x-; 0]
  Kkt kkt = Kkt::Zero(extended + 2, extended + 2);
  kkt.template topLeftCorner<E, E>(extended, extended) = me;
  kkt.template block<E, 2>(0, extended, extended, 2) = -e.transpose();
  kkt.template block<2, E>(extended, 0, 2, extended) = e;
  ExtendedVector x_minus(extended);
  x_minus << 0.0, 0.0, fixedView<N>(qdot_minus);
  KktVector rhs = KktVector::Zero(extended + 2);
  rhs.template head<E>(extended) = me * x_minus;
  const KktVector sol = kkt.partialPivLu().solve(rhs);

  ImpactResult r;
  r.base_velocity = sol.template head<2>();
  r.qdot_plus = sol.template segment<N>(2, n);
  r.impulse_Ns = sol.template tail<2>();
  return r;
}

}  // namespace

ImpactResult touchdownImpact(const ChainModel& chain, const VectorN& masses_kg, const VectorN& q,
                             const VectorN& qdot_minus) {
  return dispatchSize(chain.n, [&](auto size) {
    return impactKernel<decltype(size)::value>(chain, masses_kg, q, qdot_minus);
  });
}

double angularMomentumAbout(const ChainModel& chain, const VectorN& masses_kg, const VectorN& q, const VectorN& qdot,
                            const Point2& base_velocity, const Point2& about) {
  const Posture p = forwardKinematics(chain, q);
  const VectorN w = angleMapTimes(chain, qdot);
  double h = 0.0;
  for (int i = 0; i < chain.n; ++i) {
    const Point2 v = base_velocity + pointJacobian(chain, chain.com(i), q) * qdot;
    const Point2 r = p.com[i] - about;
    h += masses_kg[i] * (r.x() * v.y() - r.y() * v.x()) + chain.inertia_kgm2[i] * w[i];
  }
  return h;
}

}  // namespace biped

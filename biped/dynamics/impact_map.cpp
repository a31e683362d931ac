#include "biped/dynamics/impact_map.hpp"

#include <Eigen/LU>

namespace biped {

namespace {
constexpr int kExtended = kDof + 2;  // base x, y velocity + joints
using Jacobian = Eigen::Matrix<double, 2, kDof>;
}  // namespace

ImpactResult touchdownImpact(const ChainModel& chain, const Vector9& masses_kg, const Vector9& q,
                             const Vector9& qdot_minus) {
  // Extended mass matrix from the centres of mass: T = 1/2 sum m |vb + J_i qdot|^2 + 1/2 I w^2.
  Eigen::Matrix<double, kExtended, kExtended> me = Eigen::Matrix<double, kExtended, kExtended>::Zero();
  const Matrix9& a = angleMap();
  for (int i = 0; i < kLinks; ++i) {
    const Jacobian j = pointJacobian(chain.com_coeff.row(i), q);
    const double m = masses_kg[i];
    me.topLeftCorner<2, 2>() += m * Eigen::Matrix2d::Identity();
    me.block<2, kDof>(0, 2) += m * j;
    me.bottomRightCorner<kDof, kDof>() += m * j.transpose() * j + chain.inertia_kgm2[i] * a.row(i).transpose() * a.row(i);
  }
  me.block<kDof, 2>(2, 0) = me.block<2, kDof>(0, 2).transpose();

  Eigen::Matrix<double, 2, kExtended> e;
  e.leftCols<2>().setIdentity();
  e.rightCols<kDof>() = pointJacobian(chain.point_coeff.row(kSwingToeTip), q);

  // [Me -E^T; E 0] [x+; Lambda] = [Me x-; 0]
  Eigen::Matrix<double, kExtended + 2, kExtended + 2> kkt = Eigen::Matrix<double, kExtended + 2, kExtended + 2>::Zero();
  kkt.topLeftCorner<kExtended, kExtended>() = me;
  kkt.block<kExtended, 2>(0, kExtended) = -e.transpose();
  kkt.block<2, kExtended>(kExtended, 0) = e;
  Eigen::Matrix<double, kExtended, 1> x_minus;
  x_minus << 0.0, 0.0, qdot_minus;
  Eigen::Matrix<double, kExtended + 2, 1> rhs = Eigen::Matrix<double, kExtended + 2, 1>::Zero();
  rhs.head<kExtended>() = me * x_minus;
  const Eigen::Matrix<double, kExtended + 2, 1> sol = kkt.partialPivLu().solve(rhs);

  ImpactResult r;
  r.base_velocity = sol.head<2>();
  r.qdot_plus = sol.segment<kDof>(2);
  r.impulse_Ns = sol.tail<2>();
  return r;
}

double angularMomentumAbout(const ChainModel& chain, const Vector9& masses_kg, const Vector9& q, const Vector9& qdot,
                            const Point2& base_velocity, const Point2& about) {
  const Posture p = forwardKinematics(chain, q);
  const Vector9 w = angleMap() * qdot;
  double h = 0.0;
  for (int i = 0; i < kLinks; ++i) {
    const Point2 v = base_velocity + pointJacobian(chain.com_coeff.row(i), q) * qdot;
    const Point2 r = p.com[i] - about;
    h += masses_kg[i] * (r.x() * v.y() - r.y() * v.x()) + chain.inertia_kgm2[i] * w[i];
  }
  return h;
}

}  // namespace biped

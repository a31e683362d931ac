// The touchdown impact map: no-slip (the new contact stops), angular momentum about the new
// contact conserved, linear momentum changed by exactly the impulse, no jump for a toe that
// lands at rest.
#include "biped/dynamics/impact_map.hpp"
#include "fixtures.hpp"

#include <catch2/catch.hpp>

#include <Eigen/LU>

#include <random>

using namespace biped;

namespace {
Point2 linearMomentum(const ChainModel& c, const Vector9& m, const Vector9& q, const Vector9& qdot, const Point2& vb) {
  Point2 p = Point2::Zero();
  for (int i = 0; i < kLinks; ++i) p += m[i] * (vb + pointJacobian(c.com_coeff.row(i), q) * qdot);
  return p;
}
}  // namespace

TEST_CASE("impact map conserves angular momentum about the new contact and stops it") {
  const RobotDescription robot = loadRobotDescription(defaultRobotPath());
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(-1, 1);
  for (Stance stance : {Stance::Right, Stance::Left}) {
    const ChainModel chain = buildChainModel(robot, stance);
    for (int trial = 0; trial < 20; ++trial) {
      Vector9 q = test::paperInitialQ(), qdot, m = chain.mass_nominal_kg;
      for (int i = 0; i < kDof; ++i) {
        q[i] += 0.4 * u(rng);
        qdot[i] = 2 * u(rng);
        m[i] *= 1.0 + 0.5 * u(rng);  // any positive masses
      }
      const ImpactResult r = touchdownImpact(chain, m, q, qdot);
      const Point2 tip = forwardKinematics(chain, q).points[kSwingToeTip];
      const Point2 tip_velocity = r.base_velocity + pointJacobian(chain.point_coeff.row(kSwingToeTip), q) * r.qdot_plus;
      CHECK(tip_velocity.norm() < 1e-10);
      const double h_minus = angularMomentumAbout(chain, m, q, qdot, Point2::Zero(), tip);
      const double h_plus = angularMomentumAbout(chain, m, q, r.qdot_plus, r.base_velocity, tip);
      CHECK(h_plus == Approx(h_minus).epsilon(1e-10).margin(1e-10));
      const Point2 dp = linearMomentum(chain, m, q, r.qdot_plus, r.base_velocity) - linearMomentum(chain, m, q, qdot, Point2::Zero());
      CHECK((dp - r.impulse_Ns).norm() < 1e-9);
      CHECK(r.impulse_Ns.norm() > 1e-3);  // a moving toe is really stopped by an impulse
    }
  }
}

TEST_CASE("a toe that lands at rest gives no velocity jump") {
  const RobotDescription robot = loadRobotDescription(defaultRobotPath());
  const ChainModel chain = buildChainModel(robot, Stance::Right);
  Vector9 q = test::paperInitialQ();
  q[5] = 0.3;
  q[6] = -0.4;
  // A joint velocity in the null space of the tip Jacobian: the tip does not move.
  const Eigen::Matrix<double, 2, kDof> j = pointJacobian(chain.point_coeff.row(kSwingToeTip), q);
  const Eigen::FullPivLU<Eigen::Matrix<double, 2, kDof>> lu(j);
  const Vector9 qdot = lu.kernel().col(0).normalized() * 1.5;
  REQUIRE((j * qdot).norm() < 1e-12);
  const ImpactResult r = touchdownImpact(chain, chain.mass_nominal_kg, q, qdot);
  CHECK((r.qdot_plus - qdot).cwiseAbs().maxCoeff() < 1e-10);
  CHECK(r.base_velocity.norm() < 1e-10);
  CHECK(r.impulse_Ns.norm() < 1e-9);
}

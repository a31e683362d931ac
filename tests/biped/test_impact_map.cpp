// The touchdown impact map, for every shipped robot in both stances and for random planar trees:
// no-slip (the new contact stops), angular momentum about the new contact conserved (and the same
// once the stance is exchanged and the new tree is read from the new contact), linear momentum
// changed by exactly the impulse, no jump for a contact point that lands at rest.
#include "biped/dynamics/impact_map.hpp"
#include "robot_test_support.hpp"

#include <catch2/catch.hpp>

#include <Eigen/LU>

#include <random>

using namespace biped;

namespace {

Point2 linearMomentum(const ChainModel& c, const VectorN& m, const VectorN& q, const VectorN& qdot, const Point2& vb) {
  Point2 p = Point2::Zero();
  for (int i = 0; i < c.n; ++i) p += m[i] * (vb + pointJacobian(c, c.com(i), q) * qdot);
  return p;
}

struct ImpactCase {
  RobotDescription robot;
  std::vector<Stance> stances;
};

// The shipped robots in both stances; random trees (centres of mass and contacts off the link
// axes) in their reference stance.
std::vector<ImpactCase> impactCases(std::mt19937& rng) {
  std::vector<ImpactCase> out;
  for (const std::string& path : test::shippedRobotPaths())
    out.push_back({loadRobotDescription(path), {Stance::Right, Stance::Left}});
  for (int k = 0; k < 8; ++k)
    out.push_back({test::randomTree(rng, std::uniform_int_distribution<int>(2, 12)(rng)), {Stance::Right}});
  return out;
}

}  // namespace

TEST_CASE("impact map conserves angular momentum about the new contact and stops it") {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(-1, 1);
  double worst_momentum = 0;
  for (const ImpactCase& c : impactCases(rng)) {
    for (Stance stance : c.stances) {
      const ChainModel chain = buildChainModel(c.robot, stance);
      const int n = chain.n;
      for (int trial = 0; trial < 20; ++trial) {
        INFO(c.robot.name << " (" << n << " links), " << toString(stance) << " trial " << trial);
        const test::RobotState x = test::randomState(c.robot, rng, 0.4, 2.0);
        VectorN m = chain.mass_nominal_kg;
        for (int i = 0; i < n; ++i) m[i] *= 1.0 + 0.5 * u(rng);  // any positive masses
        const ImpactResult r = touchdownImpact(chain, m, x.q, x.qdot);
        REQUIRE(r.qdot_plus.size() == n);
        const Point2 tip = forwardKinematics(chain, x.q).swing_contact;
        const Point2 tip_velocity = r.base_velocity + pointJacobian(chain, chain.swing_contact, x.q) * r.qdot_plus;
        CHECK(tip_velocity.norm() < 1e-10);
        const double h_minus = angularMomentumAbout(chain, m, x.q, x.qdot, Point2::Zero(), tip);
        const double h_plus = angularMomentumAbout(chain, m, x.q, r.qdot_plus, r.base_velocity, tip);
        CHECK(h_plus == Approx(h_minus).epsilon(1e-10).margin(1e-10));
        worst_momentum = std::max(worst_momentum, std::abs(h_plus - h_minus) / std::max(1.0, std::abs(h_minus)));
        const Point2 dp = linearMomentum(chain, m, x.q, r.qdot_plus, r.base_velocity) -
                          linearMomentum(chain, m, x.q, x.qdot, Point2::Zero());
        CHECK((dp - r.impulse_Ns).norm() < 1e-9);
        CHECK(r.impulse_Ns.norm() > 1e-3);  // a moving contact is really stopped by an impulse
      }
    }
  }
  INFO("worst relative change of the angular momentum " << worst_momentum);
  CHECK(worst_momentum < 1e-10);
}

TEST_CASE("after impact and exchange, the new tree has the angular momentum the impact kept") {
  // Read from the new contact (at rest after the impact), the exchanged velocities are the world
  // velocities: the new tree's angular momentum about its pivot is the old tree's about the same
  // point, before and after the impact.
  std::mt19937 rng(19);
  std::uniform_real_distribution<double> u(-1, 1);
  for (const std::string& path : test::shippedRobotPaths()) {
    const RobotDescription robot = loadRobotDescription(path);
    for (Stance stance : {Stance::Right, Stance::Left}) {
      const ChainModel old_chain = buildChainModel(robot, stance);
      const ChainModel new_chain = buildChainModel(robot, otherStance(stance));
      const int n = old_chain.n;
      for (int trial = 0; trial < 20; ++trial) {
        INFO(robot.name << ", from " << toString(stance) << " trial " << trial);
        const test::RobotState x = test::randomState(robot, rng, 0.4, 2.0);
        // Physical masses, different on the two legs (actual masses may differ).
        std::vector<double> physical(n);
        for (int l = 0; l < n; ++l) physical[l] = robot.links[l].mass_nominal_kg * (1.0 + 0.5 * u(rng));
        VectorN m_old(n), m_new(n);
        for (int p = 0; p < n; ++p) {
          m_old[p] = physical[old_chain.physical_link[p]];
          m_new[p] = physical[new_chain.physical_link[p]];
        }
        const ImpactResult r = touchdownImpact(old_chain, m_old, x.q, x.qdot);
        const Point2 tip = forwardKinematics(old_chain, x.q).swing_contact;
        const double h_minus = angularMomentumAbout(old_chain, m_old, x.q, x.qdot, Point2::Zero(), tip);
        VectorN q_new, qdot_new;
        exchangeStance(old_chain, x.q, r.qdot_plus, q_new, qdot_new);
        const double h_new = angularMomentumAbout(new_chain, m_new, q_new, qdot_new, Point2::Zero(), Point2::Zero());
        CHECK(h_new == Approx(h_minus).epsilon(1e-10).margin(1e-10));
      }
    }
  }
}

TEST_CASE("a contact point that lands at rest gives no velocity jump") {
  for (const std::string& path : test::shippedRobotPaths()) {
    const RobotDescription robot = loadRobotDescription(path);
    for (Stance stance : {Stance::Right, Stance::Left}) {
      INFO(robot.name << ", " << toString(stance));
      const ChainModel chain = buildChainModel(robot, stance);
      VectorN q = test::referencePosture(robot);
      if (robot.name == "nine_link") {
        q[5] = 0.3;
        q[6] = -0.4;
      }
      // A joint velocity in the null space of the contact Jacobian: the contact does not move.
      const Jacobian2N j = pointJacobian(chain, chain.swing_contact, q);
      const Eigen::MatrixXd dense = j;
      const Eigen::FullPivLU<Eigen::MatrixXd> lu(dense);
      REQUIRE(lu.kernel().cols() == chain.n - 2);
      const VectorN qdot = lu.kernel().col(0).normalized() * 1.5;
      REQUIRE((j * qdot).norm() < 1e-12);
      const ImpactResult r = touchdownImpact(chain, chain.mass_nominal_kg, q, qdot);
      CHECK((r.qdot_plus - qdot).cwiseAbs().maxCoeff() < 1e-10);
      CHECK(r.base_velocity.norm() < 1e-10);
      CHECK(r.impulse_Ns.norm() < 1e-9);
    }
  }
}

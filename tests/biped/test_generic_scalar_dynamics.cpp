// The scalar-generic closed form (biped/dynamics/generic_scalar_dynamics.hpp), evaluated with
// double, against the fixed-size kernels, the point Jacobians and touchdownImpact, on the shipped
// robots in both stances and on random trees with off-axis points (the stance exchange too); and
// its AD derivatives against
// central differences.
#include "biped/dynamics/generic_scalar_dynamics.hpp"
#include "biped/dynamics/impact_map.hpp"
#include "robot_test_support.hpp"

#include <catch2/catch.hpp>

#include <unsupported/Eigen/AutoDiff>

#include <random>

using namespace biped;

namespace {

std::vector<std::pair<RobotDescription, Stance>> cases(std::mt19937& rng) {
  std::vector<std::pair<RobotDescription, Stance>> out;
  for (const std::string& path : test::shippedRobotPaths()) {
    const RobotDescription robot = loadRobotDescription(path);
    out.emplace_back(robot, Stance::Right);
    out.emplace_back(robot, Stance::Left);
  }
  for (int k = 0; k < 6; ++k)
    out.emplace_back(test::randomTree(rng, std::uniform_int_distribution<int>(2, 12)(rng)), Stance::Right);
  return out;
}

}  // namespace

TEST_CASE("generic closed form with double equals the fixed-size kernels, points and the impact map") {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  double worst_terms = 0, worst_points = 0, worst_impact = 0, worst_force = 0;
  for (const auto& [robot, stance] : cases(rng)) {
    const ChainModel chain = buildChainModel(robot, stance);
    const int n = chain.n;
    const VectorN masses = chain.mass_nominal_kg;
    const MassDistribution md = massDistribution(chain, masses);
    for (int trial = 0; trial < 10; ++trial) {
      VectorN q(n), qdot(n), qdd(n);
      for (int i = 0; i < n; ++i) {
        q[i] = 2 * u(rng);
        qdot[i] = 3 * u(rng);
        qdd[i] = 5 * u(rng);
      }
      DynamicsTerms ref(n);
      computeChainDynamics(chain, md, 9.81, q, qdot, ref);
      const auto t = generic::trig<double>(chain, q);
      const auto terms = generic::dynamicsTerms<double>(chain, md, 9.81, t, qdot);
      const double scale = ref.M.cwiseAbs().maxCoeff();
      worst_terms = std::max({worst_terms, (terms.M - ref.M).cwiseAbs().maxCoeff() / scale,
                              (terms.C - ref.C).cwiseAbs().maxCoeff() / std::max(1.0, ref.C.cwiseAbs().maxCoeff()),
                              (terms.G - ref.G).cwiseAbs().maxCoeff() / std::max(1.0, ref.G.cwiseAbs().maxCoeff())});
      const Posture posture = forwardKinematics(chain, q);
      const auto swing = generic::point<double>(t, chain.swing_contact.along, chain.swing_contact.across);
      const auto j = generic::pointJacobian<double>(chain, t, chain.swing_contact.along, chain.swing_contact.across);
      worst_points = std::max({worst_points, (swing - posture.swing_contact).norm(),
                               (j - pointJacobian(chain, chain.swing_contact, q)).cwiseAbs().maxCoeff()});
      // Contact force: the linear momentum's rate from the centres of mass one by one.
      Point2 f = Point2(0.0, masses.sum() * 9.81);
      for (int i = 0; i < n; ++i)
        f += masses[i] * (pointJacobian(chain, chain.com(i), q) * qdd + pointBiasAcceleration(chain, chain.com(i), q, qdot));
      const auto f_generic = generic::contactForce<double>(chain, md, masses.sum(), 9.81, t, qdot, qdd);
      worst_force = std::max(worst_force, (f_generic - f).norm() / f.norm());
      VectorN q_new, qdot_new;
      exchangeStance(chain, q, qdot, q_new, qdot_new);
      worst_points = std::max({worst_points, (generic::exchangeConfiguration<double>(chain, q) - q_new).cwiseAbs().maxCoeff(),
                               (generic::exchangeVelocity<double>(chain, qdot) - qdot_new).cwiseAbs().maxCoeff()});
      const ImpactResult impact = touchdownImpact(chain, masses, q, qdot);
      const auto generic_impact = generic::touchdown<double>(chain, md, masses.sum(), t, qdot);
      worst_impact = std::max({worst_impact, (generic_impact.qdot_plus - impact.qdot_plus).cwiseAbs().maxCoeff() / std::max(1.0, impact.qdot_plus.cwiseAbs().maxCoeff()),
                               (generic_impact.base_velocity - impact.base_velocity).norm() / std::max(1.0, impact.base_velocity.norm()),
                               (generic_impact.impulse - impact.impulse_Ns).norm() / std::max(1.0, impact.impulse_Ns.norm())});
    }
  }
  INFO("terms " << worst_terms << ", points " << worst_points << ", force " << worst_force << ", impact " << worst_impact);
  CHECK(worst_terms < 1e-12);
  CHECK(worst_points < 1e-12);
  CHECK(worst_force < 1e-12);
  CHECK(worst_impact < 1e-9);  // random trees have ill-conditioned extended mass matrices
}

// The closed loop computes the absolute angles' trigonometry once a sample (AngleTrig) and hands
// it to the terms, the posture and the ground's force: each must give its q path's (and the generic
// force's) result to the last bit, across terms of off-axis points included.
TEST_CASE("the shared trigonometry gives the terms, posture and ground force of q to the bit") {
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> u(-1, 1);
  for (const auto& [robot, stance] : cases(rng)) {
    const ChainModel chain = buildChainModel(robot, stance);
    const int n = chain.n;
    const MassDistribution md = massDistribution(chain, chain.mass_nominal_kg);
    for (int trial = 0; trial < 10; ++trial) {
      VectorN q(n), qdot(n), qdd(n);
      for (int i = 0; i < n; ++i) q[i] = 2 * u(rng), qdot[i] = 3 * u(rng), qdd[i] = 5 * u(rng);
      AngleTrig trig;
      absoluteAngleTrig(chain, q, trig);
      DynamicsTerms of_q(n), of_trig(n);
      computeChainDynamics(chain, md, 9.81, q, qdot, of_q);
      computeChainDynamics(chain, md, 9.81, trig, qdot, of_trig);
      CHECK(of_trig.M == of_q.M);
      CHECK(of_trig.C == of_q.C);
      CHECK(of_trig.G == of_q.G);
      const Posture p_q = forwardKinematics(chain, q), p_trig = forwardKinematics(chain, trig);
      for (int i = 0; i < n; ++i) {
        CHECK(p_trig.joint[i] == p_q.joint[i]);
        CHECK(p_trig.end[i] == p_q.end[i]);
        CHECK(p_trig.com[i] == p_q.com[i]);
      }
      CHECK(p_trig.swing_contact == p_q.swing_contact);
      const auto f_generic = generic::contactForce<double>(chain, md, chain.mass_nominal_kg.sum(), 9.81,
                                                           generic::trig<double>(chain, q), qdot, qdd);
      const Point2 f = chainContactForce(chain, md, chain.mass_nominal_kg.sum(), 9.81, trig, qdot, qdd);
      CHECK(f.x() == f_generic[0]);
      CHECK(f.y() == f_generic[1]);
    }
  }
}

TEST_CASE("generic closed form carries exact derivatives through an AD scalar") {
  using Grad = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 16, 1>;
  using AD = Eigen::AutoDiffScalar<Grad>;
  const RobotDescription robot = loadRobotDescription(test::shippedRobotPaths().front());
  const ChainModel chain = buildChainModel(robot, Stance::Right);
  const int n = chain.n;
  const MassDistribution md = massDistribution(chain, chain.mass_nominal_kg);
  VectorN q0(n), qdot(n);
  for (int i = 0; i < n; ++i) {
    q0[i] = 0.3 + 0.1 * i;
    qdot[i] = 0.5 - 0.2 * i;
  }
  // The quantity: the impact's first velocity plus the gravity term G_1, as a function of q.
  const auto value = [&](const auto& q) {
    using S = std::decay_t<decltype(q[0])>;
    const auto t = generic::trig<S>(chain, q);
    const auto terms = generic::dynamicsTerms<S>(chain, md, 9.81, t, generic::Vec<S>(qdot.cast<S>()));
    const auto impact = generic::touchdown<S>(chain, md, chain.mass_nominal_kg.sum(), t, qdot.cast<S>());
    return S(terms.G[1] + terms.C[2] + impact.qdot_plus[0] + impact.impulse[1]);
  };
  generic::Vec<AD> q_ad(n);
  for (int i = 0; i < n; ++i) q_ad[i] = AD(q0[i], n, i);
  const AD f = value(q_ad);
  double worst = 0;
  for (int i = 0; i < n; ++i) {
    const double h = 1e-6;
    generic::Vec<double> qp = q0, qm = q0;
    qp[i] += h;
    qm[i] -= h;
    const double fd = (value(qp) - value(qm)) / (2 * h);
    worst = std::max(worst, std::abs(fd - f.derivatives()[i]) / std::max(1.0, std::abs(fd)));
  }
  INFO("worst relative derivative difference " << worst);
  CHECK(worst < 1e-6);
}

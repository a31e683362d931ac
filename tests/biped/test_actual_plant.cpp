// The actual plant realized by ActualPlantForce: Simbody's accelerations satisfy
// Mbar qdd + Cbar + Gbar + Fbar + tau_d = tau with Mbar, Cbar, Gbar from the independent
// symbolic fixtures; alpha = beta = 0 is the nominal robot; unphysical models stop.
#include "biped/dynamics/biped_dynamics.hpp"
#include "biped/plants/simbody_biped.hpp"
#include "fixtures.hpp"

#include <catch2/catch.hpp>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include <random>

using namespace biped;
using biped::test::relativeError;

namespace {

Vector9 randomTorque(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-60, 60);
  Vector9 tau;
  for (int j = 0; j < kDof; ++j) tau[j] = u(rng);
  return tau;
}

}  // namespace

TEST_CASE("Simbody with the plant force accelerates as the actual plant of the symbolic fixtures") {
  const RobotDescription robot = loadRobotDescription(defaultRobotPath());
  std::mt19937 rng(3);
  int checked = 0;
  SimbodyBiped right(robot, Stance::Right, {1.0, 1.0}), left(robot, Stance::Left, {1.0, 1.0});
  for (const auto& c : test::loadSymbolicCases()) {
    if (!c.actual || c.t > 1.5) continue;  // t = 2 has a negative mass: see the policy tests
    INFO(c.label);
    SimbodyBiped& model = c.stance == Stance::Right ? right : left;
    SimTK::State s = model.makeState(c.q, c.qdot, c.t);
    const Vector9 tau = randomTorque(rng);
    model.setTorque(s, tau);
    const Vector9 qdd = model.accelerations(s);
    // tau_d straight from the robot file's expressions; friction is zero in Table 1's robot.
    Vector9 tau_d;
    for (int j = 0; j < kDof; ++j) tau_d[j] = robot.disturbance_Nm[j](c.t);
    const Vector9 lhs = c.M * qdd + c.C + c.G + tau_d;
    CHECK(relativeError(lhs, tau) < 1e-9);
    ++checked;
  }
  CHECK(checked >= 36);
}

TEST_CASE("alpha = beta = 0 reproduces the nominal plant exactly") {
  const RobotDescription robot = loadRobotDescription(defaultRobotPath());
  std::mt19937 rng(5);
  for (const auto& c : test::loadSymbolicCases()) {
    if (c.actual) continue;
    INFO(c.label);
    const BipedDynamics dyn(robot, c.stance, {0.0, 0.0});
    const Vector9 tau = randomTorque(rng);
    UncertaintyTerms u;
    dyn.uncertainty(2.0, c.q, c.qdot, tau, u);  // t = 2: even where Table 1 has m1 < 0
    CHECK(u.Pi == Vector9::Zero());
    CHECK(u.Gamma == Vector9::Zero());
    const Vector9 nominal_qdd = c.M.lu().solve(tau - c.C - c.G);
    CHECK(relativeError(u.qdd_actual, nominal_qdd) < 1e-9);
  }
  // And Simbody's accelerations with the force equal Simbody's own forward dynamics of tau.
  SimbodyBiped model(robot, Stance::Right, {0.0, 0.0});
  Vector9 q = test::paperInitialQ(), qdot = Vector9::Constant(0.4);
  SimTK::State s = model.makeState(q, qdot, 2.0);
  const Vector9 tau = randomTorque(rng);
  model.setTorque(s, tau);
  const Vector9 qdd = model.accelerations(s);
  const Vector9 expected = model.massMatrix(s).lu().solve(tau - model.coriolis(s) - model.gravity(s));
  CHECK(relativeError(qdd, expected) < 1e-12);
}

TEST_CASE("Pi and Gamma are the paper's eq. (1) and (11)") {
  const RobotDescription robot = loadRobotDescription(defaultRobotPath());
  const BipedDynamics dyn(robot, Stance::Right, {1.0, 1.0});
  std::mt19937 rng(9);
  const Vector9 q = test::paperInitialQ(), qdot = Vector9::Constant(-0.3);
  const double t = 0.7;
  const Vector9 tau = randomTorque(rng);
  DynamicsTerms n, a;
  dyn.nominal(q, qdot, n);
  dyn.actual(t, q, qdot, a);
  // Pi = -M Mbar^{-1} (tau - tau_a - Cbar - Gbar - Fbar) + (tau - C - G - F), literally.
  const Vector9 literal = -n.M * a.M.lu().solve(tau - dyn.disturbance(t) - a.C - a.G - a.F) + (tau - n.C - n.G - n.F);
  UncertaintyTerms u;
  dyn.uncertainty(t, q, qdot, tau, u);
  CHECK(relativeError(u.Pi, literal) < 1e-10);
  CHECK(relativeError(u.Gamma, Vector9(-n.M.lu().solve(literal))) < 1e-10);
  CHECK(u.Pi.norm() > 1.0);  // the actual robot really differs
}

TEST_CASE("Table 1 as printed: negative mass of link 1 at t = 2 stops with an error") {
  RobotDescription robot = loadRobotDescription(defaultRobotPath());
  const BipedDynamics dyn(robot, Stance::Right, {1.0, 1.0});
  CHECK_NOTHROW(dyn.actualMasses(1.0));
  CHECK_THROWS_WITH(dyn.actualMasses(2.0), Catch::Contains("right_toe") && Catch::Contains("LINK 1") &&
                                              Catch::Contains("t = 2 s") && Catch::Contains("-0.66"));
  // The Simbody plant refuses to compute accelerations there.
  SimbodyBiped model(robot, Stance::Right, {1.0, 1.0});
  SimTK::State s = model.makeState(test::paperInitialQ(), Vector9::Zero(), 2.0);
  CHECK_THROWS_AS(model.accelerations(s), UnphysicalModelError);
  // With the left leg in stance the right toe is chain position 9: same physical link, same error.
  const BipedDynamics left(robot, Stance::Left, {1.0, 1.0});
  CHECK_THROWS_WITH(left.actualMasses(2.0), Catch::Contains("right_toe"));
  // At t = 4 it is link 3 (4.55 sin 4 < 0) as well as link 1.
  CHECK_THROWS_WITH(dyn.actualMasses(4.0), Catch::Contains("right_toe"));
  CHECK_THROWS_WITH(dyn.actualMasses(3.5 * M_PI / 2.0 + 0.1), Catch::Contains("right_leg"));

  SECTION("with the clamping policy it runs and says which links were clamped") {
    robot.mass_policy = MassPolicy::Clamp;
    robot.mass_floor_kg = 0.05;
    const BipedDynamics clamped(robot, Stance::Right, {1.0, 1.0});
    const ActualMasses m = clamped.actualMasses(2.0);
    CHECK(m.kg[0] == 0.05);
    CHECK(m.clamped_mask == 1u);
    SimbodyBiped plant(robot, Stance::Right, {1.0, 1.0});
    SimTK::State st = plant.makeState(test::paperInitialQ(), Vector9::Zero(), 2.0);
    CHECK(plant.accelerations(st).allFinite());
  }
  SECTION("with alpha small enough the masses stay positive") {
    const BipedDynamics mild(robot, Stance::Right, {0.3, 1.0});
    CHECK_NOTHROW(mild.actualMasses(2.0));  // 0.6 + 0.3 (1.6 cos 2 - 0.6) > 0
  }
}

TEST_CASE("an actual inertia matrix that is not positive definite stops with an error") {
  RobotDescription robot = loadRobotDescription(defaultRobotPath());
  robot.mass_policy = MassPolicy::Allow;  // let negative masses through to the Mbar check
  const Vector9 q = test::paperInitialQ();
  int indefinite = 0, definite = 0;
  // Larger deviations at times where Table 1's m1 or m3 are negative, until Mbar breaks.
  for (double t : {2.0, 4.7}) {
    for (double alpha : {1.0, 3.0, 10.0, 30.0, 100.0, 300.0}) {
      INFO("t " << t << " alpha " << alpha);
      const BipedDynamics dyn(robot, Stance::Right, {alpha, 1.0});
      DynamicsTerms a;
      dyn.actual(t, q, Vector9::Zero(), a);
      const double lowest = Eigen::SelfAdjointEigenSolver<Matrix9>(a.M).eigenvalues().minCoeff();
      UncertaintyTerms u;
      if (lowest < 0) {
        CHECK_THROWS_WITH(dyn.uncertainty(t, q, Vector9::Zero(), Vector9::Zero(), u),
                          Catch::Contains("not positive definite") && Catch::Contains("t = "));
        ++indefinite;
      } else {
        CHECK_NOTHROW(dyn.uncertainty(t, q, Vector9::Zero(), Vector9::Zero(), u));
        ++definite;
      }
    }
  }
  CHECK(indefinite > 0);
  CHECK(definite > 0);
}

TEST_CASE("Gamma from the plant's actual acceleration is uncertainty()'s Gamma") {
  const RobotDescription robot = loadRobotDescription(defaultRobotPath());
  std::mt19937 rng(11);
  const Vector9 q = test::paperInitialQ(), qdot = Vector9::Constant(0.5);
  for (const Stance stance : {Stance::Right, Stance::Left}) {
    const BipedDynamics dyn(robot, stance, {1.0, 1.0});
    const double t = 0.4;
    const Vector9 tau = randomTorque(rng);
    Vector9 qdd;
    dyn.actualAcceleration(dyn.actualInstant(t), q, qdot, tau, qdd);
    UncertaintyTerms direct, from_qdd;
    dyn.uncertainty(t, q, qdot, tau, direct);
    dyn.uncertaintyFromAcceleration(q, qdot, tau, qdd, from_qdd);
    CHECK(relativeError(qdd, direct.qdd_actual) < 1e-12);
    CHECK(relativeError(from_qdd.Gamma, direct.Gamma) < 1e-10);
    CHECK(relativeError(from_qdd.Pi, direct.Pi) < 1e-10);
    CHECK(direct.Gamma.norm() > 1.0);
  }
  // The nominal plant: exactly zero, as uncertainty() gives.
  const BipedDynamics nominal(robot, Stance::Right, {0.0, 0.0});
  const Vector9 tau = randomTorque(rng);
  Vector9 qdd;
  nominal.actualAcceleration(nominal.actualInstant(0.3), q, qdot, tau, qdd);
  UncertaintyTerms u;
  nominal.uncertaintyFromAcceleration(q, qdot, tau, qdd, u);
  CHECK(u.Gamma == Vector9::Zero());
  CHECK(u.Pi == Vector9::Zero());
}

TEST_CASE("an instant's mass distribution is that of its actual masses") {
  RobotDescription robot = loadRobotDescription(defaultRobotPath());
  robot.mass_policy = MassPolicy::Clamp;
  for (const Stance stance : {Stance::Right, Stance::Left}) {
    for (const double alpha : {0.0, 0.5, 1.0}) {
      const BipedDynamics dyn(robot, stance, {alpha, 1.0});
      // t = 2: link 1's mass is clamped; t = 3.3: link 3's too.
      for (const double t : {0.0, 0.37, 2.0, 3.3}) {
        INFO("alpha " << alpha << " t " << t);
        const ActualInstant at = dyn.actualInstant(t);
        const MassDistribution expected = massDistribution(dyn.chain(), dyn.actualMasses(t).kg);
        CHECK(relativeError(at.distribution.K, expected.K) < 1e-14);
        CHECK(relativeError(at.distribution.h, expected.h) < 1e-14);
      }
    }
  }
}

// The actual plant realized by ActualPlantForce: Simbody's accelerations satisfy
// Mbar qdd + Cbar + Gbar + Fbar + tau_d = tau with Mbar, Cbar, Gbar from the independent
// symbolic fixtures; alpha = beta = 0 is the nominal robot, exactly, for every shipped robot;
// unphysical models stop.
#include "biped/dynamics/biped_dynamics.hpp"
#include "biped/model/fixed_cholesky.hpp"
#include "biped/plants/simbody_biped.hpp"
#include "fixtures.hpp"
#include "robot_test_support.hpp"

#include <catch2/catch.hpp>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include <random>

using namespace biped;
using biped::test::relativeError;

namespace {

VectorN randomTorque(std::mt19937& rng, int n = 9) {
  std::uniform_real_distribution<double> u(-60, 60);
  VectorN tau(n);
  for (int j = 0; j < n; ++j) tau[j] = u(rng);
  return tau;
}

}  // namespace

TEST_CASE("Simbody with the plant force accelerates as the actual plant of the symbolic fixtures") {
  std::mt19937 rng(3);
  for (const std::string& path : test::shippedRobotPaths()) {
    const RobotDescription robot = loadRobotDescription(path);
    const int n = robot.dof();
    int checked = 0;
    SimbodyBiped right(robot, Stance::Right, {1.0, 1.0}), left(robot, Stance::Left, {1.0, 1.0});
    for (const auto& c : test::loadSymbolicCases(robot.name)) {
      if (!c.actual || c.t > 1.5) continue;  // t = 2 has a negative mass: see the policy tests
      INFO(robot.name << ": " << c.label);
      SimbodyBiped& model = c.stance == Stance::Right ? right : left;
      SimTK::State s = model.makeState(c.q, c.qdot, c.t);
      const VectorN tau = randomTorque(rng, n);
      model.setTorque(s, tau);
      const VectorN qdd = model.accelerations(s);
      // tau_d straight from the robot file's expressions (the same coordinate in either stance);
      // the shipped robots have no friction.
      VectorN tau_d(n);
      for (int j = 0; j < n; ++j) tau_d[j] = robot.joints[j].disturbance_Nm(c.t);
      const VectorN lhs = c.M * qdd + c.C + c.G + tau_d;
      CHECK(relativeError(lhs, tau) < 1e-9);
      ++checked;
    }
    INFO(robot.name);
    CHECK(checked >= 36);
  }
}

TEST_CASE("alpha = beta = 0 reproduces the nominal plant exactly") {
  std::mt19937 rng(5);
  for (const std::string& path : test::shippedRobotPaths()) {
    const RobotDescription robot = loadRobotDescription(path);
    const int n = robot.dof();
    for (const auto& c : test::loadSymbolicCases(robot.name)) {
      if (c.actual) continue;
      INFO(robot.name << ": " << c.label);
      const BipedDynamics dyn(robot, c.stance, {0.0, 0.0});
      const VectorN tau = randomTorque(rng, n);
      UncertaintyTerms u;
      dyn.uncertainty(2.0, c.q, c.qdot, tau, u);  // t = 2: even where Table 1 has m1 < 0
      CHECK(u.Pi == VectorN::Zero(n));
      CHECK(u.Gamma == VectorN::Zero(n));
      const VectorN nominal_qdd = c.M.lu().solve(tau - c.C - c.G);
      CHECK(relativeError(u.qdd_actual, nominal_qdd) < 1e-9);
    }
  }
  // Every shipped robot, both stances, with friction that differs between the nominal and the
  // actual model (alpha = 0 must remove that difference too): Pi = 0 and Gamma = 0 exactly.
  for (const std::string& path : test::shippedRobotPaths()) {
    RobotDescription with_friction = loadRobotDescription(path);
    const int n = with_friction.dof();
    for (int j = 0; j < n; ++j) {
      with_friction.joints[j].viscous_nominal_Nms = 0.2 + 0.05 * j;
      with_friction.joints[j].viscous_actual_Nms = 0.9;
      with_friction.joints[j].coulomb_actual_Nm = 0.3;
    }
    for (Stance stance : {Stance::Right, Stance::Left}) {
      const BipedDynamics dyn(with_friction, stance, {0.0, 0.0});
      for (int trial = 0; trial < 10; ++trial) {
        INFO(with_friction.name << ", " << toString(stance) << " trial " << trial);
        const test::RobotState x = test::randomState(with_friction, rng, 0.5, 2.0);
        const VectorN tau = randomTorque(rng, n);
        for (double t : {0.0, 0.7, 2.0, 4.0}) {
          UncertaintyTerms u;
          dyn.uncertainty(t, x.q, x.qdot, tau, u);
          CHECK(u.Pi == VectorN::Zero(n));
          CHECK(u.Gamma == VectorN::Zero(n));
          DynamicsTerms nom(n);
          dyn.nominal(x.q, x.qdot, nom);
          CHECK(relativeError(u.qdd_actual, VectorN(nom.M.lu().solve(tau - nom.C - nom.G - nom.F))) < 1e-10);
          // The plant's own path gives the same zero: its acceleration is the nominal model's to the
          // bit (what lets uncertaintyFromAcceleration set Gamma = 0 for the nominal plant).
          VectorN qdd, qdd_nominal;
          dyn.actualAcceleration(dyn.actualInstant(t), x.q, x.qdot, tau, qdd);
          FixedCholesky<Eigen::Dynamic> cholesky;
          REQUIRE(cholesky.compute(nom.M));
          cholesky.solve(VectorN(tau - nom.C - nom.G - nom.F), qdd_nominal);
          CHECK(qdd == qdd_nominal);
          UncertaintyTerms from_qdd;
          dyn.uncertaintyFromAcceleration(x.q, x.qdot, tau, qdd, from_qdd);
          CHECK(from_qdd.Gamma == VectorN::Zero(n));
          CHECK(from_qdd.Pi == VectorN::Zero(n));
        }
      }
    }
    // And Simbody's accelerations with the force equal Simbody's own forward dynamics of tau.
    const RobotDescription robot_file = loadRobotDescription(path);
    for (Stance stance : {Stance::Right, Stance::Left}) {
      INFO(robot_file.name << ", " << toString(stance));
      SimbodyBiped model(robot_file, stance, {0.0, 0.0});
      const VectorN q = test::referencePosture(robot_file), qdot = VectorN::Constant(n, 0.4);
      SimTK::State s = model.makeState(q, qdot, 2.0);
      const VectorN tau = randomTorque(rng, n);
      model.setTorque(s, tau);
      const VectorN qdd = model.accelerations(s);
      const VectorN expected = model.massMatrix(s).lu().solve(tau - model.coriolis(s) - model.gravity(s));
      CHECK(relativeError(qdd, expected) < 1e-12);
    }
  }
}

TEST_CASE("Pi and Gamma are the paper's eq. (1) and (11)") {
  std::mt19937 rng(9);
  for (const std::string& path : test::shippedRobotPaths()) {
    const RobotDescription robot = loadRobotDescription(path);
    for (Stance stance : {Stance::Right, Stance::Left}) {
      INFO(robot.name << ", " << toString(stance));
      const BipedDynamics dyn(robot, stance, {1.0, 1.0});
      const int dof = dyn.dof();
      const VectorN q = test::referencePosture(robot), qdot = VectorN::Constant(dof, -0.3);
      const double t = 0.7;
      const VectorN tau = randomTorque(rng, dof);
      DynamicsTerms n, a;
      dyn.nominal(q, qdot, n);
      dyn.actual(t, q, qdot, a);
      // Pi = -M Mbar^{-1} (tau - tau_a - Cbar - Gbar - Fbar) + (tau - C - G - F), literally.
      const VectorN literal = -n.M * a.M.lu().solve(tau - dyn.disturbance(t) - a.C - a.G - a.F) + (tau - n.C - n.G - n.F);
      UncertaintyTerms u;
      dyn.uncertainty(t, q, qdot, tau, u);
      CHECK(relativeError(u.Pi, literal) < 1e-10);
      CHECK(relativeError(u.Gamma, VectorN(-n.M.lu().solve(literal))) < 1e-10);
      CHECK(u.Pi.norm() > 1.0);  // the actual robot really differs (RABBIT: its torso payload)
    }
  }
}

TEST_CASE("Table 1 as printed: negative mass of link 1 at t = 2 stops with an error") {
  RobotDescription robot = loadRobotDescription(defaultRobotPath());
  const BipedDynamics dyn(robot, Stance::Right, {1.0, 1.0});
  CHECK_NOTHROW(dyn.actualMasses(1.0));
  CHECK_THROWS_WITH(dyn.actualMasses(2.0), Catch::Contains("right_toe") && Catch::Contains("link 1 of nine_link") &&
                                              Catch::Contains("t = 2 s") && Catch::Contains("-0.66"));
  // The Simbody plant refuses to compute accelerations there.
  SimbodyBiped model(robot, Stance::Right, {1.0, 1.0});
  SimTK::State s = model.makeState(test::paperInitialQ(), VectorN::Zero(9), 2.0);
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
    SimTK::State st = plant.makeState(test::paperInitialQ(), VectorN::Zero(9), 2.0);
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
  const VectorN q = test::paperInitialQ(), zero = VectorN::Zero(9);
  int indefinite = 0, definite = 0;
  // Larger deviations at times where Table 1's m1 or m3 are negative, until Mbar breaks.
  for (double t : {2.0, 4.7}) {
    for (double alpha : {1.0, 3.0, 10.0, 30.0, 100.0, 300.0}) {
      INFO("t " << t << " alpha " << alpha);
      const BipedDynamics dyn(robot, Stance::Right, {alpha, 1.0});
      DynamicsTerms a;
      dyn.actual(t, q, zero, a);
      // (A dynamic-size copy: GCC warns spuriously inside Eigen's solver for bounded-size matrices.)
      const Eigen::MatrixXd m_bar = a.M;
      const double lowest = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(m_bar, Eigen::EigenvaluesOnly).eigenvalues().minCoeff();
      UncertaintyTerms u;
      if (lowest < 0) {
        CHECK_THROWS_WITH(dyn.uncertainty(t, q, zero, zero, u),
                          Catch::Contains("not positive definite") && Catch::Contains("t = "));
        ++indefinite;
      } else {
        CHECK_NOTHROW(dyn.uncertainty(t, q, zero, zero, u));
        ++definite;
      }
    }
  }
  CHECK(indefinite > 0);
  CHECK(definite > 0);
}

TEST_CASE("Gamma from the plant's actual acceleration is uncertainty()'s Gamma") {
  std::mt19937 rng(11);
  for (const std::string& path : test::shippedRobotPaths()) {
    const RobotDescription robot = loadRobotDescription(path);
    const int n = robot.dof();
    const VectorN q = test::referencePosture(robot), qdot = VectorN::Constant(n, 0.5);
    for (const Stance stance : {Stance::Right, Stance::Left}) {
      INFO(robot.name << ", " << toString(stance));
      const BipedDynamics dyn(robot, stance, {1.0, 1.0});
      const double t = 0.4;
      const VectorN tau = randomTorque(rng, n);
      VectorN qdd;
      dyn.actualAcceleration(dyn.actualInstant(t), q, qdot, tau, qdd);
      UncertaintyTerms direct, from_qdd;
      dyn.uncertainty(t, q, qdot, tau, direct);
      dyn.uncertaintyFromAcceleration(q, qdot, tau, qdd, from_qdd);
      CHECK(relativeError(qdd, direct.qdd_actual) < 1e-12);
      CHECK(relativeError(from_qdd.Gamma, direct.Gamma) < 1e-10);
      CHECK(relativeError(from_qdd.Pi, direct.Pi) < 1e-10);
      CHECK(direct.Gamma.norm() > (robot.name == "nine_link" ? 1.0 : 0.01));
    }
    // The nominal plant: exactly zero, as uncertainty() gives.
    const BipedDynamics nominal(robot, Stance::Right, {0.0, 0.0});
    const VectorN tau = randomTorque(rng, n);
    VectorN qdd;
    nominal.actualAcceleration(nominal.actualInstant(0.3), q, qdot, tau, qdd);
    UncertaintyTerms u;
    nominal.uncertaintyFromAcceleration(q, qdot, tau, qdd, u);
    CHECK(u.Gamma == VectorN::Zero(n));
    CHECK(u.Pi == VectorN::Zero(n));
  }
}

TEST_CASE("an instant's mass distribution is that of its actual masses") {
  RobotDescription nine_link = loadRobotDescription(defaultRobotPath());
  nine_link.mass_policy = MassPolicy::Clamp;
  // A robot with centres of mass off the link axes (S and h~ are updated too), with masses that
  // vary in time on both legs and the torso.
  RobotDescription off_axis = parseRobotDescription(test::generatedBipedText(3, true), "generated");
  for (const char* name : {"right_2", "left_3", "torso"})
    off_axis.links[off_axis.linkIndex(name)].mass_actual_kg = TimeExpression("3 + 2*sin(t)");
  for (const RobotDescription& robot : {nine_link, loadRobotDescription(rabbitRobotPath()), off_axis}) {
    for (const Stance stance : {Stance::Right, Stance::Left}) {
      for (const double alpha : {0.0, 0.5, 1.0}) {
        const BipedDynamics dyn(robot, stance, {alpha, 1.0});
        // Nine-link, t = 2: link 1's mass is clamped; t = 3.3: link 3's too.
        for (const double t : {0.0, 0.37, 2.0, 3.3}) {
          INFO(robot.name << ", " << toString(stance) << ", alpha " << alpha << " t " << t);
          const ActualInstant at = dyn.actualInstant(t);
          const MassDistribution expected = massDistribution(dyn.chain(), dyn.actualMasses(t).kg);
          CHECK(relativeError(at.distribution.K, expected.K) < 1e-14);
          CHECK(relativeError(at.distribution.h, expected.h) < 1e-14);
          if (dyn.chain().has_across) {
            CHECK(relativeError(at.distribution.S, expected.S) < 1e-14);
            CHECK(relativeError(at.distribution.h_across, expected.h_across) < 1e-14);
          } else {
            CHECK(at.distribution.S.isZero(0.0));
            CHECK(at.distribution.h_across.isZero(0.0));
          }
        }
      }
    }
  }
}

TEST_CASE("a frictionless joint set gives the friction formula's exact zeros without evaluating it") {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  const int n = 7;
  VectorN qdot(n);
  for (int j = 0; j < n; ++j) qdot[j] = u(rng);
  qdot[3] = -0.0;
  const JointFriction none(VectorN::Zero(n), VectorN::Zero(n));
  CHECK(none.frictionless());
  const VectorN f = jointFrictionTorque(none, 0.01, qdot);
  REQUIRE(f.size() == n);
  for (int j = 0; j < n; ++j) {
    // viscous qdot + coulomb tanh(qdot / width), where a zero coulomb's term is 0 (not 0 tanh: -0)
    const double formula = 0.0 * qdot[j] + 0.0;
    CHECK(f[j] == formula);
    CHECK(std::signbit(f[j]) == std::signbit(formula));  // +0, also where qdot < 0
  }
  VectorN viscous = VectorN::Zero(n), coulomb = VectorN::Zero(n);
  viscous[2] = 0.4;
  coulomb[5] = 0.1;
  CHECK_FALSE(JointFriction(viscous, VectorN::Zero(n)).frictionless());
  CHECK_FALSE(JointFriction(VectorN::Zero(n), coulomb).frictionless());
  const VectorN g = jointFrictionTorque(JointFriction(viscous, coulomb), 0.01, qdot);
  CHECK(g[2] == 0.4 * qdot[2] + 0.0);
  CHECK(g[5] == 0.0 * qdot[5] + 0.1 * std::tanh(qdot[5] / 0.01));
}

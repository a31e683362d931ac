// The dynamics against the independent SymPy derivation (tests/symbolic/derive_dynamics.py):
// the closed form used by the plant and controllers, and Simbody's own M, C, G, for both
// stances, nominal and actual masses.
#include "biped/dynamics/biped_dynamics.hpp"
#include "biped/dynamics/planar_dynamics.hpp"
#include "biped/plants/simbody_biped.hpp"
#include "fixtures.hpp"

#include <catch2/catch.hpp>

#include <Eigen/Eigenvalues>

using namespace biped;
using biped::test::relativeError;

namespace {

const std::vector<test::SymbolicCase>& cases() {
  static const auto c = test::loadSymbolicCases();
  return c;
}

// A robot whose nominal masses are the given physical-order masses, so Simbody (whose masses
// are topology data) can be built with the actual masses of a time t.
RobotDescription robotWithMasses(const Vector9& masses_chain, Stance stance) {
  RobotDescription r = loadRobotDescription(defaultRobotPath());
  const ChainModel chain = buildChainModel(r, stance);
  for (int p = 0; p < kLinks; ++p) r.links[chain.physical_link[p]].mass_nominal_kg = masses_chain[p];
  return r;
}

}  // namespace

TEST_CASE("fixture has enough cases of each kind") {
  int nominal[2] = {0, 0}, actual[2] = {0, 0};
  for (const auto& c : cases()) (c.actual ? actual : nominal)[c.stance == Stance::Right ? 0 : 1]++;
  CHECK(nominal[0] >= 20);
  CHECK(nominal[1] >= 20);
  CHECK(actual[0] >= 12);
  CHECK(actual[1] >= 12);
}

TEST_CASE("closed-form M, C, G match the symbolic derivation") {
  const RobotDescription robot = loadRobotDescription(defaultRobotPath());
  for (const auto& c : cases()) {
    INFO(c.label);
    const ChainModel chain = buildChainModel(robot, c.stance);
    DynamicsTerms t;
    computeChainDynamics(chain, c.masses_chain, robot.gravity_mps2, c.q, c.qdot, t);
    CHECK(relativeError(t.M, c.M) < 1e-9);
    CHECK(relativeError(t.C, c.C) < 1e-9);
    CHECK(relativeError(t.G, c.G) < 1e-9);
    CHECK(chainKineticEnergy(chain, c.masses_chain, c.q, c.qdot) == Approx(c.kinetic_energy).epsilon(1e-9));
    CHECK(chainPotentialEnergy(chain, c.masses_chain, robot.gravity_mps2, c.q) ==
          Approx(c.potential_energy).epsilon(1e-9).margin(1e-9));
    const Posture p = forwardKinematics(chain, c.q);
    for (int j = 0; j < kPoints; ++j) CHECK((p.points[j] - c.points[j]).norm() < 1e-12);
    for (int i = 0; i < kLinks; ++i) CHECK((p.com[i] - c.com[i]).norm() < 1e-12);
  }
}

TEST_CASE("Simbody's M, C, G match the symbolic derivation") {
  int checked_actual = 0;
  for (const auto& c : cases()) {
    if ((c.masses_chain.array() <= 0).any()) continue;  // Simbody needs positive masses
    INFO(c.label);
    SimbodyBiped model(robotWithMasses(c.masses_chain, c.stance), c.stance, {0.0, 0.0});
    SimTK::State s = model.makeState(c.q, c.qdot);
    model.system().realize(s, SimTK::Stage::Velocity);
    CHECK(relativeError(model.massMatrix(s), c.M) < 1e-9);
    CHECK(relativeError(model.coriolis(s), c.C) < 1e-9);
    CHECK(relativeError(model.gravity(s), c.G) < 1e-9);
    CHECK(model.kineticEnergy(s) == Approx(c.kinetic_energy).epsilon(1e-9));
    checked_actual += c.actual;
  }
  CHECK(checked_actual >= 24);  // actual masses at t = 0.3, 0.9, 1.4 on both stances
}

TEST_CASE("the dynamics interface's actual terms match the symbolic derivation at their time") {
  RobotDescription robot = loadRobotDescription(defaultRobotPath());
  robot.mass_policy = MassPolicy::Allow;  // t = 2 has m1 < 0: compare the literal model too
  int checked = 0;
  for (const auto& c : cases()) {
    if (!c.actual) continue;
    INFO(c.label);
    const BipedDynamics dyn(robot, c.stance, {1.0, 1.0});
    CHECK(relativeError(dyn.actualMasses(c.t).kg, c.masses_chain) < 1e-12);
    DynamicsTerms t;
    dyn.actual(c.t, c.q, c.qdot, t);
    CHECK(relativeError(t.M, c.M) < 1e-9);
    CHECK(relativeError(t.C, c.C) < 1e-9);
    CHECK(relativeError(t.G, c.G) < 1e-9);
    ++checked;
  }
  CHECK(checked >= 48);
}

TEST_CASE("M is symmetric positive definite at every nominal fixture state") {
  const BipedDynamics right(loadRobotDescription(defaultRobotPath()), Stance::Right, {0, 0});
  for (const auto& c : cases()) {
    BipedDynamics dyn = right;
    dyn.setStance(c.stance);
    DynamicsTerms t;
    dyn.nominal(c.q, c.qdot, t);
    CHECK((t.M - t.M.transpose()).cwiseAbs().maxCoeff() < 1e-14 * t.M.cwiseAbs().maxCoeff());
    CHECK(Eigen::SelfAdjointEigenSolver<Matrix9>(t.M).eigenvalues().minCoeff() > 0.0);
  }
}

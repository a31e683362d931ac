// The optional mass-rate term (partial Mbar / partial t) qdot of the actual plant: zero for
// constant masses, equal to a central difference in t of Mbar(q, t) qdot, nothing from a clamped
// link, in both plant paths (actual() for Simbody, actualAcceleration for the closed form) and in
// Pi, never in the nominal model.
#include "biped/dynamics/biped_dynamics.hpp"
#include "fixtures.hpp"
#include "robot_test_support.hpp"

#include <catch2/catch.hpp>

#include <Eigen/Cholesky>

#include <cmath>
#include <random>

using namespace biped;
using biped::test::relativeError;

namespace {

RobotDescription withRateTerm(MassPolicy policy) {
  RobotDescription robot = loadRobotDescription(defaultRobotPath());
  robot.mass_policy = policy;
  robot.mass_rate_term = true;
  return robot;
}

struct State {
  VectorN q, qdot;
};

State randomState(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  State s{test::paperInitialQ(), VectorN::Zero(9)};
  for (int j = 0; j < 9; ++j) {
    s.q[j] += 0.3 * u(rng);
    s.qdot[j] = 2.0 * u(rng);
  }
  return s;
}

// (Mbar(q, t + h) - Mbar(q, t - h)) / (2 h) qdot.
VectorN centralDifference(const BipedDynamics& dyn, double t, const VectorN& q, const VectorN& qdot) {
  const double h = 1e-4;
  DynamicsTerms plus, minus;
  dyn.actual(t + h, q, qdot, plus);
  dyn.actual(t - h, q, qdot, minus);
  return ((plus.M - minus.M) / (2 * h)) * qdot;
}
VectorN centralDifference(const BipedDynamics& dyn, double t, const State& s) {
  return centralDifference(dyn, t, s.q, s.qdot);
}

}  // namespace

TEST_CASE("a time expression's derivative is accurate to the stated error") {
  const TimeExpression e("1.6*cos(t)");
  for (double t : {0.0, 0.3, 1.0, 2.0, 5.0}) CHECK(std::abs(e.derivative(t) + 1.6 * std::sin(t)) < 1e-11);
  CHECK(TimeExpression(3.0).derivative(1.0) == 0.0);
}

TEST_CASE("with constant masses the mass-rate term is exactly zero and changes nothing") {
  RobotDescription on = withRateTerm(MassPolicy::Error);
  for (auto& l : on.links)
    if (!l.mass_actual_kg.isConstant()) l.mass_actual_kg = TimeExpression(2.5);
  RobotDescription off = on;
  off.mass_rate_term = false;
  const BipedDynamics a(on, Stance::Right, {1.0, 1.0}), b(off, Stance::Right, {1.0, 1.0});
  std::mt19937 rng(5);
  for (double t : {0.3, 1.0, 2.0}) {
    const State s = randomState(rng);
    CHECK(a.massRateTerm(t, s.q, s.qdot) == VectorN::Zero(9));
    DynamicsTerms ta, tb;
    a.actual(t, s.q, s.qdot, ta);
    b.actual(t, s.q, s.qdot, tb);
    CHECK(ta.C == tb.C);
    VectorN qa, qb;
    const VectorN tau = VectorN::Constant(9, 5.0);
    a.actualAcceleration(a.actualInstant(t), s.q, s.qdot, tau, qa);
    b.actualAcceleration(b.actualInstant(t), s.q, s.qdot, tau, qb);
    CHECK(qa == qb);
  }
}

TEST_CASE("the mass-rate term is the time derivative of Mbar times qdot, in every plant path") {
  std::mt19937 rng(11);
  int nonzero = 0;
  for (MassPolicy policy : {MassPolicy::Allow, MassPolicy::Clamp}) {
    const RobotDescription on = withRateTerm(policy);
    RobotDescription off = on;
    off.mass_rate_term = false;
    for (Stance stance : {Stance::Right, Stance::Left}) {
      const BipedDynamics dyn(on, stance, {1.0, 1.0}), plain(off, stance, {1.0, 1.0});
      // t = 2 s: Table 1's m1 < 0, clamped under Clamp (where its rate must vanish), literal under Allow.
      for (double t : {0.3, 0.9, 2.0, 4.0}) {
        const State s = randomState(rng);
        INFO(toString(policy) << ", " << toString(stance) << ", t = " << t);
        const VectorN term = dyn.massRateTerm(t, s.q, s.qdot);
        CHECK(relativeError(term, centralDifference(dyn, t, s)) < 1e-6);
        if (term.cwiseAbs().maxCoeff() > 1e-3) ++nonzero;
        // The literal negative masses of Allow can make Mbar indefinite at these states.
        if (policy == MassPolicy::Allow) continue;
        // Simbody's path (actual, uncertainty) and the closed form's (actualAcceleration) carry it.
        DynamicsTerms act, act_off, nom, nom_off;
        dyn.actual(t, s.q, s.qdot, act);
        plain.actual(t, s.q, s.qdot, act_off);
        CHECK(relativeError(act.C - act_off.C, term) < 1e-9);
        const VectorN tau = VectorN::Constant(9, 7.0);
        VectorN qdd;
        dyn.actualAcceleration(dyn.actualInstant(t), s.q, s.qdot, tau, qdd);
        CHECK(relativeError(qdd, act.M.llt().solve(tau - act.C - act.G - act.F - dyn.disturbance(t))) < 1e-10);
        // Pi closes the nominal equation at the actual acceleration; the nominal model is untouched.
        UncertaintyTerms u;
        dyn.uncertainty(t, s.q, s.qdot, tau, u);
        CHECK(relativeError(u.qdd_actual, qdd) < 1e-10);
        dyn.nominal(s.q, s.qdot, nom);
        plain.nominal(s.q, s.qdot, nom_off);
        CHECK(nom.C == nom_off.C);
        CHECK(nom.M == nom_off.M);
        CHECK(relativeError(VectorN(nom.M * u.qdd_actual + nom.C + nom.G + nom.F + u.Pi), tau) < 1e-10);
      }
    }
  }
  CHECK(nonzero > 10);  // the term is really there
}

TEST_CASE("a clamped link contributes no mass rate") {
  RobotDescription robot = withRateTerm(MassPolicy::Clamp);
  // Only the right toe varies: m1 = 1.6 cos t, clamped to the floor at t = 2 s.
  for (auto& l : robot.links)
    if (l.name != "right_toe") l.mass_actual_kg = TimeExpression(l.mass_nominal_kg);
  const BipedDynamics dyn(robot, Stance::Right, {1.0, 1.0});
  std::mt19937 rng(2);
  const State s = randomState(rng);
  const ActualInstant clamped = dyn.actualInstant(2.0);
  REQUIRE(clamped.masses.clamped_mask != 0);
  CHECK(clamped.mass_rate_kgps == VectorN::Zero(9));
  CHECK(dyn.massRateTerm(2.0, s.q, s.qdot) == VectorN::Zero(9));
  // Unclamped at t = 1 s the same link has a rate, -1.6 sin(1) kg/s.
  const ActualInstant free = dyn.actualInstant(1.0);
  CHECK(free.masses.clamped_mask == 0);
  CHECK(std::abs(free.mass_rate_kgps.sum() + 1.6 * std::sin(1.0)) < 1e-10);
  CHECK(dyn.massRateTerm(1.0, s.q, s.qdot).cwiseAbs().maxCoeff() > 1e-3);
}

TEST_CASE("the mass-rate term of a robot with centres of mass off the link axes") {
  // The generated biped (S and h~ nonzero) with masses varying in time on both legs and the torso:
  // the term is the central difference in t of Mbar qdot in both stances, and the closed-form
  // plant's acceleration carries it.
  RobotDescription robot = parseRobotDescription(test::generatedBipedText(3, true), "generated");
  robot.mass_rate_term = true;
  for (const char* name : {"right_1", "left_2", "torso", "head"})
    robot.links[robot.linkIndex(name)].mass_actual_kg = TimeExpression("4 + 2*sin(3*t)");
  std::mt19937 rng(13);
  for (Stance stance : {Stance::Right, Stance::Left}) {
    const BipedDynamics dyn(robot, stance, {1.0, 1.0});
    REQUIRE(dyn.chain().has_across);
    for (double t : {0.1, 0.8, 2.5}) {
      INFO(toString(stance) << ", t = " << t);
      const test::RobotState s = test::randomState(robot, rng, 0.4, 2.0);
      const VectorN term = dyn.massRateTerm(t, s.q, s.qdot);
      CHECK(term.cwiseAbs().maxCoeff() > 1e-3);
      CHECK(relativeError(term, centralDifference(dyn, t, s.q, s.qdot)) < 1e-6);
      DynamicsTerms act;
      dyn.actual(t, s.q, s.qdot, act);
      const VectorN tau = VectorN::Constant(dyn.dof(), 2.0);
      VectorN qdd;
      dyn.actualAcceleration(dyn.actualInstant(t), s.q, s.qdot, tau, qdd);
      CHECK(relativeError(qdd, act.M.llt().solve(tau - act.C - act.G - act.F - dyn.disturbance(t))) < 1e-10);
    }
  }
}

// The drives' rotor inertia (docs/model.md, "Drives"): gear_ratio^2 rotor_inertia on the joint's
// diagonal entry of M, in the nominal and the actual terms alike (what `biped model` prints), the
// rotor found at its physical joint in either stance, Simbody's rotor bodies on their couplers
// agreeing with the closed form, and the impact map's share of it.
#include "biped/dynamics/biped_dynamics.hpp"
#include "biped/dynamics/impact_map.hpp"
#include "biped/plants/simbody_biped.hpp"
#include "fixtures.hpp"
#include "robot_test_support.hpp"

#include <catch2/catch.hpp>

#include <Eigen/LU>

#include <random>

using namespace biped;
using biped::test::relativeError;

namespace {

RobotDescription withoutRotors(RobotDescription robot) {
  for (JointData& j : robot.joints) j.rotor_inertia_kgm2 = 0.0;
  return robot;
}

RobotDescription generatedBiped() { return parseRobotDescription(test::generatedBipedText(3, true), "generated"); }

// The part of qdot that leaves the swing contact at rest, so that it is the velocity of a motion
// the other stance's tree (pivoting on that contact) describes too.
VectorN swingContactAtRest(const ChainModel& chain, const VectorN& q, const VectorN& qdot) {
  const Jacobian2N j = pointJacobian(chain, chain.swing_contact, q);
  const Eigen::Matrix2d jjt = j * j.transpose();
  return qdot - j.transpose() * jjt.partialPivLu().solve(j * qdot);
}

}  // namespace

TEST_CASE("RABBIT's drives add exactly gear_ratio^2 rotor_inertia to M's actuated diagonal, nominal and actual") {
  const RobotDescription rabbit = loadRobotDescription(rabbitRobotPath());
  const RobotDescription bare = withoutRotors(rabbit);
  std::mt19937 rng(41);
  for (const Stance stance : {Stance::Right, Stance::Left}) {
    // alpha = 1: the actual plant carries its 2 kg payload; the rotors are in both terms.
    const BipedDynamics with(rabbit, stance, {1.0, 1.0}), without(bare, stance, {1.0, 1.0});
    MatrixN expected = MatrixN::Zero(5, 5);
    for (int j = 1; j < 5; ++j) expected(j, j) = 50.0 * 50.0 * 3.32e-4;  // 0.83 kg m^2, rabbit.toml
    for (int k = 0; k < 10; ++k) {
      const test::RobotState s = test::randomState(rabbit, rng, 0.5, 3.0);
      INFO(toString(stance) << " state " << k);
      DynamicsTerms a(5), b(5), a_actual(5), b_actual(5);
      with.nominal(s.q, s.qdot, a);
      without.nominal(s.q, s.qdot, b);
      with.actual(0.7, s.q, s.qdot, a_actual);
      without.actual(0.7, s.q, s.qdot, b_actual);
      CHECK((a.M - b.M - expected).cwiseAbs().maxCoeff() < 1e-12);
      CHECK((a_actual.M - b_actual.M - expected).cwiseAbs().maxCoeff() < 1e-12);
      CHECK(a.C == b.C);  // constant inertias: no velocity terms
      CHECK(a.G == b.G);
      CHECK(a_actual.C == b_actual.C);
      CHECK(a_actual.M != a.M);  // the payload is there too
      const double rotors = 0.5 * s.qdot.dot(expected * s.qdot);
      CHECK(with.kineticEnergy(s.q, s.qdot) - without.kineticEnergy(s.q, s.qdot) == Approx(rotors).epsilon(1e-12));
      CHECK(with.kineticEnergy(s.q, s.qdot) == Approx(0.5 * s.qdot.dot(a.M * s.qdot)).epsilon(1e-12));
    }
  }
}

TEST_CASE("a rotor sits at its physical joint: the other stance's tree finds it there") {
  // RABBIT with a heavier rotor at the left knee: in the left stance that knee is the stance knee.
  RobotDescription rabbit = loadRobotDescription(rabbitRobotPath());
  const int left_knee = rabbit.jointIndex("swing_knee"), right_knee = rabbit.jointIndex("stance_knee");
  rabbit.joints[left_knee].rotor_inertia_kgm2 = 5e-4;
  const ChainModel right = buildChainModel(rabbit, Stance::Right), left = buildChainModel(rabbit, Stance::Left);
  CHECK(right.armature_kgm2[left_knee] == 50.0 * 50.0 * 5e-4);
  CHECK(left.armature_kgm2[right_knee] == 50.0 * 50.0 * 5e-4);
  CHECK(left.armature_kgm2[left_knee] == 50.0 * 50.0 * 3.32e-4);
  CHECK(right.armature_kgm2[0] == 0.0);
  CHECK(left.armature_kgm2[0] == 0.0);
  // The kinetic energy of one motion is the same read from either contact (the new pivot at rest):
  // with the legs' rotors different, only if each rotor follows its physical joint.
  std::mt19937 rng(8);
  for (const RobotDescription& robot : {rabbit, generatedBiped()}) {
    for (const Stance from : {Stance::Right, Stance::Left}) {
      const ChainModel a = buildChainModel(robot, from), b = buildChainModel(robot, otherStance(from));
      for (int k = 0; k < 5; ++k) {
        test::RobotState s = test::randomState(robot, rng, 0.4, 2.0);
        s.qdot = swingContactAtRest(a, s.q, s.qdot);
        VectorN q2, qdot2;
        exchangeStance(a, s.q, s.qdot, q2, qdot2);
        INFO(robot.name << " from " << toString(from) << ", state " << k);
        // The nominal masses are mirror images: only the rotors can tell the trees apart.
        CHECK(chainKineticEnergy(b, b.mass_nominal_kg, q2, qdot2) ==
              Approx(chainKineticEnergy(a, a.mass_nominal_kg, s.q, s.qdot)).epsilon(1e-12));
      }
    }
  }
}

TEST_CASE("Simbody's rotors on their couplers: M, C, G, energies and accelerations are the closed form's") {
  std::mt19937 rng(23);
  for (const RobotDescription& robot : {loadRobotDescription(rabbitRobotPath()), generatedBiped()}) {
    const int n = robot.dof();
    for (const Stance stance : {Stance::Right, Stance::Left}) {
      SimbodyBiped model(robot, stance, {1.0, 1.0});
      const ChainModel& chain = model.dynamics().chain();
      const int rotors = static_cast<int>((chain.armature_kgm2.array() > 0.0).count());
      REQUIRE(rotors >= 4);
      double worst = 0.0;
      for (int k = 0; k < 10; ++k) {
        const test::RobotState s = test::randomState(robot, rng, 0.5, 3.0);
        INFO(robot.name << " " << toString(stance) << " state " << k);
        SimTK::State st = model.makeState(s.q, s.qdot, 0.4);
        // One Pin per rotor after the robot's n, set on its constraint; the robot's coordinates
        // are what the plant reports.
        CHECK(st.getNQ() == n + rotors);
        CHECK(model.q(st) == s.q);
        CHECK(model.qdot(st) == s.qdot);
        model.system().realize(st, SimTK::Stage::Velocity);
        CHECK(st.getQErr().normInf() < 1e-15);
        CHECK(st.getUErr().normInf() < 1e-15);
        DynamicsTerms closed(n);
        model.dynamics().nominal(s.q, s.qdot, closed);
        const double e_m = relativeError(model.massMatrix(st), closed.M);
        const double e_c = relativeError(model.coriolis(st), closed.C);
        const double e_g = relativeError(model.gravity(st), closed.G);
        const double e_t = std::abs(model.kineticEnergy(st) / model.dynamics().kineticEnergy(s.q, s.qdot) - 1.0);
        const double e_v = std::abs(model.potentialEnergy(st) - model.dynamics().potentialEnergy(s.q)) /
                           std::abs(model.dynamics().potentialEnergy(s.q));
        // The plant: Simbody's constrained forward dynamics with the actual plant force against
        // the closed form's actual acceleration (payload, mass-varying links, disturbance).
        VectorN tau(n);
        for (int j = 0; j < n; ++j) tau[j] = j == 0 ? 0.0 : 20.0 * std::sin(1.7 * j + k);
        model.setTorque(st, tau);
        UncertaintyTerms u;
        model.dynamics().uncertainty(st.getTime(), s.q, s.qdot, tau, u);
        const double e_a = relativeError(model.accelerations(st), u.qdd_actual);
        CHECK(e_m < 1e-12);
        CHECK(e_c < 1e-12);
        CHECK(e_g < 1e-12);
        CHECK(e_t < 1e-12);
        CHECK(e_v < 1e-12);
        CHECK(e_a < 1e-12);
        worst = std::max({worst, e_m, e_c, e_g, e_t, e_v, e_a});
      }
      INFO(robot.name << " " << toString(stance) << ": worst relative difference " << worst);
      CHECK(worst < 1e-12);
    }
  }
}

TEST_CASE("the impact map: a drive whose reflected inertia dwarfs the links lands the robot as one rigid body") {
  // With the rotors' inertia on the joint coordinates, an impulse at the swing contact turns the
  // joints less; as it grows without bound the joints keep their rates and only the whole robot's
  // rotation about the new contact (q0) and the base change. Without it they jump. The links'
  // angular momentum about the contact is conserved either way (test_impact_map.cpp).
  RobotDescription stiff = loadRobotDescription(rabbitRobotPath());
  for (JointData& j : stiff.joints) j.gear_ratio = j.actuated ? 5e4 : 1.0;  // 8.3e5 kg m^2 reflected
  const RobotDescription bare = withoutRotors(stiff);
  std::mt19937 rng(2);
  for (const Stance stance : {Stance::Right, Stance::Left}) {
    const ChainModel rigid = buildChainModel(stiff, stance), free = buildChainModel(bare, stance);
    for (int k = 0; k < 5; ++k) {
      const test::RobotState s = test::randomState(stiff, rng, 0.4, 2.0);
      INFO(toString(stance) << " state " << k);
      const ImpactResult r = touchdownImpact(rigid, rigid.mass_nominal_kg, s.q, s.qdot);
      const ImpactResult f = touchdownImpact(free, free.mass_nominal_kg, s.q, s.qdot);
      const double scale = s.qdot.tail(4).cwiseAbs().maxCoeff();
      CHECK((r.qdot_plus - s.qdot).tail(4).cwiseAbs().maxCoeff() < 1e-4 * scale);
      CHECK((f.qdot_plus - s.qdot).tail(4).cwiseAbs().maxCoeff() > 1e-2 * scale);
      const Point2 tip = forwardKinematics(rigid, s.q).swing_contact;
      CHECK(angularMomentumAbout(rigid, rigid.mass_nominal_kg, s.q, r.qdot_plus, r.base_velocity, tip) ==
            Approx(angularMomentumAbout(rigid, rigid.mass_nominal_kg, s.q, s.qdot, Point2::Zero(), tip)).epsilon(1e-9));
    }
  }
}

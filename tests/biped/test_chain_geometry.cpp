// Conventions: the paper's initial vector is the upright posture of conventions.md; the
// relabelling at a stance exchange; Simbody's mobilizer angles are the paper's q.
#include "biped/dynamics/biped_dynamics.hpp"
#include "biped/model/chain_geometry.hpp"
#include "biped/plants/simbody_biped.hpp"
#include "fixtures.hpp"

#include <catch2/catch.hpp>

#include <random>

using namespace biped;

TEST_CASE("the paper's initial vector is the upright posture of conventions.md") {
  // conventions.md, "The paper's initial vector is the upright stance".
  const double table[kPoints][2] = {{0.0000, 0.0000},   {-0.0368, 0.1012}, {-0.0868, 0.1012}, {-0.0872, 0.6032},
                                    {-0.0876, 1.0342},  {-0.0876, 1.0342}, {-0.0872, 0.6032}, {-0.0868, 0.1012},
                                    {-0.0368, 0.1012},  {0.0000, 0.0000}};
  const RobotDescription robot = loadRobotDescription(defaultRobotPath());
  for (Stance stance : {Stance::Right, Stance::Left}) {
    const Posture p = forwardKinematics(buildChainModel(robot, stance), test::paperInitialQ());
    for (int j = 0; j < kPoints; ++j) {
      INFO("point " << j);
      CHECK(std::abs(p.points[j].x() - table[j][0]) < 1e-3);
      CHECK(std::abs(p.points[j].y() - table[j][1]) < 1e-3);
    }
  }
}

TEST_CASE("Simbody's bodies sit where the closed-form kinematics puts them") {
  // Checks the mobilizer frame choices: each Pin angle is the paper's q_i.
  const RobotDescription robot = loadRobotDescription(defaultRobotPath());
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> noise(-0.8, 0.8);
  for (Stance stance : {Stance::Right, Stance::Left}) {
    SimbodyBiped model(robot, stance, {0, 0});
    for (int trial = 0; trial < 10; ++trial) {
      Vector9 q = test::paperInitialQ();
      for (int i = 0; i < kDof; ++i) q[i] += noise(rng);
      SimTK::State s = model.makeState(q, Vector9::Zero());
      model.system().realize(s, SimTK::Stage::Position);
      const Posture p = model.dynamics().posture(q);
      const Vector9 phi = absoluteAngles(q);
      for (int i = 0; i < kLinks; ++i) {
        const auto& body = model.matter().getMobilizedBody(SimTK::MobilizedBodyIndex(i + 1));
        const SimTK::Vec3 origin = body.getBodyOriginLocation(s);
        CHECK((Point2(origin[0], origin[1]) - p.points[i]).norm() < 1e-12);
        const SimTK::Vec3 com = body.findMassCenterLocationInGround(s);
        CHECK((Point2(com[0], com[1]) - p.com[i]).norm() < 1e-12);
        const SimTK::Vec3 x_axis = body.getBodyRotation(s).x();
        CHECK(std::abs(std::atan2(x_axis[1], x_axis[0]) - wrapAngle(phi[i])) < 1e-12);
      }
    }
  }
}

TEST_CASE("stance exchange: twice is the identity and the point set is preserved") {
  const RobotDescription robot = loadRobotDescription(defaultRobotPath());
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> noise(-0.6, 0.6);
  for (int trial = 0; trial < 50; ++trial) {
    Vector9 q = test::paperInitialQ(), qdot;
    for (int i = 0; i < kDof; ++i) {
      q[i] += noise(rng);
      qdot[i] = 3 * noise(rng);
    }
    q[0] = wrapAngle(q[0]);
    Vector9 q1, qd1, q2, qd2;
    exchangeStance(q, qdot, q1, qd1);
    exchangeStance(q1, qd1, q2, qd2);
    CHECK((q2 - q).cwiseAbs().maxCoeff() < 1e-12);
    CHECK((qd2 - qdot).cwiseAbs().maxCoeff() < 1e-12);

    const Stance old_stance = trial % 2 ? Stance::Left : Stance::Right;
    const Posture before = forwardKinematics(buildChainModel(robot, old_stance), q);
    const Posture after = forwardKinematics(buildChainModel(robot, otherStance(old_stance)), q1);
    const Point2 shift = before.points[kSwingToeTip];  // the new pivot, in the old frame
    for (int j = 0; j < kPoints; ++j) {
      // Points read from the other end: new j is old 9 - j, hip points 4 and 5 coincide.
      CHECK((after.points[j] + shift - before.points[kPoints - 1 - j]).norm() < 1e-12);
    }
    // The same physical link keeps its centre of mass (chain position p <-> 8 - p).
    for (int i = 0; i < kLinks; ++i) CHECK((after.com[i] + shift - before.com[kLinks - 1 - i]).norm() < 1e-12);
    // Velocities are relative to the new pivot: v_new(hip) = v_old(hip) - v_old(old swing tip).
    const auto chain_old = buildChainModel(robot, old_stance);
    const auto chain_new = buildChainModel(robot, otherStance(old_stance));
    const Point2 v_hip_old = pointJacobian(chain_old.point_coeff.row(4), q) * qdot;
    const Point2 v_tip_old = pointJacobian(chain_old.point_coeff.row(kSwingToeTip), q) * qdot;
    const Point2 v_hip_new = pointJacobian(chain_new.point_coeff.row(4), q1) * qd1;
    CHECK((v_hip_new + v_tip_old - v_hip_old).norm() < 1e-10);  // relative to the moving pivot
  }
}

TEST_CASE("the structured products with the angle map equal the dense ones") {
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  Vector9 x, v;
  Matrix9 m;
  for (int i = 0; i < kDof; ++i) {
    x[i] = u(rng);
    v[i] = u(rng);
    for (int j = 0; j < kDof; ++j) m(i, j) = u(rng);
  }
  const Matrix9& a = angleMap();
  CHECK(biped::test::relativeError(angleMapTimes(x), Vector9(a * x)) < 1e-14);
  CHECK(biped::test::relativeError(angleMapTransposeTimes(v), Vector9(a.transpose() * v)) < 1e-14);
  Matrix9 congruence;
  angleMapCongruence(m, congruence);
  CHECK(biped::test::relativeError(congruence, Matrix9(a.transpose() * m * a)) < 1e-14);
}

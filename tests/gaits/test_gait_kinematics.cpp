// The plan's geometry, checked with the chain's own forward kinematics as the independent
// referee: the inverse kinematics reproduces the planned Cartesian points, the swing toe tip
// clears the ground and lands at rest on the next pivot, knees never hyperextend, joints stay in
// their documented limits, and the relabelling at a stance exchange describes the same posture.
#include "gait_test_support.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace biped;
using namespace biped::gaits;

TEST_CASE("inverse kinematics reproduces the planned Cartesian points to 1e-9 m") {
  for (const std::string& name : gait_test::patterns()) {
    const auto gait = gait_test::make(name);
    double worst = 0.0, worst_torso = 0.0;
    for (int k = 0; k < gait->stepCount(); ++k) {
      const ChainModel chain = gait_test::chainFor(gait->stance(k));
      for (double s : gait_test::stepGrid(*gait, k)) {
        const GaitSample g = gait->sample(k, s);
        const CartesianSample c = gait->cartesian(k, s);
        const Posture p = forwardKinematics(chain, g.q_d);
        const Point2 pivot = gait->pivot(k);
        CHECK((c.pivot - pivot).norm() == 0.0);
        worst = std::max({worst, (p.joint[2] + pivot - c.stance_ankle).norm(), (p.joint[4] + pivot - c.hip).norm(),
                          (p.joint[5] + pivot - c.hip).norm(), (p.joint[7] + pivot - c.swing_ankle).norm(),
                          (p.swing_contact + pivot - c.swing_toe_tip).norm()});
        worst_torso = std::max(worst_torso, std::abs(wrapAngle(absoluteAngles(chain, g.q_d)[4] - c.torso_angle)));
      }
    }
    INFO(name << ": worst point error " << worst << " m, torso " << worst_torso << " rad");
    CHECK(worst < 1e-9);
    CHECK(worst_torso < 1e-9);
  }
}

TEST_CASE("the swing toe tip clears the ground, reaches the clearance at mid swing and lands at rest on the next pivot") {
  const double clearance = 0.03;
  for (const std::string& name : gait_test::patterns()) {
    const auto gait = gait_test::make(name, {{"swing_clearance", "0.03"}});
    for (int k = 0; k < gait->stepCount(); ++k) {
      INFO(name << ", step " << k);
      const ChainModel chain = gait_test::chainFor(gait->stance(k));
      double lowest = 1e9;
      for (double s : gait_test::stepGrid(*gait, k, 400)) {
        const Posture p = forwardKinematics(chain, gait->sample(k, s).q_d);
        lowest = std::min(lowest, p.swing_contact.y());
        // No other point of the swing foot dips below the ground either.
        lowest = std::min({lowest, p.joint[7].y(), p.joint[8].y()});
      }
      CHECK(lowest >= -1e-12);
      const double T = gait->stepDuration(k);
      const GaitSample mid = gait->sample(k, 0.5 * T);
      CHECK(forwardKinematics(chain, mid.q_d).swing_contact.y() >= clearance - 1e-12);

      // Touchdown: the toe tip is on the next pivot, and its velocity J(q) qdot is zero.
      const GaitSample touchdown = gait->sample(k, T);
      const Point2 tip = forwardKinematics(chain, touchdown.q_d).swing_contact + gait->pivot(k);
      CHECK((tip - gait->pivot(k + 1)).norm() < 1e-12);
      const Point2 tip_velocity = pointJacobian(chain, chain.swing_contact, touchdown.q_d) * touchdown.qdot_d;
      CHECK(tip_velocity.norm() < 1e-12);
      // Liftoff too: the swing foot leaves the ground from rest.
      const GaitSample liftoff = gait->sample(k, 0.0);
      CHECK((pointJacobian(chain, chain.swing_contact, liftoff.q_d) * liftoff.qdot_d).norm() < 1e-12);
    }
  }
}

TEST_CASE("with a landing speed the swing toe tip crosses the ground moving down at the planned time") {
  const double v = 0.07;  // m/s
  for (const std::string& name : gait_test::patterns()) {
    const auto gait = gait_test::make(name, {{"landing_speed", "0.07"}});
    for (int k = 0; k < gait->stepCount(); ++k) {
      INFO(name << ", step " << k);
      const ChainModel chain = gait_test::chainFor(gait->stance(k));
      const double T = gait->stepDuration(k);
      // Above the ground between liftoff and the planned touchdown (the landing cannot dip early).
      double lowest = 1e9;
      for (double s : gait_test::stepGrid(*gait, k, 400))
        if (s > 0.0 && s < T) lowest = std::min(lowest, forwardKinematics(chain, gait->sample(k, s).q_d).swing_contact.y());
      CHECK(lowest > 0.0);
      // At the planned time: on the next pivot, moving straight down at v.
      const GaitSample touchdown = gait->sample(k, T);
      const Point2 tip = forwardKinematics(chain, touchdown.q_d).swing_contact + gait->pivot(k);
      CHECK((tip - gait->pivot(k + 1)).norm() < 1e-12);
      const Point2 velocity = pointJacobian(chain, chain.swing_contact, touchdown.q_d) * touchdown.qdot_d;
      CHECK(velocity.y() == Approx(-v).epsilon(1e-9));
      CHECK(std::abs(velocity.x()) < 1e-12);
      // A late touchdown: the posture is held, only the toe tip keeps going down at v.
      const double late = 0.02;
      const GaitSample after = gait->sample(k, T + late);
      const Posture held = forwardKinematics(chain, after.q_d);
      CHECK(held.swing_contact.y() == Approx(-v * late).epsilon(1e-9));
      CHECK((held.joint[4] - forwardKinematics(chain, touchdown.q_d).joint[4]).norm() < 1e-12);  // hip
      const Point2 late_velocity = pointJacobian(chain, chain.swing_contact, after.q_d) * after.qdot_d;
      CHECK(late_velocity.y() == Approx(-v).epsilon(1e-9));
      CHECK(std::abs(late_velocity.x()) < 1e-12);
      CHECK(std::abs(after.qdot_d[1]) + std::abs(after.qdot_d[2]) + std::abs(after.qdot_d[3]) == 0.0);  // stance leg still
    }
  }
}

TEST_CASE("knees never hyperextend and every joint stays inside the documented planning limits") {
  const JointLimits& limits = planningJointLimits();
  for (const std::string& name : gait_test::patterns()) {
    for (const std::map<std::string, std::string>& overrides :
         std::vector<std::map<std::string, std::string>>{{}, {{"step_length", "0.45"}, {"hip_height", "0.95"}},
                                                         {{"torso_pitch", "0.2"}, {"swing_clearance", "0.08"}}}) {
      const auto gait = gait_test::make(name, overrides);
      for (int k = 0; k < gait->stepCount(); ++k) {
        for (double s : gait_test::stepGrid(*gait, k, 200)) {
          const VectorN q = gait->sample(k, s).q_d;
          INFO(name << ", step " << k << ", s = " << s);
          REQUIRE(q.size() == kPlannedDof);
          CHECK(q[3] >= 0.0);   // stance knee: counter-clockwise thigh-from-shank, 0 = straight
          CHECK(q[6] <= 0.0);   // swing knee: the same physical flexion reads negative from the hip
          CHECK((q - limits.lower).minCoeff() >= 0.0);
          CHECK((limits.upper - q).minCoeff() >= 0.0);
        }
      }
    }
  }
}

TEST_CASE("the hip never moves backwards and the walking parameters take effect") {
  const auto gait = gait_test::make("steady", {{"hip_height", "0.98"}, {"torso_pitch", "0.1"}, {"hip_bob", "0.0"}});
  for (int k = 0; k < gait->stepCount(); ++k)
    for (double s : gait_test::stepGrid(*gait, k)) CHECK(gait->cartesian(k, s).hip_velocity.x() >= -1e-12);
  for (int k = 1; k < gait->stepCount(); ++k) {
    const CartesianSample c = gait->cartesian(k, 0.0);
    CHECK(c.hip.y() == Approx(0.98).margin(1e-12));
    CHECK(c.torso_angle == Approx(M_PI / 2 - 0.1).margin(1e-12));
    // The stance foot keeps its posture: q0 and q1 are the planned stance-foot angles.
    const GaitSample g = gait->sample(k, 0.3);
    CHECK(g.q_d[0] == Approx(1.92).margin(1e-12));
    CHECK(g.q_d[1] == Approx(1.92).margin(1e-12));
  }
}

TEST_CASE("relabelling twice is the identity and describes the same posture from the other toe tip") {
  for (const std::string& name : gait_test::patterns()) {
    const auto gait = gait_test::make(name);
    for (int k = 0; k < gait->stepCount(); ++k) {
      for (double s : {0.0, 0.37 * gait->stepDuration(k), gait->stepDuration(k)}) {
        INFO(name << ", step " << k << ", s = " << s);
        const GaitSample g = gait->sample(k, s);
        const ChainModel chain = gait_test::chainFor(g.stance);
        const ChainModel other = gait_test::chainFor(otherStance(g.stance));
        VectorN q1, qd1, q2, qd2;
        exchangeStance(chain, g.q_d, g.qdot_d, q1, qd1);
        exchangeStance(other, q1, qd1, q2, qd2);
        REQUIRE(q2.size() == kPlannedDof);
        for (int j = 0; j < kPlannedDof; ++j) {
          CHECK(std::abs(wrapAngle(q2[j] - g.q_d[j])) < 1e-12);
          CHECK(std::abs(qd2[j] - g.qdot_d[j]) < 1e-12);
        }
        // Same point set, read from the other end of the chain and shifted to the new pivot: the
        // joints 0..8 and the swing toe tip in reverse order (the new pivot is the old swing toe
        // tip, the new joint j the old joint 9 - j), the head (the torso's far end) in place.
        const Posture before = forwardKinematics(chain, g.q_d);
        const Posture after = forwardKinematics(other, q1);
        const auto point = [](const Posture& p, int j) { return j < kPlannedDof ? p.joint[j] : p.swing_contact; };
        const Point2 new_pivot = before.swing_contact;
        for (int j = 0; j <= kPlannedDof; ++j)
          CHECK((point(after, j) + new_pivot - point(before, kPlannedDof - j)).norm() < 1e-12);
        CHECK((after.end[4] + new_pivot - before.end[4]).norm() < 1e-12);
      }
    }
  }
}

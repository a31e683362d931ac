// The joint reference itself: where it starts and ends, exact derivatives, continuity across
// the stance exchanges, behaviour after a late touchdown, and no allocation per sample.
#include "gait_test_support.hpp"
#include "support/allocation_counter.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

using namespace biped;
using namespace biped::gaits;

namespace {

double angleDifference(double a, double b) { return wrapAngle(a - b); }

}  // namespace

TEST_CASE("both patterns start at the paper's upright vector at rest and end at rest") {
  for (const std::string& name : gait_test::patterns()) {
    INFO(name);
    const auto gait = gait_test::make(name);
    CHECK(gait->stepCount() >= 4);
    const GaitSample start = gait->at(0.0);
    CHECK(start.step == 0);
    CHECK(start.phase == 0.0);
    REQUIRE(start.q_d.size() == 9);
    REQUIRE(start.qdot_d.size() == 9);
    REQUIRE(start.qddot_d.size() == 9);
    for (int j = 0; j < 9; ++j) {
      INFO("joint " << j);
      CHECK(std::abs(start.q_d[j] - gait_test::paperInitialVector()[j]) < 1e-12);
      CHECK(std::abs(start.qdot_d[j]) < 1e-12);
      CHECK(std::abs(start.qddot_d[j]) < 1e-12);
    }
    const int last = gait->stepCount() - 1;
    const GaitSample end = gait->sample(last, gait->stepDuration(last));
    CHECK(end.phase == 1.0);
    CHECK(end.qdot_d.cwiseAbs().maxCoeff() < 1e-12);
    CHECK(end.qddot_d.cwiseAbs().maxCoeff() < 1e-12);
    CHECK(gait->duration() == Approx(gait->stepCount() * gait->stepDuration(0)));
  }
}

TEST_CASE("the derivatives agree with central finite differences of the reference") {
  const double h = 2e-6;  // s: truncation h^2 q^(4)/6 and rounding eps q/h both well below 1e-6
  for (const std::string& name : gait_test::patterns()) {
    const auto gait = gait_test::make(name);
    double worst_velocity = 0.0, worst_acceleration = 0.0;
    for (int k = 0; k < gait->stepCount(); ++k) {
      for (double s : gait_test::stepGrid(*gait, k, 61)) {
        s = std::clamp(s, h, gait->stepDuration(k) - h);  // stay inside the step: no stance change
        const GaitSample mid = gait->sample(k, s);
        const GaitSample before = gait->sample(k, s - h);
        const GaitSample after = gait->sample(k, s + h);
        REQUIRE(mid.q_d.size() == kPlannedDof);
        for (int j = 0; j < kPlannedDof; ++j) {
          const double fd_velocity = angleDifference(after.q_d[j], before.q_d[j]) / (2 * h);
          const double fd_acceleration = (after.qdot_d[j] - before.qdot_d[j]) / (2 * h);
          worst_velocity = std::max(worst_velocity, std::abs(fd_velocity - mid.qdot_d[j]) / std::max(1.0, std::abs(mid.qdot_d[j])));
          worst_acceleration = std::max(worst_acceleration, std::abs(fd_acceleration - mid.qddot_d[j]) /
                                                                std::max(1.0, std::abs(mid.qddot_d[j])));
        }
      }
    }
    INFO(name << ": worst velocity error " << worst_velocity << ", worst acceleration error " << worst_acceleration);
    CHECK(worst_velocity < 1e-6);
    CHECK(worst_acceleration < 1e-6);
  }
}

TEST_CASE("q_d, qdot_d and qddot_d are continuous across every step boundary once relabelled") {
  for (const std::string& name : gait_test::patterns()) {
    const auto gait = gait_test::make(name);
    for (int k = 0; k + 1 < gait->stepCount(); ++k) {
      INFO(name << ", boundary after step " << k);
      const GaitSample end = gait->sample(k, gait->stepDuration(k));
      const GaitSample next = gait->sample(k + 1, 0.0);
      CHECK(next.stance == otherStance(end.stance));
      const ChainModel chain = gait_test::chainFor(end.stance);
      VectorN q_relabelled, qdot_relabelled, unused, qddot_relabelled;
      exchangeStance(chain, end.q_d, end.qdot_d, q_relabelled, qdot_relabelled);
      // The relabelling is linear in the rates, so accelerations map like velocities.
      exchangeStance(chain, end.q_d, end.qddot_d, unused, qddot_relabelled);
      REQUIRE(next.q_d.size() == kPlannedDof);
      REQUIRE(q_relabelled.size() == kPlannedDof);
      for (int j = 0; j < kPlannedDof; ++j) {
        INFO("joint " << j);
        CHECK(std::abs(angleDifference(q_relabelled[j], next.q_d[j])) < 1e-9);
        CHECK(std::abs(qdot_relabelled[j] - next.qdot_d[j]) < 1e-9);
        CHECK(std::abs(qddot_relabelled[j] - next.qddot_d[j]) < 1e-9);
      }
      // The nominal schedule switches to the new step exactly at the boundary.
      const double t = gait->stepStartTime(k + 1);
      CHECK(gait->at(t).step == k + 1);
      CHECK(gait->at(t - 1e-9).step == k);
    }
  }
}

TEST_CASE("after a late touchdown the reference holds the touchdown posture at rest") {
  const auto gait = gait_test::make("steady");
  const double T = gait->stepDuration(1);
  const GaitSample at_end = gait->sample(1, T);
  const GaitSample late = gait->sample(1, T + 0.1);
  CHECK((late.q_d - at_end.q_d).cwiseAbs().maxCoeff() == 0.0);
  CHECK(late.qdot_d.cwiseAbs().maxCoeff() == 0.0);
  CHECK(late.qddot_d.cwiseAbs().maxCoeff() == 0.0);
  CHECK(late.phase == 1.0);
  CHECK(at_end.qdot_d.cwiseAbs().maxCoeff() > 0.01);  // the plan itself is still moving there
}

TEST_CASE("sampling the reference does not allocate") {
  const auto gait = gait_test::make("steady");
  const double duration = gait->duration();
  double sink = 0.0;
  const long before = biped::test::heapAllocations();
  for (int i = 0; i < 2000; ++i) {
    const double t = duration * i / 1999.0;
    sink += gait->at(t).qddot_d.sum();
    sink += gait->cartesian(gait->stepAt(t), 0.1).hip.x();
  }
  const long after = biped::test::heapAllocations();
  CHECK(std::isfinite(sink));
  CHECK(after == before);
  // Nor does `hold`, on any robot.
  for (const RobotDescription* robot : gait_test::shippedRobots()) {
    INFO(robot->name);
    const auto hold = gait_test::registryFor(*robot).create("hold", {{"duration", "2"}});
    const long hold_before = biped::test::heapAllocations();
    for (int i = 0; i < 2000; ++i) {
      const double t = 2.0 * i / 1999.0;
      sink += hold->at(t).q_d.sum();
      sink += hold->cartesian(hold->stepAt(t), t).hip.x();
    }
    CHECK(std::isfinite(sink));
    CHECK(biped::test::heapAllocations() == hold_before);
  }
}

// The orbit of a gait on the actual robot (gaits/frozen_mass_orbits.hpp): at alpha = 0 every
// frozen orbit is the design's own, in either stance; under uncertainty the orbit moves with the
// masses, and the worst of the orbits names the limits exceeded. On the shipped nine-link gait it
// records the finding of docs/gaits.md: up to the paper's alpha = 1 the torques stay within the
// robot's limits and the ground force inside the 0.6 cone, but from alpha = 0.25 the old stance
// toe no longer leaves the ground at the impact.
#include "gaits/frozen_mass_orbits.hpp"
#include "gaits/gait_optimizer.hpp"
#include "gaits/periodic_gait_file.hpp"
#include "gait_test_support.hpp"

#include <catch2/catch.hpp>

using namespace biped;

namespace {

gaits::PeriodicGaitDesign shippedNineLinkGait(const RobotDescription& robot) {
  return gaits::readGaitFile(std::string(BIPED_SOURCE_DIR) + "/gaits/periodic/nine_link.toml", robot);
}

std::vector<double> instants(int count) {
  std::vector<double> t;
  for (int k = 0; k < count; ++k) t.push_back(2.0 * M_PI * k / count);
  return t;
}

}  // namespace

TEST_CASE("frozen-mass orbits: at alpha = 0 each is the design's own orbit, in either stance") {
  RobotDescription robot = gait_test::robot();
  const gaits::PeriodicGaitDesign design = shippedNineLinkGait(robot);
  const gaits::OrbitSummary own = gaits::checkOrbit(robot, design, 240);
  const std::vector<gaits::FrozenMassOrbit> orbits = gaits::frozenMassOrbits(robot, design, {0.0, 0.0}, instants(3), 240);
  REQUIRE(orbits.size() == 6);
  for (const gaits::FrozenMassOrbit& o : orbits) {
    INFO(toString(o.stance) << " stance, t = " << o.t_s);
    CHECK(o.orbit.multiplier == Approx(own.multiplier).epsilon(1e-12));
    CHECK(o.orbit.step_period_s == Approx(own.step_period_s).epsilon(1e-12));
    CHECK(o.orbit.old_contact_lift_mps == Approx(own.old_contact_lift_mps).epsilon(1e-9));
    for (std::size_t j = 1; j < own.peak_torque_Nm.size(); ++j)
      CHECK(o.orbit.peak_torque_Nm[j] == Approx(own.peak_torque_Nm[j]).epsilon(1e-9));
  }
  const gaits::FrozenMassWorst w = gaits::worstOf(robot, orbits, 0.6);
  CHECK(w.exceeded.empty());
  CHECK(w.min_old_contact_lift_mps == Approx(own.old_contact_lift_mps).epsilon(1e-9));
}

TEST_CASE("frozen-mass orbits of the shipped nine-link gait: within the torque limits to alpha = 1, the lift-off binds") {
  RobotDescription robot = gait_test::robot();
  robot.mass_policy = MassPolicy::Clamp;  // Table 1's stance shank is 0 kg at t = 0
  const gaits::PeriodicGaitDesign design = shippedNineLinkGait(robot);
  const auto worst = [&](double alpha) {
    return gaits::worstOf(robot, gaits::frozenMassOrbits(robot, design, {alpha, 1.0}, instants(16), 240), 0.6);
  };
  // Measured (16 instants, 240 intervals): at 0.1 the stance knee at 0.727 of its limit, friction
  // ratio 0.330, lift-off 0.86 mm/s; at 1: 0.906, 0.349 (0.372 at the impact), -2.6 mm/s.
  const gaits::FrozenMassWorst mild = worst(0.1);
  CHECK(mild.exceeded.empty());
  CHECK(mild.min_old_contact_lift_mps > 0.0);
  const gaits::FrozenMassWorst paper = worst(1.0);
  for (std::size_t j = 1; j < paper.torque_share.size(); ++j) CHECK(paper.torque_share[j] < 1.0);
  CHECK(paper.peak_friction_ratio < 0.6);
  CHECK(paper.impulse_friction_ratio < 0.6);
  CHECK(paper.min_normal_force_N > 0.0);
  CHECK(paper.max_multiplier < 1.0);
  CHECK(paper.min_old_contact_lift_mps < 0.0);
  REQUIRE(paper.exceeded.size() == 1);
  CHECK_THAT(paper.exceeded[0], Catch::StartsWith("the old stance contact's lift-off"));
}

// Hybrid events located inside the control interval (experiments/engine/event_location.hpp): on
// the shipped walks of both robots every touchdown is applied with the swing contact at the
// ground, angular momentum about it is conserved through the impact as the rigid-impact model
// says, and the closed form and Simbody find the same instants; a fall and a slip end the run at
// the instant the limit is reached, recorded as the last row; touchdown_control says what acts
// between a touchdown and the next control sample.
#include "biped/dynamics/impact_map.hpp"
#include "experiment_test_support.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <optional>

using namespace biped;

namespace {

struct WalkRun {
  PreparedRun prepared;
  SimulationResult result;
};

WalkRun walk(const std::string& file, const std::vector<std::pair<std::string, std::string>>& settings) {
  Scenario s = loadScenario(std::string(BIPED_SOURCE_DIR) + "/experiments/scenarios/" + file);
  for (const auto& [k, v] : settings) applyScenarioSetting(s, k, v);
  WalkRun w{experiment_test::session().prepare(s), {}};
  const PreparedRun& p = w.prepared;
  w.result = simulateClosedLoop(p.robot, p.levels, *p.gait, *p.controller, p.simulation);
  return w;
}

// The records at one instant of one step (the rows before and after an impact share the instant).
std::optional<SampleRecord> recordAt(const SimulationResult& r, int step, double t) {
  for (const SampleRecord& s : r.records)
    if (s.step == step && s.t == t) return s;
  return std::nullopt;
}

bool onGrid(double t, double h) { return std::abs(t / h - std::round(t / h)) < 1e-6; }

}  // namespace

TEST_CASE("touchdowns are located: the swing contact at the ground, angular momentum about it conserved") {
  struct Case {
    const char* file;
    std::vector<std::pair<std::string, std::string>> settings;
  };
  const std::vector<Case> cases = {
      {"rabbit_walk.toml", {{"controller", "ctc"}, {"gait.steps", "8"}}},
      {"rabbit_walk.toml", {{"controller", "iabc"}, {"gait.steps", "8"}, {"touchdown_control", "hold"}}},
      {"nine_link_walk.toml", {{"controller", "ctc"}, {"gait.steps", "8"}}},
      // The actuated toe, time-varying masses (alpha = beta = 1): the impact with the actual masses.
      {"walking.toml", {{"controller", "ctc"}, {"gait.steps", "2"}, {"plant", "closed-form"}}},
  };
  for (const Case& c : cases) {
    std::string label = c.file;
    for (const auto& [k, v] : c.settings) label += " " + k + "=" + v;
    INFO(label);
    const WalkRun w = walk(c.file, c.settings);
    const SimulationResult& r = w.result;
    INFO(r.status << ": " << r.error);
    REQUIRE(r.status == RunStatus::Ok);
    REQUIRE(r.touchdowns.size() == static_cast<std::size_t>(w.prepared.gait->stepCount()));
    int off_grid = 0;
    for (const TouchdownRecord& td : r.touchdowns) {
      INFO("touchdown of step " << td.step << " at t = " << td.t << " s");
      CHECK(td.penetration_m <= 1e-9);
      off_grid += !onGrid(td.t, w.prepared.simulation.sample_period_s);
      // The pre-impact state is the step's last row, at the touchdown's instant: its swing contact
      // is on the ground (recomputed from q here, not taken from the loop).
      const std::optional<SampleRecord> before = recordAt(r, td.step, td.t);
      REQUIRE(before.has_value());
      const BipedDynamics old_dyn(w.prepared.robot, before->stance, w.prepared.levels);
      const Point2 tip = old_dyn.posture(before->q).swing_contact;
      CHECK(std::abs(tip.y()) <= 1e-9);
      if (td.step + 1 == w.prepared.gait->stepCount()) continue;  // the walk ends at its last touchdown
      // The post-impact state is the new step's first row at the same instant; the ground's
      // impulse acts at the new contact only, so the angular momentum about it is the same.
      const std::optional<SampleRecord> after = recordAt(r, td.step + 1, td.t);
      REQUIRE(after.has_value());
      REQUIRE(after->stance == otherStance(before->stance));
      const BipedDynamics new_dyn(w.prepared.robot, after->stance, w.prepared.levels);
      const double h_minus = angularMomentumAbout(old_dyn.chain(), old_dyn.actualMasses(td.t).kg, before->q,
                                                  before->qdot, Point2::Zero(), tip);
      const double h_plus = angularMomentumAbout(new_dyn.chain(), new_dyn.actualMasses(td.t).kg, after->q,
                                                 after->qdot, Point2::Zero(), Point2::Zero());
      INFO("angular momentum about the new contact " << h_minus << " -> " << h_plus << " N m s");
      CHECK(std::abs(h_plus - h_minus) <= 1e-9 * std::abs(h_minus));
      if (w.prepared.simulation.touchdown_control == SimulationSettings::TouchdownControl::Hold) {
        // Held: the pre-impact torques on the joints that produced them, no new controller call.
        VectorN relabelled;
        exchangeStanceTorque(old_dyn.chain(), before->tau, relabelled);
        CHECK((after->tau - relabelled).cwiseAbs().maxCoeff() == 0.0);
      }
    }
    CHECK(off_grid >= static_cast<int>(r.touchdowns.size()) - 1);  // between samples, as they come
  }
}

TEST_CASE("the closed form and Simbody locate the same touchdown instants") {
  // Each integrator converged: RABBIT's walk as shipped (one RK4 step per 0.25 ms sample; RK-Merson
  // at 1e-7); the nine-link gait accelerates the ball joint at 4213 rad/s^2 after each impact, so
  // its shipped single RK4 step per sample lands 2e-5 s late, and 64 steps (3e-12 s) are compared
  // with Simbody at 1e-13 (6.9e-10 s apart at the second touchdown, measured).
  struct Case {
    const char* file;
    const char* substeps;
    const char* accuracy;
  };
  for (const Case& c : {Case{"rabbit_walk.toml", "1", "1e-7"}, Case{"nine_link_walk.toml", "64", "1e-13"}}) {
    INFO(c.file);
    std::vector<double> times[2];
    int i = 0;
    for (const char* plant : {"closed-form", "simbody"}) {
      const WalkRun w = walk(c.file, {{"controller", "ctc"}, {"gait.steps", "3"}, {"plant", plant},
                                      {"plant_substeps", c.substeps}, {"integrator_accuracy", c.accuracy}});
      INFO(plant << ": " << w.result.status << ": " << w.result.error);
      REQUIRE(w.result.status == RunStatus::Ok);
      for (const TouchdownRecord& td : w.result.touchdowns) times[i].push_back(td.t);
      ++i;
    }
    REQUIRE(times[0].size() == 3u);
    REQUIRE(times[1].size() == times[0].size());
    for (std::size_t k = 0; k < times[0].size(); ++k) {
      INFO("touchdown " << k << ": " << times[0][k] << " s (closed form), " << times[1][k] << " s (Simbody)");
      CHECK(std::abs(times[0][k] - times[1][k]) <= 1e-9);
    }
  }
}

TEST_CASE("a fall is located where the lowest point reaches fall_tolerance, and recorded") {
  // Held through the impact, the old stance leg's torques (1116 N m at the knee) act on the light
  // new swing leg of the former nine-link passive-toe gait (no torque limits in its design; on the
  // shipped one, at most 177 N m, the hold walks on) and drive its toe tip into the ground (its
  // swing ankle leaves its range on the way, 0.5 ms before: recorded here, not a stop).
  const WalkRun w = walk("nine_link_walk.toml", {{"controller", "ctc"}, {"gait.steps", "2"},
                                                  {"gait.file", "gaits/periodic/nine_link_unlimited.toml"},
                                                  {"actuator_limits", "none"},
                                                  {"touchdown_control", "hold"}, {"joint_limits", "record"}});
  const SimulationResult& r = w.result;
  INFO(r.status << ": " << r.error);
  REQUIRE(r.status == RunStatus::Fell);
  REQUIRE(r.touchdowns.size() == 1u);
  CHECK(r.fall_time - r.touchdowns.front().t < 2e-3);
  CHECK_THAT(r.error, Catch::Contains("swing toe tip below the ground"));
  REQUIRE_FALSE(r.records.empty());
  const SampleRecord& last = r.records.back();
  CHECK(last.t == r.fall_time);
  CHECK(r.end_time == r.fall_time);
  CHECK_FALSE(onGrid(last.t, w.prepared.simulation.sample_period_s));
  const BipedDynamics dyn(w.prepared.robot, last.stance, w.prepared.levels);
  const Posture posture = dyn.posture(last.q);
  CHECK(posture.swing_contact.y() == Approx(-w.prepared.simulation.fall_tolerance_m).margin(1e-10));
}

TEST_CASE("a slip between two samples is located where the friction ratio reaches mu, and recorded") {
  // RABBIT's walk needs a friction ratio of 0.17 at its start and 0.49 at the end of each step.
  // The force follows the torque, so it mostly jumps across a limit at a sample, when the torque
  // changes (mu = 0.25 and 0.33 to 0.48: slip at a sample); at mu = 0.30 the ratio reaches it
  // while the torque is held (measured), and the run ends at that instant.
  const WalkRun w = walk("rabbit_walk.toml", {{"controller", "ctc"}, {"gait.steps", "2"},
                                              {"friction_coefficient", "0.30"}});
  const SimulationResult& r = w.result;
  INFO(r.status << ": " << r.error);
  REQUIRE(r.status == RunStatus::Slip);
  REQUIRE_FALSE(r.records.empty());
  const SampleRecord& last = r.records.back();
  CHECK(last.t == r.end_time);
  CHECK(r.contact.first_violation_time == r.end_time);
  CHECK(r.end_time > 0.0);
  CHECK_FALSE(onGrid(last.t, w.prepared.simulation.sample_period_s));
  const Point2 f = last.contact_force_N;
  INFO("F = (" << f.x() << ", " << f.y() << ") N");
  CHECK(std::abs(0.30 * f.y() - std::abs(f.x())) <= 1e-6);
  // The row before it, a control sample, was inside the cone.
  const SampleRecord& previous = r.records[r.records.size() - 2];
  CHECK(std::abs(previous.contact_force_N.x()) < 0.30 * previous.contact_force_N.y());
}

// The stance contact's reaction force in the closed loop: the ground's force on the stance
// contact at every sample (SampleRecord::contact_force_N) is the weight when the robot stands
// still and the rate of the total linear momentum plus the weight of a simulated run; the limits
// (friction_coefficient, min_normal_force) stop a run with status slip, lift-off, impact-slip or
// no-lift-off and a message naming the values, or are only recorded; the keys are checked; the
// per-sample work with the contact checks allocates nothing.
#include "experiments/engine/run_outputs.hpp"
#include "support/allocation_counter.hpp"

#include "experiment_test_support.hpp"

#include <catch2/catch.hpp>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

using namespace biped;

namespace {

using experiment_test::registries;

std::string scenarioFile(const std::string& name) { return std::string(BIPED_SOURCE_DIR) + "/experiments/scenarios/" + name; }

Scenario scenario(const std::string& file, const std::vector<std::pair<std::string, std::string>>& settings) {
  Scenario s = loadScenario(scenarioFile(file));
  for (const auto& [k, v] : settings) applyScenarioSetting(s, k, v);
  return s;
}

// The scenario's robot as the session loads it.
const RobotDescription& robotOf(const Scenario& s) { return experiment_test::session().robot(s).model->description(); }

ScenarioRun runRabbit(const std::vector<std::pair<std::string, std::string>>& settings) {
  return experiment_test::session().run(scenario("rabbit_hold.toml", settings));
}

ScenarioRun runNineLink(const std::string& file, const std::vector<std::pair<std::string, std::string>>& settings) {
  return experiment_test::session().run(scenario(file, settings));
}

double totalNominalMass(const RobotDescription& robot) {
  double m = 0.0;
  for (const LinkData& link : robot.links) m += link.mass_nominal_kg;
  return m;
}

// Total linear momentum sum_i m_i v_com_i (kg m/s) of the tree, centres of mass by their Jacobians.
Point2 momentum(const ChainModel& chain, const VectorN& masses_kg, const VectorN& q, const VectorN& qdot) {
  Point2 p = Point2::Zero();
  for (int i = 0; i < chain.n; ++i) p += masses_kg[i] * (pointJacobian(chain, chain.com(i), q) * qdot);
  return p;
}

// Over consecutive samples of one step (the same pivot), the forward difference of the momentum
// (masses held at t_k, as the closed loop takes them over an instant) against the recorded force
// minus the weight at t_k. The forward difference is the mean rate over [t_k, t_k + h] with tau_k
// held: it differs from the rate at t_k by (h/2) dF/dt + O(h^2), which the recorded series itself
// bounds: |F_{k+1} - F_k| / 2 (tau's jump at t_{k+1} only adds to F_{k+1} - F_k). Returns the worst
// ratio of the difference to that bound (plus 1e-6 of the weight for rounding) and the worst
// absolute difference (N).
struct MomentumCheck {
  double worst_ratio = 0.0;
  double worst_difference_N = 0.0;
  double largest_force_N = 0.0;
  int pairs = 0;
};

MomentumCheck checkMomentumRate(const SimulationResult& r, const RobotDescription& robot, UncertaintyLevels levels,
                                double h) {
  const BipedDynamics right(robot, Stance::Right, levels), left(robot, Stance::Left, levels);
  MomentumCheck c;
  for (std::size_t k = 0; k + 1 < r.records.size(); ++k) {
    const SampleRecord &a = r.records[k], &b = r.records[k + 1];
    if (a.step != b.step || std::abs(b.t - a.t - h) > 1e-9) continue;  // a stance exchange between them
    const BipedDynamics& dyn = a.stance == Stance::Right ? right : left;
    const VectorN masses = dyn.actualMasses(a.t).kg;
    const Point2 rate = (momentum(dyn.chain(), masses, b.q, b.qdot) - momentum(dyn.chain(), masses, a.q, a.qdot)) / h;
    const Point2 weight(0.0, masses.sum() * robot.gravity_mps2);
    const double difference = (rate + weight - a.contact_force_N).norm();
    const double bound = 0.5 * (b.contact_force_N - a.contact_force_N).norm() + 1e-6 * weight.norm();
    c.worst_ratio = std::max(c.worst_ratio, difference / bound);
    c.worst_difference_N = std::max(c.worst_difference_N, difference);
    c.largest_force_N = std::max(c.largest_force_N, a.contact_force_N.norm());
    ++c.pairs;
  }
  return c;
}

}  // namespace

TEST_CASE("contact force: a robot standing still is carried by its weight, F = (0, m g)") {
  SECTION("RABBIT holding its standing posture, nominal plant") {
    const ScenarioRun run = runRabbit({{"alpha", "0"}, {"beta", "0"}, {"controller", "ctc"}, {"plant", "closed-form"},
                                       {"gait.duration", "0.05"}});
    const SimulationResult& r = run.result;
    REQUIRE(r.status == RunStatus::Ok);
    REQUIRE(!r.records.empty());
    const RobotDescription& robot = robotOf(scenario("rabbit_hold.toml", {}));
    const double weight = totalNominalMass(robot) * robot.gravity_mps2;
    // At rest on the reference with the exact model: qdd = 0 but for rounding and the standing
    // posture's 1e-8 m centre-of-mass offset.
    for (const SampleRecord& s : {r.records.front(), r.records.back()}) {
      INFO("t = " << s.t << ": F = (" << s.contact_force_N.x() << ", " << s.contact_force_N.y() << ") N, m g = " << weight);
      CHECK(std::abs(s.contact_force_N.x()) < 1e-6 * weight);
      CHECK(s.contact_force_N.y() == Approx(weight).epsilon(1e-9));
    }
    CHECK(r.contact.min_normal_force_N == Approx(weight).epsilon(1e-9));
    CHECK(r.contact.peak_friction_ratio < 1e-6);
    CHECK_FALSE(r.contact.first_violation);
  }
  SECTION("RABBIT with its 2 kg payload (alpha = 1): the actual weight at the start, before it leans") {
    const ScenarioRun run = runRabbit({{"controller", "ctc"}, {"plant", "closed-form"}, {"gait.duration", "0.05"}});
    const RobotDescription& robot = robotOf(scenario("rabbit_hold.toml", {}));
    const BipedDynamics dyn(robot, Stance::Right, {1.0, 1.0});
    const double weight = dyn.actualMasses(0.0).kg.sum() * robot.gravity_mps2;
    REQUIRE(weight > totalNominalMass(robot) * robot.gravity_mps2 + 1.0);
    const Point2 f = run.result.records.front().contact_force_N;
    INFO("F = (" << f.x() << ", " << f.y() << ") N, actual m g = " << weight);
    CHECK(std::abs(f.x()) < 1e-3 * weight);
    CHECK(f.y() == Approx(weight).epsilon(1e-3));
  }
  SECTION("the nine-link robot at the start of walking.toml (at rest, actuated toe), nominal plant") {
    const ScenarioRun run = runNineLink("walking.toml", {{"alpha", "0"}, {"beta", "0"}, {"controller", "ctc"},
                                                         {"plant", "closed-form"}, {"duration", "0.002"}});
    const RobotDescription& robot = robotOf(scenario("walking.toml", {}));
    const double weight = totalNominalMass(robot) * robot.gravity_mps2;
    const Point2 f = run.result.records.front().contact_force_N;
    INFO("F = (" << f.x() << ", " << f.y() << ") N, m g = " << weight);
    CHECK(std::abs(f.x()) < 1e-6 * weight);
    CHECK(f.y() == Approx(weight).epsilon(1e-9));
  }
}

TEST_CASE("contact force: the recorded force is the rate of the total linear momentum plus the weight") {
  SECTION("nine-link, walking.toml with CTC: two steps, time-varying Table 1 masses, a stance exchange") {
    const double h = 1e-4;  // walking.toml's sample period
    const ScenarioRun run = runNineLink("walking.toml", {{"controller", "ctc"}, {"plant", "closed-form"},
                                                         {"plant_substeps", "4"}, {"gait.steps", "2"}});
    const SimulationResult& r = run.result;
    INFO(r.status << ": " << r.error);
    REQUIRE(r.touchdowns.size() == 2u);
    const MomentumCheck c = checkMomentumRate(r, robotOf(scenario("walking.toml", {})), {1.0, 1.0}, h);
    INFO(c.pairs << " pairs: worst |dP/dt + m g - F| " << c.worst_difference_N << " N (forces up to " << c.largest_force_N
                 << " N), worst ratio to (h/2)|dF/dt| " << c.worst_ratio);
    CHECK(c.pairs > 14000);
    CHECK(c.worst_ratio < 1.5);                               // measured 0.66
    CHECK(c.worst_difference_N < 1e-3 * c.largest_force_N);  // measured 0.054 N of 1417 N
  }
  SECTION("RABBIT leaning with its payload (alpha = 1), IABC, Simbody plant") {
    const double h = 2.5e-4;
    const ScenarioRun run = runRabbit({{"controller", "iabc"}, {"gait.duration", "1.5"}, {"integrator_accuracy", "1e-10"}});
    REQUIRE(run.result.status == RunStatus::Ok);
    const MomentumCheck c = checkMomentumRate(run.result, robotOf(scenario("rabbit_hold.toml", {})), {1.0, 1.0}, h);
    INFO(c.pairs << " pairs: worst |dP/dt + m g - F| " << c.worst_difference_N << " N (forces up to " << c.largest_force_N
                 << " N), worst ratio " << c.worst_ratio);
    CHECK(c.pairs > 5000);
    CHECK(c.worst_ratio < 1.5);  // measured 1.17: the integrator's error where dF/dt is tiny
    CHECK(c.worst_difference_N < 1e-3 * c.largest_force_N);  // measured 0.0096 N of 334 N
  }
}

TEST_CASE("contact limits: a tiny friction coefficient stops the run with slip, naming the values") {
  const ScenarioRun run = runRabbit({{"controller", "ctc"}, {"plant", "closed-form"}, {"friction_coefficient", "1e-4"}});
  const SimulationResult& r = run.result;
  CHECK(r.status == RunStatus::Slip);
  INFO(r.error);
  CHECK_THAT(r.error, Catch::Contains("stance contact would slip") && Catch::Contains("friction_coefficient 0.0001") &&
                          Catch::Contains("|F_x|/F_y = ") && Catch::Contains("F_x = ") && Catch::Contains("F_y = ") &&
                          Catch::Contains(" at t = "));
  // What was recorded up to the stop is kept: the violating sample is the last one.
  REQUIRE(!r.records.empty());
  CHECK(r.records.size() == static_cast<std::size_t>(r.samples));
  CHECK(r.records.back().t == r.end_time);
  const Point2 f = r.records.back().contact_force_N;
  CHECK(std::abs(f.x()) > 1e-4 * f.y());
  CHECK(r.contact.first_violation == RunStatus::Slip);
  CHECK(r.contact.first_violation_time == r.end_time);
  CHECK(r.contact.violating_samples == 1);
  const nlohmann::ordered_json summary = summaryJson(run);
  CHECK(summary["status"] == "slip");
  CHECK(summary["contact"]["first_violation"] == "slip");
  CHECK(summary["contact"]["first_violation_text"] == r.error);
  CHECK(summary["configuration"]["friction_coefficient"] == 1e-4);
  CHECK(summary["configuration"]["contact_limits"] == "stop");
}

TEST_CASE("contact limits: a huge min_normal_force stops the run with lift-off, naming the values") {
  const ScenarioRun run = runRabbit({{"controller", "ctc"}, {"plant", "closed-form"}, {"min_normal_force", "10000"}});
  const SimulationResult& r = run.result;
  CHECK(r.status == RunStatus::LiftOff);
  INFO(r.error);
  CHECK_THAT(r.error, Catch::Contains("stance contact would lift off") && Catch::Contains("F_y = 333.5") &&
                          Catch::Contains("below min_normal_force 10000 N") && Catch::Contains(" at t = 0 s"));
  CHECK(r.end_time == 0.0);
  CHECK(r.records.size() == 1u);
  CHECK(summaryJson(run)["configuration"]["min_normal_force"] == 10000.0);
}

TEST_CASE("contact limits: record reports the violations and does not stop") {
  const ScenarioRun run = runRabbit({{"controller", "ctc"}, {"plant", "closed-form"}, {"friction_coefficient", "1e-4"},
                                     {"contact_limits", "record"}, {"gait.duration", "0.5"}});
  const SimulationResult& r = run.result;
  CHECK(r.status == RunStatus::Ok);
  CHECK(r.error.empty());
  CHECK(r.end_time == Approx(0.5));
  CHECK(r.contact.first_violation == RunStatus::Slip);
  CHECK(r.contact.first_violation_time == 0.0);
  CHECK_THAT(r.contact.first_violation_text, Catch::Contains("friction_coefficient 0.0001"));
  CHECK(r.contact.violating_samples == r.samples);  // F_x is never exactly zero
  CHECK(r.contact.peak_friction_ratio > 1e-4);
  const nlohmann::ordered_json summary = summaryJson(run);
  CHECK(summary["configuration"]["contact_limits"] == "record");
  CHECK(summary["contact"]["violating_samples"] == r.samples);
  CHECK(summary["contact"]["peak_friction_ratio"].get<double>() == r.contact.peak_friction_ratio);
  // The same run with the default limits has no violation: the metrics only report.
  const ScenarioRun clean = runRabbit({{"controller", "ctc"}, {"plant", "closed-form"}, {"gait.duration", "0.5"}});
  CHECK(clean.result.status == RunStatus::Ok);
  CHECK(clean.result.contact.violating_samples == 0);
  CHECK(summaryJson(clean)["contact"]["first_violation"].is_null());
  CHECK(clean.result.contact.min_normal_force_N == Approx(r.contact.min_normal_force_N).epsilon(1e-12));
}

TEST_CASE("contact limits: a touchdown impulse outside the friction cone stops with impact-slip") {
  // walking.toml with CTC: the samples of step 0 need a friction ratio up to 0.2, the first
  // touchdown's impulse |L_x|/L_y = 0.33.
  const ScenarioRun run = runNineLink("walking.toml", {{"controller", "ctc"}, {"plant", "closed-form"}, {"gait.steps", "2"},
                                                       {"contact_limits", "stop"}, {"friction_coefficient", "0.25"}});
  const SimulationResult& r = run.result;
  CHECK(r.status == RunStatus::ImpactSlip);
  INFO(r.error);
  CHECK_THAT(r.error, Catch::Contains("touchdown of step 0") && Catch::Contains("outside the friction cone") &&
                          Catch::Contains("exceeds friction_coefficient 0.25") && Catch::Contains(" at t = "));
  REQUIRE(r.touchdowns.size() == 1u);
  const TouchdownRecord& td = r.touchdowns[0];
  CHECK_FALSE(td.impulse_in_friction_cone);
  CHECK(std::abs(td.impulse_Ns.x()) > 0.25 * td.impulse_Ns.y());
  CHECK(r.end_time == td.t);
  CHECK(r.steps_completed == 1);
  const nlohmann::ordered_json summary = summaryJson(run);
  CHECK(summary["touchdowns"][0]["impulse_in_friction_cone"] == false);
  CHECK(summary["touchdowns"][0]["old_contact_velocity_y"].get<double>() == td.old_contact_velocity_y);
}

TEST_CASE("contact limits: a touchdown that leaves the old stance contact on the ground stops with no-lift-off") {
  // walking.toml lands its swing toe at 0.05 m/s: the impulse is about 0.05 N s and the old stance
  // toe leaves the ground at about 1e-5 m/s or not at all (measured: up at the first touchdown,
  // down at the second). A high friction coefficient leaves only that check.
  const ScenarioRun run = runNineLink("walking.toml", {{"controller", "ctc"}, {"plant", "closed-form"}, {"gait.steps", "2"},
                                                       {"contact_limits", "stop"}, {"friction_coefficient", "100"}});
  const SimulationResult& r = run.result;
  CHECK(r.status == RunStatus::NoLiftOff);
  INFO(r.error);
  CHECK_THAT(r.error, Catch::Contains("touchdown of step 1") && Catch::Contains("does not leave the ground") &&
                          Catch::Contains("m/s (must be > 0)") && Catch::Contains(" at t = "));
  REQUIRE(r.touchdowns.size() == 2u);
  CHECK(r.touchdowns[0].old_contact_velocity_y > 0.0);
  CHECK(r.touchdowns[1].old_contact_velocity_y <= 0.0);
  CHECK(r.touchdowns[1].impulse_in_friction_cone);
  CHECK(r.contact.violating_touchdowns == 1);
}

TEST_CASE("contact settings: bad values are refused naming the key and what is valid, good ones are echoed") {
  Scenario s = loadScenario(scenarioFile("paper.toml"));
  CHECK_THROWS_WITH(applyScenarioSetting(s, "friction_coefficient", "0"),
                    Catch::Contains("'friction_coefficient'") && Catch::Contains("out of range") && Catch::Contains("valid: [1e-09, "));
  CHECK_THROWS_WITH(applyScenarioSetting(s, "friction_coefficient", "-0.5"), Catch::Contains("'friction_coefficient'"));
  CHECK_THROWS_WITH(applyScenarioSetting(s, "friction_coefficient", "high"),
                    Catch::Contains("'friction_coefficient'") && Catch::Contains("not a number"));
  CHECK_THROWS_WITH(applyScenarioSetting(s, "min_normal_force", "-1"),
                    Catch::Contains("'min_normal_force'") && Catch::Contains("out of range") && Catch::Contains("valid: [0, "));
  CHECK_THROWS_WITH(applyScenarioSetting(s, "contact_limits", "ignore"),
                    Catch::Contains("'contact_limits'") && Catch::Contains("'ignore'") && Catch::Contains("valid: stop, record"));
  const std::vector<std::string>& keys = scenarioKeys();
  for (const char* key : {"friction_coefficient", "min_normal_force", "contact_limits"})
    CHECK(std::find(keys.begin(), keys.end(), key) != keys.end());

  // The defaults, and values as set, in the configuration echo.
  Scenario fresh;
  CHECK(fresh.simulation.ground.friction_coefficient == 0.6);
  CHECK(fresh.simulation.ground.min_normal_force_N == 0.0);
  CHECK(fresh.simulation.contact_limits == SimulationSettings::ContactLimits::Stop);
  applyScenarioSetting(s, "friction_coefficient", "0.8");
  applyScenarioSetting(s, "min_normal_force", "5");
  applyScenarioSetting(s, "contact_limits", "stop");
  const nlohmann::ordered_json echo = experiment_test::session().configuration(s);
  CHECK(echo["friction_coefficient"] == 0.8);
  CHECK(echo["min_normal_force"] == 5.0);
  CHECK(echo["contact_limits"] == "stop");

  // In a file: the error names the file and the key.
  const std::filesystem::path file =
      std::filesystem::temp_directory_path() / ("biped_test_contact_" + std::to_string(getpid()) + ".toml");
  {
    std::ofstream out(file);
    out << "[scenario]\nfriction_coefficient = -0.1\n";
  }
  CHECK_THROWS_WITH(loadScenario(file.string()), Catch::Contains(file.string() + ":2:") &&
                                                     Catch::Contains("scenario.friction_coefficient") &&
                                                     Catch::Contains("out of range"));
  {
    std::ofstream out(file);
    out << "[scenario]\ncontact_limits = \"warn\"\n";
  }
  CHECK_THROWS_WITH(loadScenario(file.string()),
                    Catch::Contains(file.string()) && Catch::Contains("'contact_limits'") && Catch::Contains("stop, record"));
  std::filesystem::remove(file);
}

TEST_CASE("the shipped scenarios say how they meet the contact limits") {
  // Measured (docs/experiments.md, "The stance contact"): the walks of paper.toml and walking.toml
  // need more than mu = 0.6 (and walking.toml a negative normal force after some touchdowns), so
  // both record the violations; RABBIT's hold and the sweeps' single-support runs stay inside.
  CHECK(loadScenario(scenarioFile("paper.toml")).simulation.contact_limits == SimulationSettings::ContactLimits::Record);
  CHECK(loadScenario(scenarioFile("walking.toml")).simulation.contact_limits == SimulationSettings::ContactLimits::Record);
  CHECK(loadScenario(scenarioFile("rabbit_hold.toml")).simulation.contact_limits == SimulationSettings::ContactLimits::Stop);
}

TEST_CASE("the closed loop with its contact checks allocates nothing per sample") {
  // keep_samples = false (what sweeps run): the run's allocations do not grow with its length,
  // with no violation and with a violation recorded at every sample.
  for (const char* mu : {"0.6", "1e-4"}) {
    INFO("friction_coefficient " << mu);
    Scenario s = scenario("paper.toml", {{"controller", "ctc"}, {"mode", "single-support"}, {"plant", "closed-form"},
                                         {"friction_coefficient", mu}, {"contact_limits", "record"}});
    s.simulation.keep_samples = false;
    const PreparedRun p = experiment_test::session().prepare(s);
    auto allocations = [&](double duration) {
      SimulationResult r;
      const long used = experiment_test::runAllocations(p, duration, r);
      REQUIRE(r.status == RunStatus::Ok);
      CHECK((r.contact.violating_samples > 0) == (std::string(mu) == "1e-4"));
      return used;
    };
    allocations(0.05);  // the first run of a thread parses the robot's expressions (TimeExpression's pool)
    const long short_run = allocations(0.05), long_run = allocations(0.2);  // 200 and 800 samples
    CHECK(long_run == short_run);
  }
}

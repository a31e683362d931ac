// The closed loop: sampled-data convergence on the nominal plant, tau_0 = 0 at every sample,
// bounded signals on the paper's scenario, partial results and clear errors, touchdown
// detection and the stance exchange; the actuated-toe extension (walking.toml) walks every step.
#include "experiments/engine/monitor.hpp"
#include "experiments/engine/run_outputs.hpp"

#include "experiment_test_support.hpp"

#include <catch2/catch.hpp>

#include <algorithm>

using namespace biped;

namespace {

using experiment_test::registries;

ScenarioRun run(const std::vector<std::pair<std::string, std::string>>& settings,
                const std::string& file = paperScenarioPath()) {
  Scenario s = loadScenario(file);
  for (const auto& [k, v] : settings) applyScenarioSetting(s, k, v);
  return experiment_test::session().run(s);
}

double worstRms(const SimulationResult& r) { return r.metrics.rms_error.tail<8>().maxCoeff(); }

}  // namespace

TEST_CASE("nominal plant, single support: tracking error is first order in the sample period") {
  // IABC is not in this list: on the nominal plant its randomly initialized observer outputs a
  // Gamma_hat != 0 = Gamma, an error floor that does not shrink with the period (next test).
  for (const char* controller : {"ctc", "backstepping"}) {
    INFO(controller);
    const auto coarse = run({{"controller", controller}, {"alpha", "0"}, {"beta", "0"}, {"mode", "single-support"},
                             {"sample_period", "0.0005"}});
    const auto fine = run({{"controller", controller}, {"alpha", "0"}, {"beta", "0"}, {"mode", "single-support"},
                           {"sample_period", "0.00025"}});
    REQUIRE(coarse.result.status == RunStatus::Ok);
    REQUIRE(fine.result.status == RunStatus::Ok);
    const double ratio = worstRms(coarse.result) / worstRms(fine.result);
    INFO("RMS at 0.5 ms " << worstRms(coarse.result) << ", at 0.25 ms " << worstRms(fine.result));
    CHECK(ratio > 1.7);  // zero-order hold: halving the period halves the error
    CHECK(ratio < 2.3);
    CHECK(worstRms(fine.result) < 1e-3);
  }
}

TEST_CASE("nominal plant, single support: CTC reaches the 1e-5 rad level at a 1/32 ms period, not at the default") {
  // The target is 1e-5 rad at the default 0.25 ms; CTC's zero-order-hold error there is
  // 5.5e-5 (first order, previous test), so the target needs an eight times shorter period.
  const auto fine = run({{"controller", "ctc"}, {"alpha", "0"}, {"beta", "0"}, {"mode", "single-support"},
                         {"plant", "closed-form"}, {"sample_period", "0.00003125"}});
  const auto at_default = run({{"controller", "ctc"}, {"alpha", "0"}, {"beta", "0"}, {"mode", "single-support"},
                               {"plant", "closed-form"}});
  REQUIRE(fine.result.status == RunStatus::Ok);
  INFO("ctc RMS at 1/32 ms " << worstRms(fine.result) << ", at the default " << worstRms(at_default.result));
  CHECK(worstRms(fine.result) < 1e-5);
  CHECK(worstRms(at_default.result) > 1e-5);
}

TEST_CASE("nominal plant, single support: IABC's error is floored by its observer, not the sample period") {
  const auto coarse = run({{"controller", "iabc"}, {"alpha", "0"}, {"beta", "0"}, {"mode", "single-support"},
                           {"sample_period", "0.0005"}});
  const auto fine = run({{"controller", "iabc"}, {"alpha", "0"}, {"beta", "0"}, {"mode", "single-support"},
                         {"sample_period", "0.00025"}});
  const auto ablation = run({{"controller", "backstepping"}, {"alpha", "0"}, {"beta", "0"}, {"mode", "single-support"},
                             {"sample_period", "0.00025"}});
  INFO("iabc RMS at 0.5 ms " << worstRms(coarse.result) << ", at 0.25 ms " << worstRms(fine.result)
                             << "; backstepping at 0.25 ms " << worstRms(ablation.result));
  CHECK(worstRms(fine.result) > 0.7 * worstRms(coarse.result));
  CHECK(worstRms(fine.result) > worstRms(ablation.result));
  CHECK(worstRms(fine.result) < 1e-4);
}

TEST_CASE("tau_0 = 0 at every sample, and every signal of the paper's scenario stays bounded") {
  for (const char* controller : {"ctc", "iabc", "backstepping"}) {
    INFO(controller);
    const auto r = run({{"controller", controller}, {"mode", "single-support"}}).result;
    REQUIRE(r.status == RunStatus::Ok);
    REQUIRE(r.records.size() > 3000);
    for (const auto& s : r.records) {
      REQUIRE(s.tau[0] == 0.0);
      REQUIRE(s.q.allFinite());
      REQUIRE(s.tau.allFinite());
    }
    CHECK(r.metrics.peak_torque.maxCoeff() < 1e4);
    CHECK(r.metrics.max_error.tail<8>().maxCoeff() < 0.1);
    // m3 = 4.55 sin t is below the 0.01 kg floor for t < 2.2 ms: the right leg (bit 2) is clamped
    // at the start, and recorded; m1 turns negative only after 0.8 s.
    CHECK(r.clamped_links_mask == 4u);
  }
}

TEST_CASE("an unphysical model stops the run with what and when, keeping what was recorded") {
  const auto r = run({{"controller", "ctc"}, {"mode", "single-support"}, {"mass_policy", "error"}, {"duration", "1.7"},
                      {"gait.step_time", "2"}, {"fall_tolerance", "1"}})
                     .result;
  CHECK(r.status == RunStatus::Error);
  CHECK_THAT(r.error, Catch::Contains("right_toe") && Catch::Contains("negative"));
  CHECK(r.end_time == Approx(3.14159265 / 2).margin(1e-3));
  CHECK(r.records.size() > 6000);  // everything up to pi/2 s is there
}

// What `biped simulate` does on SIGINT/SIGTERM (issue 23), without the signal: a run given a
// request ends after the sample that sees it, recorded, with status interrupted; one never asked
// runs to its end, and a run without a request is unchanged by the feature.
TEST_CASE("a stop request ends the run after the sample that sees it, recorded, status interrupted") {
  Scenario s = loadScenario(paperScenarioPath());
  for (const auto& [k, v] : std::vector<std::pair<std::string, std::string>>{
           {"controller", "ctc"}, {"mode", "single-support"}, {"duration", "0.01"}, {"record_every", "7"}})
    applyScenarioSetting(s, k, v);
  StopRequest stop;
  const SimulationResult untouched = experiment_test::session().run(s, {}, &stop).result;
  CHECK(untouched.status == RunStatus::Ok);
  CHECK(untouched.end_time == Approx(0.01));
  stop.request(15);  // SIGTERM
  const SimulationResult r = experiment_test::session().run(s, {}, &stop).result;
  CHECK(r.status == RunStatus::Interrupted);
  CHECK(r.error == "interrupted by SIGTERM at t = 0 s");
  CHECK(stoppedShortOfResult(r));
  REQUIRE(r.records.size() == 1);  // the first sample, the last of the run
  CHECK(r.records.back().t == r.end_time);
}

TEST_CASE("walking on the paper's setup: the free stance-toe joint tips the robot back, no touchdown") {
  // The paper plans joint 0 but cannot drive it (tau_0 = 0). Its zero dynamics are an inverted
  // pendulum on the toe tip: the robot rotates backwards and the swing toe never reaches the
  // ground. This documents the finding; see docs/controllers.md.
  const auto r = run({{"controller", "ctc"}, {"alpha", "0"}, {"beta", "0"}}).result;
  CHECK(r.status == RunStatus::NoTouchdown);
  CHECK(r.steps_completed == 0);
  CHECK(r.records.back().q[0] - r.records.back().q_d[0] > 0.2);  // rotated backwards by > 0.2 rad
}

TEST_CASE("walking.toml with the paper's passive toe: tau_0 = 0 at every sample, and the moment the toe lacks") {
  // The same walk as below with only stance_toe switched back: the paper's result, and the ground
  // moment joint 0 would have needed. At t = 0 the plan is at rest (five vanishing derivatives),
  // so that moment is the nominal gravity torque about the pivot, G_0 = -m g x_com.
  const BipedDynamics nominal(loadRobotDescription(defaultRobotPath()), Stance::Right, {0.0, 0.0});
  VectorN q_init(9);
  q_init << 1.92, 1.92, 1.57, 0, 0, 0, 0, 1.57, 1.92;
  DynamicsTerms terms(9);
  nominal.nominal(q_init, VectorN::Zero(9), terms);
  for (const char* controller : {"ctc", "iabc", "backstepping"}) {
    INFO(controller);
    const ScenarioRun r = run({{"controller", controller}, {"stance_toe", "passive"}, {"sample_period", "0.00025"}},
                              walkingScenarioPath());
    CHECK(r.result.status == RunStatus::NoTouchdown);
    REQUIRE(r.result.records.size() > 3000);
    for (const auto& s : r.result.records) REQUIRE(s.tau[0] == 0.0);
    const nlohmann::ordered_json summary = summaryJson(r);
    CHECK(summary["configuration"]["stance_toe"] == "passive");
    const double initial = summary["toe_moment_required"]["initial"].get<double>();
    // IABC's untrained networks add their Gamma_hat to the command at t = 0, and with it M_0l U_l.
    if (std::string(controller) == "iabc") continue;
    CHECK(initial == Approx(terms.G[0]).epsilon(1e-6));
    CHECK(std::abs(initial) == Approx(75.76 * 9.81 * 0.087).epsilon(0.02));  // total mass, x_com of docs/controllers.md
  }
}

TEST_CASE("actuated stance toe: q0 follows its reference, where the passive toe tips back by 0.4 rad") {
  for (const char* controller : {"ctc", "iabc"}) {
    INFO(controller);
    // 0.7 s: CTC's swing toe reaches the ground about 27 ms before the planned 0.8 s, and single
    // support has no touchdown.
    const auto r = run({{"controller", controller}, {"mode", "single-support"}, {"duration", "0.7"}},
                       walkingScenarioPath())
                       .result;
    REQUIRE(r.status == RunStatus::Ok);
    CHECK(r.metrics.max_error[0] < 0.01);  // rad; passive: > 0.2
    REQUIRE(r.control_outputs.toe_moment);
    int nonzero = 0;
    for (const auto& s : r.records) {
      REQUIRE(s.tau[0] == s.toe_moment_required);
      nonzero += s.tau[0] != 0.0;
    }
    CHECK(nonzero == static_cast<int>(r.records.size()));
  }
}

// walking.toml (alpha = beta = 1, clamp) with fewer steps to keep the tests short (steady: half,
// passing and half step; gather: out, together, out, together); the six-step walks are in
// docs/controllers.md. Touchdowns within 0.05 s (6 % of the 0.8 s step) of the plan, landing
// within 1 cm of the planned footprint.
static void checkWalk(const char* gait, int steps) {
  for (const char* controller : {"ctc", "iabc"}) {
    INFO(controller << " on " << gait);
    const std::string n = std::to_string(steps);
    const ScenarioRun sr = run({{"controller", controller}, {"gait", gait}, {"gait.landing_speed", "0.05"},
                                {"gait.steps", n}},
                               walkingScenarioPath());
    const SimulationResult& r = sr.result;
    INFO(r.error);
    REQUIRE(r.status == RunStatus::Ok);
    CHECK_FALSE(r.fell);
    CHECK(r.steps_completed == steps);
    REQUIRE(r.touchdowns.size() == static_cast<std::size_t>(steps));
    for (const auto& td : r.touchdowns) {
      INFO("step " << td.step << ": t " << td.t << " s, planned " << td.planned_t << " s");
      CHECK(std::abs(td.t - td.planned_t) < 0.05);
      CHECK(std::abs(td.x_world - td.planned_x) < 0.01);
      CHECK(td.impulse_Ns.allFinite());
    }
    // After the first touchdown the reference is the next step's, from the touchdown instant,
    // and the post-impact state is bounded.
    const double t1 = r.touchdowns[0].t;
    const auto after = std::find_if(r.records.begin(), r.records.end(), [&](const SampleRecord& s) { return s.step == 1; });
    REQUIRE(after != r.records.end());
    CHECK(after->t == Approx(t1).margin(1e-12));
    gaits::GaitRegistry gaits("gait");
    gaits::registerBuiltinGaits(gaits);
    const auto plan = gaits.create(gait, {{"landing_speed", "0.05"}, {"steps", n}});
    CHECK((after->q_d - plan->sample(1, after->t - t1).q_d).cwiseAbs().maxCoeff() < 1e-12);
    CHECK(after->qdot.cwiseAbs().maxCoeff() < 10.0);
    CHECK(r.metrics.rms_error.tail<8>().maxCoeff() < 0.05);
  }
}

TEST_CASE("actuated stance toe: CTC and IABC walk every planned step of steady on the uncertain model") {
  checkWalk("steady", 3);
}

TEST_CASE("actuated stance toe: CTC and IABC walk every planned step of gather on the uncertain model") {
  checkWalk("gather", 4);
}

TEST_CASE("bad scenario settings are rejected before anything runs") {
  Scenario s = loadScenario(paperScenarioPath());
  CHECK_THROWS_WITH(applyScenarioSetting(s, "alhpa", "1"), Catch::Contains("unknown scenario key 'alhpa'") &&
                                                               Catch::Contains("alpha"));
  CHECK_THROWS_WITH(applyScenarioSetting(s, "sample_period", "-1"), Catch::Contains("out of range"));
  CHECK_THROWS_WITH(applyScenarioSetting(s, "mode", "run"), Catch::Contains("single-support"));
  CHECK_THROWS_WITH(applyScenarioSetting(s, "seed", "1.5"), Catch::Contains("'seed'") && Catch::Contains("not an integer"));
  CHECK_THROWS_WITH(applyScenarioSetting(s, "stance_toe", "flat"),
                    Catch::Contains("'stance_toe'") && Catch::Contains("'flat'") && Catch::Contains("passive, actuated"));
  CHECK_THROWS_WITH(applyScenarioSetting(s, "mass_rate_term", "1"),
                    Catch::Contains("'mass_rate_term'") && Catch::Contains("'1'") && Catch::Contains("true, false"));
  Session& session = experiment_test::session();
  CHECK_FALSE(session.robot(s).model->description().mass_rate_term);  // the robot file's default: the paper's form
  CHECK(session.configuration(s).at("mass_rate_term") == false);
  Scenario with_rate = s;
  applyScenarioSetting(with_rate, "mass_rate_term", "true");
  CHECK(session.robot(with_rate).model->description().mass_rate_term);
  CHECK(session.configuration(with_rate).at("mass_rate_term") == true);
  applyScenarioSetting(s, "controller", "pid");
  CHECK_THROWS_WITH(experiment_test::session().run(s),
                    Catch::Contains("unknown controller 'pid'") && Catch::Contains("iabc"));
  applyScenarioSetting(s, "controller", "ctc");
  applyScenarioSetting(s, "controller.Kp", "1,2,3");
  CHECK_THROWS_WITH(experiment_test::session().run(s), Catch::Contains("Kp"));
  applyScenarioSetting(s, "controller.Kp", "10000,10000,10000,10000,10000,10000,10000,10000");
  applyScenarioSetting(s, "controller.toe_kd", "-5");
  CHECK_THROWS_WITH(experiment_test::session().run(s), Catch::Contains("toe_kd"));
  applyScenarioSetting(s, "controller", "iabc");
  applyScenarioSetting(s, "gait.landing_speed", "-0.05");
  CHECK_THROWS_WITH(experiment_test::session().run(s), Catch::Contains("landing_speed"));
  applyScenarioSetting(s, "gait", "hop");
  CHECK_THROWS_WITH(experiment_test::session().run(s),
                    Catch::Contains("unknown gait 'hop'") && Catch::Contains("steady"));
}

TEST_CASE("the closed-form plant gives the Simbody plant's metrics on the paper's scenario, IABC") {
  const auto simbody = run({{"mode", "single-support"}});
  const auto closed_form = run({{"mode", "single-support"}, {"plant", "closed-form"}});
  REQUIRE(simbody.result.status == RunStatus::Ok);
  REQUIRE(closed_form.result.status == RunStatus::Ok);
  CHECK(closed_form.configuration["plant"] == "closed-form");
  CHECK(simbody.configuration["plant"] == "simbody");
  CHECK(closed_form.result.samples == simbody.result.samples);
  CHECK(closed_form.result.clamped_links_mask == simbody.result.clamped_links_mask);
  const JointMetrics& a = simbody.result.metrics;
  const JointMetrics& b = closed_form.result.metrics;
  auto relative = [](const VectorN& x, const VectorN& y) { return (x - y).cwiseAbs().maxCoeff() / y.cwiseAbs().maxCoeff(); };
  INFO("relative differences: rms error " << relative(b.rms_error, a.rms_error) << ", max error "
                                          << relative(b.max_error, a.max_error) << ", peak torque "
                                          << relative(b.peak_torque, a.peak_torque) << ", rms gamma error "
                                          << relative(b.rms_gamma_error, a.rms_gamma_error));
  CHECK(relative(b.rms_error, a.rms_error) < 1e-6);
  CHECK(relative(b.max_error, a.max_error) < 1e-6);
  CHECK(relative(b.peak_torque, a.peak_torque) < 1e-6);
  CHECK(relative(b.rms_gamma_error, a.rms_gamma_error) < 1e-6);
}

TEST_CASE("plant settings are checked and echoed") {
  Scenario s = loadScenario(paperScenarioPath());
  CHECK(s.simulation.plant == PlantKind::Simbody);  // the default: the robot is a Simbody tree
  CHECK_THROWS_WITH(applyScenarioSetting(s, "plant", "ode45"),
                    Catch::Contains("'plant'") && Catch::Contains("simbody") && Catch::Contains("closed-form"));
  CHECK_THROWS_WITH(applyScenarioSetting(s, "plant_substeps", "0"), Catch::Contains("out of range"));
  CHECK_THROWS_WITH(applyScenarioSetting(s, "plant_substeps", "1.5"), Catch::Contains("not an integer"));
  applyScenarioSetting(s, "plant_substeps", "3");
  CHECK(s.simulation.plant_substeps == 3);
  CHECK(experiment_test::session().configuration(s)["plant_substeps"] == 3);
}

TEST_CASE("configurations echo the robot file relative to the data folder, and load again as echoed") {
  Scenario s = loadScenario(paperScenarioPath());
  const nlohmann::ordered_json echoed = experiment_test::session().configuration(s);
  REQUIRE(echoed.at("robot") == "biped/robots/nine_link.toml");
  applyScenarioSetting(s, "robot", echoed.at("robot").get<std::string>());
  CHECK(experiment_test::session().configuration(s) == echoed);
  CHECK(dataRelativePath("/elsewhere/robot.toml") == "/elsewhere/robot.toml");
}

TEST_CASE("the loop stepped sample by sample is simulateClosedLoop's run, and a run finished early is the run so far") {
  Scenario s = loadScenario(std::string(BIPED_SOURCE_DIR) + "/experiments/scenarios/rabbit_walk.toml");
  applyScenarioSetting(s, "controller", "ctc");
  applyScenarioSetting(s, "gait.steps", "3");
  const PreparedRun p = experiment_test::session().prepare(s);
  const SimulationResult whole = simulateClosedLoop(p.robot, p.levels, *p.gait, *p.controller, p.simulation);
  REQUIRE(whole.status == RunStatus::Ok);
  REQUIRE(whole.touchdowns.size() == 3);

  ClosedLoopSimulation loop(p.robot, p.levels, *p.gait, *p.controller, p.simulation);
  CHECK(loop.time() == 0.0);
  long steps = 0;
  while (loop.step()) {
    ++steps;
    // The plant is at the next control sample: each step() moves one sample on the grid, but the
    // one after a touchdown located inside an interval, whose post-impact sample ends that interval.
    const auto held = static_cast<long>(loop.touchdowns().size());
    CHECK(loop.time() == Approx((steps - held) * p.simulation.sample_period_s).epsilon(1e-12));
    CHECK(loop.lastSample().step == static_cast<int>(loop.touchdowns().size()));
  }
  CHECK(loop.ended());
  CHECK_FALSE(loop.step());  // an ended run stays ended
  const SimulationResult stepped = loop.finish();
  CHECK(stepped.status == RunStatus::Ok);
  REQUIRE(stepped.records.size() == whole.records.size());
  for (std::size_t i = 0; i < whole.records.size(); ++i) {
    CHECK(stepped.records[i].t == whole.records[i].t);
    CHECK(stepped.records[i].q == whole.records[i].q);
  }
  REQUIRE(loop.touchdowns().size() == 3);
  for (std::size_t k = 0; k < 3; ++k) CHECK(loop.touchdowns()[k].t == whole.touchdowns[k].t);
  // Every step() that went on completed one sample (the grid's and the post-impact ones); the last
  // one ended the walk at the third touchdown.
  CHECK(steps == whole.samples);

  ClosedLoopSimulation early(p.robot, p.levels, *p.gait, *p.controller, p.simulation);
  for (int k = 0; k < 400; ++k) REQUIRE(early.step());
  CHECK(early.time() == Approx(400 * p.simulation.sample_period_s).epsilon(1e-14));
  const SimulationResult part = early.finish();
  CHECK(part.status == RunStatus::Ok);
  CHECK(part.samples == 400);
  CHECK(part.end_time == Approx(399 * p.simulation.sample_period_s).epsilon(1e-14));
  CHECK(part.touchdowns.empty());
  CHECK_THROWS_AS(early.finish(), std::logic_error);
}

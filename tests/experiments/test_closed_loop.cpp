// The closed loop: sampled-data convergence on the nominal plant, tau_0 = 0 at every sample,
// bounded signals on the paper's scenario, partial results and clear errors, touchdown
// detection and the stance exchange.
#include "experiments/scenario_runner.hpp"

#include <catch2/catch.hpp>

using namespace biped;

namespace {

struct Registries {
  ControllerRegistry controllers{"controller"};
  gaits::GaitRegistry gaits{"gait"};
  Registries() {
    registerBuiltinControllers(controllers);
    gaits::registerBuiltinGaits(gaits);
  }
};

const Registries& registries() {
  static const Registries r;
  return r;
}

ScenarioRun run(const std::vector<std::pair<std::string, std::string>>& settings) {
  Scenario s = loadScenario(paperScenarioPath());
  for (const auto& [k, v] : settings) applyScenarioSetting(s, k, v);
  return runScenario(s, registries().controllers, registries().gaits);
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
    REQUIRE(coarse.result.status == "ok");
    REQUIRE(fine.result.status == "ok");
    const double ratio = worstRms(coarse.result) / worstRms(fine.result);
    INFO("RMS at 0.5 ms " << worstRms(coarse.result) << ", at 0.25 ms " << worstRms(fine.result));
    CHECK(ratio > 1.7);  // zero-order hold: halving the period halves the error
    CHECK(ratio < 2.3);
    CHECK(worstRms(fine.result) < 1e-3);
  }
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
    REQUIRE(r.status == "ok");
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
  CHECK(r.status == "error");
  CHECK_THAT(r.error, Catch::Contains("right_toe") && Catch::Contains("negative"));
  CHECK(r.end_time == Approx(3.14159265 / 2).margin(1e-3));
  CHECK(r.records.size() > 6000);  // everything up to pi/2 s is there
}

TEST_CASE("walking on the paper's setup: the free stance-toe joint tips the robot back, no touchdown") {
  // The paper plans joint 0 but cannot drive it (tau_0 = 0). Its zero dynamics are an inverted
  // pendulum on the toe tip: the robot rotates backwards and the swing toe never reaches the
  // ground. This documents the finding; see docs/controllers.md.
  const auto r = run({{"controller", "ctc"}, {"alpha", "0"}, {"beta", "0"}}).result;
  CHECK(r.status == "no-touchdown");
  CHECK(r.steps_completed == 0);
  CHECK(r.records.back().q[0] - r.records.back().q_d[0] > 0.2);  // rotated backwards by > 0.2 rad
}

TEST_CASE("bad scenario settings are rejected before anything runs") {
  Scenario s = loadScenario(paperScenarioPath());
  CHECK_THROWS_WITH(applyScenarioSetting(s, "alhpa", "1"), Catch::Contains("unknown scenario key 'alhpa'") &&
                                                               Catch::Contains("alpha"));
  CHECK_THROWS_WITH(applyScenarioSetting(s, "sample_period", "-1"), Catch::Contains("out of range"));
  CHECK_THROWS_WITH(applyScenarioSetting(s, "mode", "run"), Catch::Contains("single-support"));
  applyScenarioSetting(s, "controller", "pid");
  CHECK_THROWS_WITH(runScenario(s, registries().controllers, registries().gaits),
                    Catch::Contains("unknown controller 'pid'") && Catch::Contains("iabc"));
  applyScenarioSetting(s, "controller", "ctc");
  applyScenarioSetting(s, "controller.Kp", "1,2,3");
  CHECK_THROWS_WITH(runScenario(s, registries().controllers, registries().gaits), Catch::Contains("Kp"));
  applyScenarioSetting(s, "controller", "iabc");
  applyScenarioSetting(s, "gait", "hop");
  CHECK_THROWS_WITH(runScenario(s, registries().controllers, registries().gaits),
                    Catch::Contains("unknown gait 'hop'") && Catch::Contains("steady"));
}

TEST_CASE("the closed-form plant gives the Simbody plant's metrics on the paper's scenario, IABC") {
  const auto simbody = run({{"mode", "single-support"}});
  const auto closed_form = run({{"mode", "single-support"}, {"plant", "closed-form"}});
  REQUIRE(simbody.result.status == "ok");
  REQUIRE(closed_form.result.status == "ok");
  CHECK(closed_form.configuration["plant"] == "closed-form");
  CHECK(simbody.configuration["plant"] == "simbody");
  CHECK(closed_form.result.samples == simbody.result.samples);
  CHECK(closed_form.result.clamped_links_mask == simbody.result.clamped_links_mask);
  const JointMetrics& a = simbody.result.metrics;
  const JointMetrics& b = closed_form.result.metrics;
  auto relative = [](const Vector9& x, const Vector9& y) { return (x - y).cwiseAbs().maxCoeff() / y.cwiseAbs().maxCoeff(); };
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
  CHECK(scenarioToJson(s, {}, {})["plant_substeps"] == 3);
}

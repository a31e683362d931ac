// The robot file's actuator and joint limits in the closed loop (experiments/engine/monitors.hpp):
// torque_limit saturates the command before the plant (actuator_limits saturate), ends the run
// (stop) or is only counted (none), the time series keeps both the command and the applied torque,
// the summary counts the saturated samples per joint; a joint past its range by
// joint_limit_tolerance ends the run at the located instant (joint_limits stop), or is reported.
#include "experiments/engine/run_outputs.hpp"
#include "experiment_test_support.hpp"
#include "sweep_test_support.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <sstream>

using namespace biped;

namespace {

// RABBIT's robot file with `torque_limit = limit` on every actuated joint (its walk needs up to 55 N m).
std::string rabbitWithTorqueLimit(const test::ScratchDir& dir, double limit) {
  std::ifstream in(std::string(BIPED_SOURCE_DIR) + "/biped/robots/rabbit.toml");
  std::ostringstream out;
  std::string line;
  bool in_joint = false;
  while (std::getline(in, line)) {
    if (in_joint && line.rfind("name = ", 0) == 0 && line.find("\"contact\"") == std::string::npos)
      line += "\ntorque_limit = " + std::to_string(limit);
    in_joint = line == "[[joints]]";
    out << line << "\n";
  }
  return dir.write("rabbit_limited.toml", out.str());
}

Scenario scenario(const std::string& file, const std::vector<std::pair<std::string, std::string>>& settings) {
  Scenario s = loadScenario(std::string(BIPED_SOURCE_DIR) + "/experiments/scenarios/" + file);
  for (const auto& [k, v] : settings) applyScenarioSetting(s, k, v);
  return s;
}

ScenarioRun walk(const std::string& file, const std::vector<std::pair<std::string, std::string>>& settings) {
  return experiment_test::session().run(scenario(file, settings));
}

}  // namespace

TEST_CASE("actuator limits: with saturate every applied torque is within its limit, the summary counts saturation") {
  const test::ScratchDir dir("actuator_limits");
  const double limit = 15.0;  // N m: the walk commands up to 28.6 N m in these two steps
  const std::string robot = rabbitWithTorqueLimit(dir, limit);
  const ScenarioRun run = walk("rabbit_walk.toml", {{"robot", robot}, {"controller", "ctc"}, {"gait.steps", "2"}});
  const SimulationResult& r = run.result;
  INFO(r.status << ": " << r.error);
  REQUIRE_FALSE(r.records.empty());
  double peak_applied = 0.0, peak_commanded = 0.0;
  int saturated_rows = 0;
  for (const SampleRecord& s : r.records) {
    for (int j = 1; j < s.tau.size(); ++j) {
      REQUIRE(std::abs(s.tau[j]) <= limit);
      peak_applied = std::max(peak_applied, std::abs(s.tau[j]));
      peak_commanded = std::max(peak_commanded, std::abs(s.tau_commanded[j]));
      // Applied: the command, clamped.
      REQUIRE(s.tau[j] == std::max(-limit, std::min(limit, s.tau_commanded[j])));
      saturated_rows += std::abs(s.tau_commanded[j]) > limit;
    }
  }
  INFO("peak commanded " << peak_commanded << " N m, applied " << peak_applied << " N m");
  CHECK(peak_commanded > limit);
  CHECK(peak_applied == limit);
  CHECK(saturated_rows > 0);
  const ActuatorMetrics& a = r.actuators;
  CHECK(a.saturated_samples[0] == 0);  // the passive contact: no actuator, no limit
  CHECK(std::isinf(a.torque_limit_Nm[0]));
  // Over the control samples (the recorded event rows repeat their interval's command).
  CHECK(a.saturated_samples.tail(4).sum() > 0);
  CHECK(a.saturated_samples.tail(4).maxCoeff() <= r.samples);
  CHECK(a.peak_abs_commanded_Nm.tail(4).maxCoeff() == peak_commanded);
  const nlohmann::ordered_json summary = summaryJson(run);
  CHECK(summary["configuration"]["actuator_limits"] == "saturate");
  CHECK(summary["actuators"]["torque_limit"][0].is_null());
  CHECK(summary["actuators"]["torque_limit"][1] == limit);
  CHECK(summary["actuators"]["saturated_samples"][1] == a.saturated_samples[1]);
  // The controller reads the limits through the nominal model.
  const PreparedRun p = experiment_test::session().prepare(scenario("rabbit_walk.toml", {{"robot", robot}}));
  const NominalModel nominal(p.robot, Stance::Right);
  CHECK(nominal.torqueLimit(1) == limit);
  CHECK(std::isinf(nominal.torqueLimit(0)));
}

TEST_CASE("actuator limits: stop ends the run at the first command beyond a limit, none applies it") {
  const test::ScratchDir dir("actuator_limits_stop");
  const double limit = 15.0;
  const std::string robot = rabbitWithTorqueLimit(dir, limit);
  const ScenarioRun stopped =
      walk("rabbit_walk.toml", {{"robot", robot}, {"controller", "ctc"}, {"gait.steps", "2"}, {"actuator_limits", "stop"}});
  const SimulationResult& r = stopped.result;
  INFO(r.error);
  REQUIRE(r.status == RunStatus::ActuatorLimit);
  CHECK_THAT(r.error, Catch::Contains("was commanded") && Catch::Contains("beyond its torque_limit 15 N m") &&
                          Catch::Contains(" at t = "));
  REQUIRE_FALSE(r.records.empty());
  const SampleRecord& last = r.records.back();
  CHECK(last.t == r.end_time);
  CHECK(last.tau_commanded.tail(4).cwiseAbs().maxCoeff() > limit);
  CHECK(last.tau.tail(4).cwiseAbs().maxCoeff() == limit);  // clamped on its last sample too
  CHECK(r.actuators.saturated_samples.sum() >= 1);

  const ScenarioRun unlimited =
      walk("rabbit_walk.toml", {{"robot", robot}, {"controller", "ctc"}, {"gait.steps", "2"}, {"actuator_limits", "none"}});
  REQUIRE(unlimited.result.status == RunStatus::Ok);
  double peak = 0.0;
  for (const SampleRecord& s : unlimited.result.records) {
    REQUIRE(s.tau == s.tau_commanded);
    peak = std::max(peak, s.tau.tail(4).cwiseAbs().maxCoeff());
  }
  CHECK(peak > limit);
  CHECK(unlimited.result.actuators.saturated_samples.sum() > 0);  // counted, not applied

  Scenario s = scenario("rabbit_walk.toml", {});
  CHECK_THROWS_WITH(applyScenarioSetting(s, "actuator_limits", "clip"),
                    Catch::Contains("actuator_limits") && Catch::Contains("saturate") && Catch::Contains("none"));
  CHECK_THROWS_WITH(applyScenarioSetting(s, "joint_limits", "warn"),
                    Catch::Contains("joint_limits") && Catch::Contains("record"));
  CHECK_THROWS_WITH(applyScenarioSetting(s, "joint_limit_tolerance", "-1"), Catch::Contains("joint_limit_tolerance"));
  CHECK_THROWS_WITH(applyScenarioSetting(s, "touchdown_control", "later"),
                    Catch::Contains("touchdown_control") && Catch::Contains("hold"));
}

TEST_CASE("joint limits: stop ends the run where a joint passes its range by the tolerance, record reports it") {
  // The former nine-link passive-toe gait (gaits/periodic/nine_link_unlimited.toml, 12 kN m: no
  // actuator limits): its stance ankle goes 1.6e-4 rad past its range at the impacts (measured),
  // inside the default joint_limit_tolerance; with no tolerance the walk stops there.
  const std::vector<std::pair<std::string, std::string>> old_gait = {
      {"controller", "ctc"}, {"gait.steps", "3"}, {"gait.file", "gaits/periodic/nine_link_unlimited.toml"},
      {"actuator_limits", "none"}};
  const auto with = [&](std::vector<std::pair<std::string, std::string>> more) {
    more.insert(more.begin(), old_gait.begin(), old_gait.end());
    return more;
  };
  const ScenarioRun recorded = walk("nine_link_walk.toml", with({{"joint_limits", "record"}}));
  REQUIRE(recorded.result.status == RunStatus::Ok);
  const JointLimitMetrics& m = recorded.result.joint_limits;
  REQUIRE(m.first_exit_joint >= 0);
  INFO("first exit: joint " << m.first_exit_joint << " at " << m.first_exit_time_s << " s, q = " << m.first_exit_value_rad);
  CHECK(m.max_excursion_rad.maxCoeff() > 0.0);
  CHECK(m.max_excursion_rad.maxCoeff() < 1e-3);  // the default tolerance: the shipped walk stops nowhere
  const nlohmann::ordered_json summary = summaryJson(recorded);
  CHECK(summary["joint_limits"]["limits"] == "record");
  CHECK(summary["joint_limits"]["first_exit"]["joint"] == recorded.result.joint_names[m.first_exit_joint]);

  const ScenarioRun stopped = walk("nine_link_walk.toml", with({{"joint_limit_tolerance", "0"}}));
  const SimulationResult& r = stopped.result;
  INFO(r.error);
  REQUIRE(r.status == RunStatus::JointLimit);
  const int j = r.joint_limits.first_exit_joint;
  REQUIRE(j >= 0);
  CHECK(r.end_time <= m.first_exit_time_s);  // located before the sample that first saw it
  CHECK_THAT(r.error, Catch::Contains("joint " + r.joint_names[j] + " left its range") && Catch::Contains(" at t = "));
  const SampleRecord& last = r.records.back();
  CHECK(last.t == r.end_time);
  const RobotDescription& robot = experiment_test::session().prepare(scenario("nine_link_walk.toml", {})).robot->description();
  const double lower = robot.joints[j].lower_rad, upper = robot.joints[j].upper_rad;
  const double distance = std::min(std::abs(last.q[j] - lower), std::abs(last.q[j] - upper));
  CHECK(distance <= 1e-9);  // on its limit

  const ScenarioRun ignored =
      walk("nine_link_walk.toml", with({{"joint_limit_tolerance", "0"}, {"joint_limits", "none"}}));
  CHECK(ignored.result.status == RunStatus::Ok);
  CHECK(ignored.result.joint_limits.first_exit_joint == -1);
}

// Walking with the passive stance toe (docs/gaits.md): the shipped periodic gaits tracked in the
// closed loop with tau_0 = 0 by every controller on the nominal plant; the post-impact phase rate
// stays at the orbit's fixed point, a walk released at rest converges to it step by step, the
// stance contact stays inside the friction cone; the per-sample work allocates nothing; the `hzd`
// gait's parameters are checked by name.
#include "experiments/engine/run_outputs.hpp"
#include "gaits/zero_dynamics_gait.hpp"
#include "experiment_test_support.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace biped;

namespace {

struct RobotRegistries {
  RobotDescription robot;
  ControllerRegistry controllers{"controller"};
  gaits::GaitRegistry gaits{"gait"};
  explicit RobotRegistries(const std::string& path) : robot(loadRobotDescription(path)) {
    registerBuiltinControllers(controllers, robot);
    gaits::registerBuiltinGaits(gaits, robot);
  }
};

const RobotRegistries& rabbit() {
  static const RobotRegistries r(rabbitRobotPath());
  return r;
}
const RobotRegistries& nineLink() {
  static const RobotRegistries r(defaultRobotPath());
  return r;
}

Scenario walk(const std::string& file, const std::vector<std::pair<std::string, std::string>>& settings) {
  Scenario s = loadScenario(std::string(BIPED_SOURCE_DIR) + "/experiments/scenarios/" + file);
  for (const auto& [k, v] : settings) applyScenarioSetting(s, k, v);
  return s;
}

// thetadot just after each impact (the first sample of every step), from the records.
std::vector<double> postImpactPhaseRates(const SimulationResult& r, const gaits::ZeroDynamicsGait& gait) {
  std::vector<double> out;
  int step = -1;
  for (const SampleRecord& s : r.records)
    if (s.step != step) {
      step = s.step;
      out.push_back(gait.constraints().phaseRate(s.qdot));
    }
  return out;
}

}  // namespace

TEST_CASE("every controller walks the shipped gaits on the nominal plant, on the orbit, inside the friction cone") {
  // How close the post-impact phase rate stays to the fixed point: touchdowns are located, so what
  // is left is the sampled controllers' O(h) tracking error (measured, relative: RABBIT 6.8e-5 with
  // CTC and backstepping, 2.5e-4 with IABC; nine-link 2.1e-3 to 2.8e-3, its toe rolling fast at
  // the end of its step).
  struct Case {
    const RobotRegistries* reg;
    const char* file;
    double rate_tolerance;
  };
  for (const Case& c : {Case{&rabbit(), "rabbit_walk.toml", 5e-4}, Case{&nineLink(), "nine_link_walk.toml", 5e-3}}) {
    for (const char* controller : {"ctc", "iabc", "backstepping"}) {
      INFO(c.file << ", " << controller);
      const Scenario s = walk(c.file, {{"controller", controller}, {"gait.steps", "8"}});
      const PreparedRun p = experiment_test::session().prepare(s);
      const auto& gait = dynamic_cast<const gaits::ZeroDynamicsGait&>(*p.gait);
      const SimulationResult r = simulateClosedLoop(p.robot, s.levels, *p.gait, *p.controller, s.simulation);
      INFO(r.status << ": " << r.error);
      REQUIRE(r.status == RunStatus::Ok);
      CHECK(r.steps_completed == 8);
      CHECK(r.contact.violating_samples == 0);
      CHECK(r.contact.peak_friction_ratio < 0.6);
      CHECK(r.contact.min_normal_force_N > 0.0);
      for (const SampleRecord& rec : r.records) REQUIRE(rec.tau[0] == 0.0);  // the passive toe, exactly
      // Every step is the design's length (within the tracking error: 1.5e-4 m measured, IABC on
      // RABBIT) and the phase rate after every impact the fixed point's.
      double previous_x = 0.0;
      for (const TouchdownRecord& td : r.touchdowns) {
        CHECK(td.x_world - previous_x == Approx(gait.stepLength()).margin(3e-4));
        previous_x = td.x_world;
      }
      const double fixed = gait.constraints().phaseRate(gait.sample(1, 0.0).qdot_d);
      for (double rate : postImpactPhaseRates(r, gait)) CHECK(rate == Approx(fixed).epsilon(c.rate_tolerance));
    }
  }
}

TEST_CASE("the shipped nine-link gait walks 50 steps with every controller within the robot's limits") {
  // The walk the issue asks of the paper's robot on its passive toe, on the nominal plant, judged by
  // a plant that applies the limits: actuator_limits = stop ends a run at the first command beyond
  // a joint's torque_limit, joint_limits = stop at the first joint out of its range. Measured
  // (IABC; the gait designed for the least cost of transport 30 % inside every torque limit): peak
  // torques 70/140/177/29/116/59/4.2/1.4 N m against 100/200/250/250/250/250/200/100, actuated
  // joint speeds up to 9.80 rad/s, friction ratio 0.308, cost of transport 0.114 (every controller
  // within 2 N m of these peaks and at 0.114).
  const RobotDescription& robot = nineLink().robot;
  const double weight_N = buildChainModel(robot, robot.reference_stance).mass_nominal_kg.sum() * robot.gravity_mps2;
  for (const char* controller : {"iabc", "ctc", "ctc_matched", "backstepping"}) {
    INFO(controller);
    const Scenario s = walk("nine_link_walk.toml", {{"controller", controller}, {"actuator_limits", "stop"}});
    REQUIRE(s.simulation.joint_limits == SimulationSettings::JointLimits::Stop);
    const PreparedRun p = experiment_test::session().prepare(s);
    const SimulationResult r = simulateClosedLoop(p.robot, s.levels, *p.gait, *p.controller, s.simulation);
    INFO(r.status << ": " << r.error);
    REQUIRE(r.status == RunStatus::Ok);
    CHECK(r.steps_completed == 50);
    CHECK(r.contact.violating_samples == 0);
    CHECK(r.contact.peak_friction_ratio < 0.6);
    double positive_work_J = 0.0, fastest = 0.0;
    for (std::size_t k = 0; k < r.records.size(); ++k) {
      const SampleRecord& rec = r.records[k];
      for (int j = 1; j < static_cast<int>(robot.joints.size()); ++j) {
        REQUIRE(std::abs(rec.tau[j]) <= robot.joints[j].torque_limit_Nm);
        fastest = std::max(fastest, std::abs(rec.qdot[j]));
        if (k + 1 < r.records.size())
          positive_work_J += std::max(0.0, rec.tau[j] * rec.qdot[j]) * (r.records[k + 1].t - rec.t);
      }
    }
    const double distance_m = r.touchdowns.back().x_world;
    const double cost_of_transport = positive_work_J / (weight_N * distance_m);
    INFO("fastest actuated joint " << fastest << " rad/s, cost of transport " << cost_of_transport);
    CHECK(fastest <= 10.0);
    CHECK(cost_of_transport <= 0.5);
    CHECK(distance_m == Approx(50 * 0.4).epsilon(1e-3));
    // The run's own record of the positive work (summary.json positive_work, over the control
    // intervals) is this integral over the recorded rows (events split a few intervals).
    CHECK(r.metrics.positive_work.sum() == Approx(positive_work_J).epsilon(1e-3));
  }
}

// RABBIT's walk released at rest, with CTC, at a sample period: its post-impact phase rates.
struct WalkFromRest {
  PreparedRun prepared;
  std::vector<double> rates;
  const gaits::ZeroDynamicsGait& gait() const { return dynamic_cast<const gaits::ZeroDynamicsGait&>(*prepared.gait); }
};

WalkFromRest walkFromRest(const std::string& sample_period, int steps) {
  const Scenario s = walk("rabbit_walk.toml", {{"controller", "ctc"}, {"gait.steps", std::to_string(steps)},
                                               {"gait.start", "rest"}, {"sample_period", sample_period}});
  WalkFromRest w{experiment_test::session().prepare(s), {}};
  const PreparedRun& p = w.prepared;
  const SimulationResult r = simulateClosedLoop(p.robot, p.levels, *p.gait, *p.controller, p.simulation);
  INFO(r.status << ": " << r.error);
  REQUIRE(r.status == RunStatus::Ok);
  CHECK(r.records.front().qdot.cwiseAbs().maxCoeff() == 0.0);
  w.rates = postImpactPhaseRates(r, w.gait());
  return w;
}

// The mean of the post-impact phase rate over the last `count` steps.
double lastMean(const std::vector<double>& rates, std::size_t count) {
  double sum = 0.0;
  for (std::size_t k = rates.size() - count; k < rates.size(); ++k) sum += rates[k];
  return sum / static_cast<double>(count);
}

// The largest step-to-step change of the post-impact phase rate over the last `count` steps.
double lastChanges(const std::vector<double>& rates, std::size_t count) {
  double largest = 0.0;
  for (std::size_t k = rates.size() - count; k < rates.size(); ++k)
    largest = std::max(largest, std::abs(rates[k] - rates[k - 1]));
  return largest;
}

TEST_CASE("released at rest, the closed loop converges to the orbit at the rate of its multiplier") {
  // zeta = (kappa thetadot)^2 / 2 shrinks by delta^2 per step near the orbit, so the distance in
  // thetadot+ shrinks by the multiplier delta, and so do the steps' changes. Touchdowns are located:
  // what is left is the sampled controller's. Its zero-order hold leaves the outputs off their
  // constraints, which puts the closed loop's fixed point off the designed one (measured, as the
  // mean of the last 8 steps: 4.6e-7 rad/s at h = 0.25 ms, 1.5e-7 at h / 2, 2.6e-8 at h / 4); and
  // where the impact falls between two samples changes from step to step, which dithers thetadot+
  // by about as much (4.4e-7 rad/s, 2.6e-7 at h / 2): the mean over those steps tells the offset
  // from the dither. Both shrink with h.
  const WalkFromRest w = walkFromRest("0.00025", 32);
  const std::vector<double>& rates = w.rates;
  const gaits::ZeroDynamicsGait& gait = w.gait();
  REQUIRE(rates.size() == 32);
  const double fixed = gait.constraints().phaseRate(gait.sample(1, 0.0).qdot_d);
  std::string text;
  for (double rate : rates) text += std::to_string(rate - fixed) + " ";
  INFO("thetadot+ - fixed point, per step: " << text << "; multiplier " << gait.multiplier());
  int checked = 0;
  for (std::size_t k = 1; k + 2 < rates.size(); ++k) {
    const double change = rates[k + 1] - rates[k], next = rates[k + 2] - rates[k + 1];
    if (std::abs(next) < 1e-5) break;  // ten times the dither
    INFO("step " << k << ": thetadot+ changes by " << change << " then " << next << " rad/s");
    CHECK(next / change == Approx(gait.multiplier()).margin(0.03));  // measured 0.550-0.580
    ++checked;
  }
  CHECK(checked >= 12);  // from 0.06 down to 2e-5 rad/s (before: to the 1e-2 floor of detection at samples)
  const WalkFromRest finer = walkFromRest("0.000125", 32);
  const double distance = std::abs(lastMean(rates, 8) - fixed), finer_distance = std::abs(lastMean(finer.rates, 8) - fixed);
  const double dither = lastChanges(rates, 8), finer_dither = lastChanges(finer.rates, 8);
  INFO("after 32 steps, at h = 0.25 ms and 0.125 ms: mean distance of the last 8 steps to the designed fixed "
       "point " << distance << ", " << finer_distance << " rad/s; changes over them up to " << dither << ", "
       << finer_dither << " rad/s");
  CHECK(distance < 1e-6);
  CHECK(finer_distance < 0.5 * distance);
  CHECK(dither < 1e-6);
  CHECK(finer_dither < dither);
}

TEST_CASE("the hzd gait's per-sample work allocates nothing") {
  Scenario s = walk("rabbit_walk.toml", {{"controller", "iabc"}, {"gait.steps", "4"}});
  s.simulation.keep_samples = false;
  const PreparedRun p = experiment_test::session().prepare(s);
  auto allocations = [&](double duration) {
    SimulationResult r;
    const long used = experiment_test::runAllocations(p, duration, r);
    REQUIRE(r.status == RunStatus::Ok);
    return used;
  };
  CHECK(allocations(0.3) == allocations(0.6));  // within the first step: no touchdown in either
}

TEST_CASE("the hzd gait's parameters are refused by name") {
  const auto make = [](const RobotRegistries& reg, std::map<std::string, std::string> p) {
    return reg.gaits.find("hzd").make(reg.gaits.resolve("hzd", p));
  };
  CHECK_THROWS_WITH(make(rabbit(), {{"file", "/nonexistent/gait.toml"}}), Catch::Contains("cannot open the gait file"));
  CHECK_THROWS_WITH(make(rabbit(), {{"file", "gaits/periodic/nine_link.toml"}}),
                    Catch::Contains("not 'rabbit'"));
  CHECK_THROWS_WITH(make(rabbit(), {{"start", "running"}}), Catch::Contains("orbit") && Catch::Contains("rest"));
  CHECK_THROWS_WITH(make(rabbit(), {{"steps", "0"}}), Catch::Contains("steps"));
  CHECK(make(nineLink(), {})->stateDependent());  // the default file is the robot's shipped gait
}

TEST_CASE("record_every thins the time series and keeps each step's first sample, not the metrics") {
  Scenario full = walk("rabbit_walk.toml", {{"controller", "ctc"}, {"gait.steps", "3"}});
  Scenario thin = full;
  applyScenarioSetting(thin, "record_every", "7");
  const PreparedRun p = experiment_test::session().prepare(full);
  const PreparedRun q = experiment_test::session().prepare(thin);
  const SimulationResult a = simulateClosedLoop(p.robot, full.levels, *p.gait, *p.controller, full.simulation);
  const SimulationResult b = simulateClosedLoop(q.robot, thin.levels, *q.gait, *q.controller, thin.simulation);
  REQUIRE(a.status == RunStatus::Ok);
  REQUIRE(b.status == RunStatus::Ok);
  CHECK(b.samples == a.samples);
  CHECK(b.metrics.rms_error == a.metrics.rms_error);
  CHECK(b.metrics.peak_torque == a.metrics.peak_torque);
  CHECK(b.records.size() < a.records.size() / 6);
  // A walk ends at its last touchdown, which no sample before it can know: within 7 samples.
  CHECK(a.records.back().t - b.records.back().t < 7 * full.simulation.sample_period_s);
  // The first sample of every step is there, and every kept record is the full run's.
  std::size_t j = 0;
  int step = -1;
  for (const SampleRecord& r : a.records) {
    const bool first = r.step != step;
    step = r.step;
    if (j < b.records.size() && b.records[j].t == r.t) {
      CHECK(b.records[j].q == r.q);
      ++j;
    } else {
      CHECK_FALSE(first);
    }
  }
  CHECK(j == b.records.size());
  CHECK_THROWS_WITH(applyScenarioSetting(thin, "record_every", "0"), Catch::Contains("record_every"));
}

TEST_CASE("a run of the hzd gait says whether it is on the ground its gait was designed for") {
  // rabbit.toml is designed for the scenarios' default floor (mu 0.6, no normal-force floor).
  const ScenarioRun same = experiment_test::session().run(walk("rabbit_walk.toml", {{"duration", "0.01"}}));
  REQUIRE(same.gait_ground);
  CHECK(same.gait_ground->friction_coefficient == 0.6);
  const nlohmann::ordered_json ground = summaryJson(same)["ground"];
  CHECK(ground["friction_coefficient"] == 0.6);
  CHECK(ground["gait_designed_for"]["friction_coefficient"] == 0.6);
  CHECK(ground["same_as_gait"] == true);
  const ScenarioRun other =
      experiment_test::session().run(walk("rabbit_walk.toml", {{"duration", "0.01"}, {"friction_coefficient", "0.5"}}));
  CHECK(summaryJson(other)["ground"]["friction_coefficient"] == 0.5);
  CHECK(summaryJson(other)["ground"]["same_as_gait"] == false);
  // A gait planned for no particular floor has none to compare.
  const ScenarioRun planned = experiment_test::session().run(walk("walking.toml", {{"duration", "0.01"}}));
  CHECK_FALSE(planned.gait_ground);
  CHECK(summaryJson(planned)["ground"]["same_as_gait"].is_null());
}

TEST_CASE("the contact torque filter keeps IABC's nine-link walk on the floor under the paper's uncertainty") {
  // alpha = beta = 0.05 (Table 1's masses clamped at the floor): IABC alone corrects the tracking
  // error after an impact so hard that the stance contact slips (measured: step 4, friction ratio
  // 0.87); with the filter between the law and the actuators the predicted ground force stays inside
  // its 0.45 cone and the walk goes on (measured: 10 of 10 steps, 50 of 50 in the uncertainty sweep,
  // peak friction ratio 0.45).
  const auto run = [](const std::string& filter) {
    const Scenario s = walk("nine_link_walk.toml", {{"controller", "iabc"}, {"alpha", "0.05"}, {"beta", "0.05"},
                                                     {"mass_policy", "clamp"}, {"gait.steps", "10"},
                                                     {"torque_filter", filter}});
    const PreparedRun p = experiment_test::session().prepare(s);
    return simulateClosedLoop(p.robot, s.levels, *p.gait, *p.controller, s.simulation);
  };
  const SimulationResult alone = run("none");
  INFO("alone: " << alone.status << " after " << alone.steps_completed << " steps: " << alone.error);
  CHECK(alone.status == RunStatus::Slip);
  CHECK(alone.steps_completed <= 5);
  const SimulationResult filtered = run("contact");
  INFO("filtered: " << filtered.status << " after " << filtered.steps_completed << " steps: " << filtered.error);
  REQUIRE(filtered.status == RunStatus::Ok);
  CHECK(filtered.steps_completed == 10);
  CHECK(filtered.contact.peak_friction_ratio < 0.6);
  // The filter's own record: samples where it acted, and the torque it changed.
  const auto& names = filtered.diagnostic_names;
  const auto active = std::find(names.begin(), names.end(), "filter_active");
  REQUIRE(active != names.end());
  const std::size_t a = static_cast<std::size_t>(active - names.begin());
  int acted = 0;
  for (const SampleRecord& rec : filtered.records) acted += rec.diagnostics[a] > 0 ? 1 : 0;
  INFO(acted << " of " << filtered.records.size() << " samples filtered");
  CHECK(acted > 0);
  CHECK(acted < static_cast<int>(filtered.records.size()) / 2);
}

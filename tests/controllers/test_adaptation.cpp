// The adaptation law (23) and its Remark-1 variants as integrated by the controller (forward
// Euler at the control rate), the d floor, and the seeded initialization of Section 4.
#include "controller_test_support.hpp"
#include "controllers/adaptive_backstepping.hpp"
#include "controllers/controller_registry.hpp"
#include "controllers/srwnn_adaptation.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <utility>
#include <vector>

using namespace biped;

namespace {

Srwnn::Weights someWeights() {
  Srwnn::Weights W;
  W << 0.3, -0.8, 0.5, -0.2, 0.7, 0.4, 0.25, -0.6, 0.9;
  return W;
}

Srwnn::Weights someGradient() {
  Srwnn::Weights G;
  G << 1.9, -0.4, 0.05, -0.3, 0.12, 0.02, -0.01, 0.07, 0.2;
  return G;
}

// n forward-Euler steps of the law with Z2 = 0 and a fixed gradient.
Srwnn::Weights decay(const Srwnn::Weights& W0, const AdaptationSettings& s, double dt, int n) {
  Srwnn::Weights W = W0;
  for (int i = 0; i < n; ++i) W = advanceWeights(W, adaptationRate(W, someGradient(), 0.0, s), dt, s);
  return W;
}

}  // namespace

TEST_CASE("Adaptation rate is eq. (23) and its Remark-1 variants") {
  const Srwnn::Weights W = someWeights(), Theta = someGradient();
  AdaptationSettings s;
  s.lambda = 0.3;
  s.sigma = 0.05;
  const double z2 = -1.7;
  s.modification = RobustModification::Sigma;
  CHECK((adaptationRate(W, Theta, z2, s) - (0.3 * Theta * z2 - 0.05 * 0.3 * W)).norm() < 1e-15);
  s.modification = RobustModification::EModification;
  CHECK((adaptationRate(W, Theta, z2, s) - (0.3 * Theta * z2 - 0.05 * 0.3 * 1.7 * W)).norm() < 1e-15);
  s.modification = RobustModification::Projection;
  CHECK((adaptationRate(W, Theta, z2, s) - 0.3 * Theta * z2).norm() < 1e-15);
}

TEST_CASE("With Z2 = 0 the weights decay as exp(-sigma lambda t)") {
  AdaptationSettings s;
  s.lambda = 2.0;
  s.sigma = 0.5;  // sigma lambda = 1/s, so one second is one time constant
  s.d_floor = 1e-9;
  const double dt = 1e-3;
  const int n = 1000;
  const Srwnn::Weights W0 = someWeights();
  const Srwnn::Weights W = decay(W0, s, dt, n);
  // Forward Euler gives the discrete decay exactly (to rounding)...
  const double discrete = std::pow(1.0 - s.sigma * s.lambda * dt, n);
  CHECK((W - discrete * W0).cwiseAbs().maxCoeff() <= 1e-13);
  // ...which is exp(-sigma lambda t) to within n (sigma lambda dt)^2 / 2 = 5e-4 relative.
  const double t = n * dt, continuous = std::exp(-s.sigma * s.lambda * t);
  CHECK(std::abs(discrete / continuous - 1.0) < 5.1e-4);
  CHECK((W - continuous * W0).cwiseAbs().maxCoeff() <= 5.1e-4 * W0.cwiseAbs().maxCoeff());

  // The paper's gains (sigma lambda = 1e-5 /s) at a 0.1 ms period over 10 s: indistinguishable.
  s.lambda = 0.01;
  s.sigma = 0.001;
  const Srwnn::Weights Wp = decay(W0, s, 1e-4, 100000);
  CHECK((Wp - std::exp(-1e-5 * 10.0) * W0).cwiseAbs().maxCoeff() < 1e-12);
}

TEST_CASE("IABC with Z2 = 0: ||W_hat_l|| decays as (1 - sigma lambda dt)^n at every joint") {
  for (const RobotDescription* robot : test::shippedRobots()) {
    const int actuated = robot->dof() - 1;
    // lambda = 2 on the first half of the actuated joints, 1 on the others.
    std::string lambda;
    for (int l = 1; l <= actuated; ++l) lambda += (l > 1 ? "," : "") + std::string(2 * l <= actuated ? "2" : "1");
    const ControllerRegistry registry = test::builtinRegistry(*robot);
    auto controller = registry.create("iabc", {{"sigma", "0.5"}, {"lambda", lambda}, {"d_floor", "1e-9"}});
    const BipedDynamics dynamics = test::nominalDynamics(Stance::Right, *robot);
    controller->reset(dynamics.nominalModel(), true);

    std::mt19937 rng(5);
    const double dt = 1e-3;
    std::vector<double> initial_norm(actuated + 1);
    for (int n = 0; n <= 500; ++n) {
      ControlInput in = test::randomInput(rng, n * dt, n == 0 ? 0.0 : dt, *robot);
      // Exactly on the reference: Z1 = 0 and Z2 = Z1' + K1 Z1 = 0, so only the leakage acts.
      in.reference.q = in.q;
      in.reference.qdot = in.qdot;
      const ControlOutput out = test::outputAt(*controller, dynamics.nominalModel(), in);
      for (int l = 1; l <= actuated; ++l) {
        const double norm = out.weight_norm[l];
        if (n == 0) {
          initial_norm[l] = norm;
          continue;
        }
        const double sigma_lambda = 0.5 * (2 * l <= actuated ? 2.0 : 1.0);
        const double expected = std::pow(1.0 - sigma_lambda * dt, n) * initial_norm[l];
        INFO(robot->name << ", joint " << l << ", sample " << n);
        REQUIRE(norm == Approx(expected).epsilon(1e-12));
      }
    }
  }
}

TEST_CASE("e-modification has no leakage when Z2 = 0, projection keeps ||W|| within the bound") {
  AdaptationSettings s;
  s.lambda = 1.0;
  s.sigma = 0.5;
  s.modification = RobustModification::EModification;
  CHECK((decay(someWeights(), s, 1e-3, 100) - someWeights()).norm() == 0.0);

  s.modification = RobustModification::Projection;
  s.weight_bound = 3.0;
  Srwnn::Weights W = someWeights();
  for (int i = 0; i < 200; ++i) {
    W = advanceWeights(W, adaptationRate(W, someGradient(), 5.0, s), 1e-2, s);
    REQUIRE(W.norm() <= s.weight_bound * (1 + 1e-12) + s.d_floor * std::sqrt(2.0));
  }
  CHECK(W.norm() > 0.99 * s.weight_bound);  // the gradient push reaches the boundary
}

TEST_CASE("The d floor keeps every dilation at or above d_floor") {
  AdaptationSettings s;
  s.d_floor = 0.05;
  Srwnn::Weights rate = Srwnn::Weights::Zero();
  rate[Srwnn::d(0, 0)] = -100.0;  // would drive d_11 far below zero in one step
  const Srwnn::Weights W = advanceWeights(someWeights(), rate, 1e-2, s);
  CHECK(W[Srwnn::d(0, 0)] == 0.05);
  CHECK(W[Srwnn::d(0, 1)] == someWeights()[Srwnn::d(0, 1)]);
}

TEST_CASE("Initial weights: seeded, in the ranges of Section 4") {
  const SrwnnInitialization init;  // [-1, 1], d in (0, 1], theta = 0
  SeededUniform a(42), b(42), c(43);
  const Srwnn::Weights Wa = drawInitialWeights(init, 1e-3, a), Wb = drawInitialWeights(init, 1e-3, b),
                       Wc = drawInitialWeights(init, 1e-3, c);
  CHECK((Wa - Wb).norm() == 0.0);
  CHECK((Wa - Wc).norm() > 0.0);
  SeededUniform many(7);
  for (int n = 0; n < 2000; ++n) {
    const Srwnn::Weights W = drawInitialWeights(init, 1e-3, many);
    for (int k = 0; k < 2; ++k) {
      REQUIRE(std::abs(W[Srwnn::a(k)]) <= 1.0);
      REQUIRE(std::abs(W[Srwnn::m(0, k)]) <= 1.0);
      REQUIRE(W[Srwnn::d(0, k)] >= 1e-3);
      REQUIRE(W[Srwnn::d(0, k)] <= 1.0);
      REQUIRE(W[Srwnn::theta(0, k)] == 0.0);
    }
    REQUIRE(std::abs(W[Srwnn::w(0)]) <= 1.0);
  }
}

TEST_CASE("The seed parameter makes IABC runs reproducible") {
  ControllerRegistry registry("controller");
  registerBuiltinControllers(registry);
  const BipedDynamics dynamics = test::nominalDynamics(Stance::Right);
  const auto run = [&](const std::string& seed) {
    auto controller = registry.create("iabc", {{"seed", seed}});
    controller->reset(dynamics.nominalModel(), true);
    std::mt19937 rng(11);
    VectorN tau = VectorN::Zero(9);
    for (int n = 0; n < 20; ++n) tau += test::torqueAt(*controller, dynamics.nominalModel(), test::randomInput(rng, n * 1e-4, 1e-4));
    return tau;
  };
  CHECK((run("3") - run("3")).norm() == 0.0);
  CHECK((run("3") - run("4")).norm() > 0.0);
}

// ---------------------------------------------------------------- the observer study's options
// (docs/controllers.md, "Options beyond the paper"): adaptation_normalization, input_scaling,
// output_scale. Each test fails if its option were ignored or computed otherwise.

TEST_CASE("Normalized adaptation divides the gradient term by 1 + |Theta|^2, not the leakage") {
  const Srwnn::Weights W = someWeights(), Theta = someGradient();
  AdaptationSettings s;
  s.lambda = 0.3;
  s.sigma = 0.05;
  const double z2 = -1.7;
  // By hand: |Theta|^2 = 3.9223, so the gradient term is 0.3 (-1.7) Theta / 4.9223.
  s.normalization = AdaptationNormalization::Normalized;
  s.modification = RobustModification::Sigma;
  const Srwnn::Weights sigma_rate = adaptationRate(W, Theta, z2, s);
  CHECK(sigma_rate[0] == Approx(0.3 * -1.7 * 1.9 / 4.9223 - 0.05 * 0.3 * 0.3).epsilon(1e-14));  // -0.2013592
  CHECK(sigma_rate[0] == Approx(-0.20135919184121245).epsilon(1e-14));
  CHECK(sigma_rate[8] == Approx(-0.03422202019381184).epsilon(1e-14));
  s.modification = RobustModification::EModification;
  CHECK(adaptationRate(W, Theta, z2, s)[0] == Approx(-0.20450919184121244).epsilon(1e-14));
  s.modification = RobustModification::Projection;
  CHECK((adaptationRate(W, Theta, z2, s) - 0.3 * -1.7 * Theta / 4.9223).norm() < 1e-15);
  // With Z2 = 0 only the leakage acts, as without normalization.
  s.modification = RobustModification::Sigma;
  const Srwnn::Weights leak = adaptationRate(W, Theta, 0.0, s);
  CHECK((leak + 0.05 * 0.3 * W).norm() < 1e-16);
  // none is eq. (23) as printed, bit for bit.
  s.normalization = AdaptationNormalization::None;
  CHECK((adaptationRate(W, Theta, z2, s) - (0.3 * Theta * z2 - 0.05 * 0.3 * W)).norm() < 1e-15);
  CHECK(adaptationNormalizationFromString("none") == AdaptationNormalization::None);
  CHECK(adaptationNormalizationFromString("normalized") == AdaptationNormalization::Normalized);
  CHECK_THROWS_WITH(adaptationNormalizationFromString("unit"), Catch::Contains("valid: none, normalized"));
}

namespace {

// Two samples of iabc replicated by hand from the seeded weights: network inputs, output scale and
// adaptation rule as documented. `scaled` gives each joint's (centre, half-width) or (0, 1).
void checkTwoSamplesByHand(const RobotDescription& robot, const std::map<std::string, std::string>& overrides,
                           const std::vector<std::pair<double, double>>& scaling, const std::vector<double>& scale,
                           AdaptationNormalization normalization) {
  const int actuated = robot.dof() - 1;
  const ControllerRegistry registry = test::builtinRegistry(robot);
  auto controller = registry.create("iabc", overrides);
  auto* iabc = dynamic_cast<AdaptiveBacksteppingController*>(controller.get());
  REQUIRE(iabc != nullptr);
  const BipedDynamics dynamics = test::nominalDynamics(Stance::Right, robot);
  controller->reset(dynamics.nominalModel(), true);

  const ParameterSet p = registry.resolve("iabc", overrides);
  AdaptationSettings s;
  s.sigma = p.real("sigma");
  s.normalization = normalization;
  const std::vector<double>& lambda = p.realList("lambda");
  const std::vector<double>& K1 = p.realList("K1");
  SeededUniform uniform(1);
  std::vector<Srwnn> nets(actuated);
  SrwnnInitialization init;
  init.weight_min = p.realList("init_weight_range")[0];
  init.weight_max = p.realList("init_weight_range")[1];
  init.d_max = p.real("init_d_max");
  init.theta = p.real("init_theta");
  s.d_floor = p.real("d_floor");
  for (int i = 0; i < actuated; ++i) nets[i].setWeights(drawInitialWeights(init, s.d_floor, uniform));
  std::vector<Srwnn::Weights> rate(actuated, Srwnn::Weights::Zero());

  std::mt19937 rng(21);
  const double dt = 2.5e-4;
  for (int n = 0; n < 2; ++n) {
    const ControlInput in = test::randomInput(rng, n * dt, n == 0 ? 0.0 : dt, robot);
    const ControlOutput out = test::outputAt(*controller, dynamics.nominalModel(), in);
    for (int i = 0; i < actuated; ++i) {
      const int l = i + 1;
      s.lambda = lambda[i];
      nets[i].setWeights(advanceWeights(nets[i].weights(), rate[i], in.dt, s));
      const auto [c, h] = scaling[i];
      const double y = nets[i].step(Srwnn::Input((in.q[l] - c) / h, in.qdot[l] / h));
      const double z2 = (in.qdot[l] - in.reference.qdot[l]) + K1[i] * (in.q[l] - in.reference.q[l]);
      rate[i] = adaptationRate(nets[i].weights(), scale[i] * nets[i].gradient(), z2, s);
      INFO(robot.name << ", sample " << n << ", joint " << l);
      CHECK(out.gamma_hat[l] == Approx(scale[i] * y).epsilon(1e-13));
      CHECK((iabc->network(l).weights() - nets[i].weights()).norm() <= 1e-13 * nets[i].weights().norm());
    }
  }
  // A third sample: the weights advanced with the rate of sample 1 (where the options act).
  test::torqueAt(*controller, dynamics.nominalModel(), test::randomInput(rng, 2 * dt, dt, robot));
  for (int i = 0; i < actuated; ++i) {
    s.lambda = lambda[i];
    const Srwnn::Weights expected = advanceWeights(nets[i].weights(), rate[i], dt, s);
    INFO(robot.name << ", sample 2, joint " << i + 1);
    CHECK((iabc->network(i + 1).weights() - expected).norm() <= 1e-13 * expected.norm());
  }
}

}  // namespace

TEST_CASE("IABC options: input_scaling, output_scale and adaptation_normalization as documented, by hand") {
  for (const RobotDescription* robot : test::shippedRobots()) {
    const int actuated = robot->dof() - 1;
    const std::vector<std::pair<double, double>> raw(actuated, {0.0, 1.0});
    std::vector<std::pair<double, double>> ranged;
    for (int l = 1; l <= actuated; ++l) {
      const JointData& j = robot->joints[l];
      REQUIRE(std::isfinite(j.lower_rad));  // every shipped actuated joint has both limits
      ranged.push_back({0.5 * (j.lower_rad + j.upper_rad), 0.5 * (j.upper_rad - j.lower_rad)});
    }
    if (robot->name == "nine_link") {  // stance_ball's limits [1.2, 3.1] (biped/robots/nine_link.toml)
      CHECK(ranged[0].first == Approx(2.15));
      CHECK(ranged[0].second == Approx(0.95));
    }
    const std::vector<double> one(actuated, 1.0), two_and_half(actuated, 2.5);
    std::vector<double> per_joint;
    std::string per_joint_text;
    for (int l = 1; l <= actuated; ++l) {
      per_joint.push_back(0.5 * l);
      per_joint_text += (l > 1 ? "," : "") + std::to_string(0.5 * l);
    }
    const auto None = AdaptationNormalization::None, Normalized = AdaptationNormalization::Normalized;
    // lambda large enough that the adaptation moves the weights visibly in one sample.
    const std::string lambda = "lambda";
    std::string big;
    for (int l = 1; l <= actuated; ++l) big += (l > 1 ? "," : "") + std::string("1000");
    // defaults: the paper's law
    checkTwoSamplesByHand(*robot, {{lambda, big}}, raw, one, None);
    // normalized
    checkTwoSamplesByHand(*robot, {{lambda, big}, {"adaptation_normalization", "normalized"}}, raw, one, Normalized);
    // joint_range
    checkTwoSamplesByHand(*robot, {{lambda, big}, {"input_scaling", "joint_range"}}, ranged, one, None);
    // one output scale
    checkTwoSamplesByHand(*robot, {{lambda, big}, {"output_scale", "2.5"}}, raw, two_and_half, None);
    // all three, per-joint output scale
    checkTwoSamplesByHand(*robot,
                            {{lambda, big},
                             {"adaptation_normalization", "normalized"},
                             {"input_scaling", "joint_range"},
                             {"output_scale", per_joint_text}},
                            ranged, per_joint, Normalized);
  }
}

TEST_CASE("Each IABC option changes the torques, the defaults are the options off") {
  const ControllerRegistry registry = test::builtinRegistry(test::nineLinkRobot());
  const BipedDynamics dynamics = test::nominalDynamics(Stance::Right);
  const auto run = [&](std::map<std::string, std::string> overrides) {
    overrides["lambda"] = "100,100,100,100,100,100,100,100";
    auto controller = registry.create("iabc", overrides);
    controller->reset(dynamics.nominalModel(), true);
    std::mt19937 rng(3);
    VectorN tau = VectorN::Zero(9);
    for (int n = 0; n < 20; ++n) tau += test::torqueAt(*controller, dynamics.nominalModel(), test::randomInput(rng, n * 1e-4, n ? 1e-4 : 0.0));
    return tau;
  };
  const VectorN base = run({});
  CHECK((run({{"adaptation_normalization", "none"}, {"input_scaling", "none"}, {"output_scale", "1"}}) - base).norm() ==
        0.0);
  CHECK((run({{"output_scale", "1,1,1,1,1,1,1,1"}}) - base).norm() == 0.0);
  // One lambda for every network is the list of eight equal gains.
  auto one = registry.create("iabc", {{"lambda", "100"}});
  auto eight = registry.create("iabc", {{"lambda", "100,100,100,100,100,100,100,100"}});
  one->reset(dynamics.nominalModel(), true);
  eight->reset(dynamics.nominalModel(), true);
  std::mt19937 rng(3);
  for (int n = 0; n < 20; ++n) {
    const ControlInput in = test::randomInput(rng, n * 1e-4, n ? 1e-4 : 0.0);
    REQUIRE((test::torqueAt(*one, dynamics.nominalModel(), in) - test::torqueAt(*eight, dynamics.nominalModel(), in)).norm() ==
            0.0);
  }
  CHECK((run({{"adaptation_normalization", "normalized"}}) - base).norm() > 1e-6);
  CHECK((run({{"input_scaling", "joint_range"}}) - base).norm() > 1e-6);
  CHECK((run({{"output_scale", "3"}}) - base).norm() > 1e-6);
}

TEST_CASE("input_scaling = joint_range leaves a joint without two finite limits unscaled") {
  RobotDescription robot = test::nineLinkRobot();
  robot.joints[3].lower_rad = -std::numeric_limits<double>::infinity();  // stance_knee: upper only
  robot.joints[5].upper_rad = std::numeric_limits<double>::infinity();   // swing_hip: lower only
  const int actuated = robot.dof() - 1;
  std::vector<std::pair<double, double>> scaling;
  for (int l = 1; l <= actuated; ++l) {
    const JointData& j = robot.joints[l];
    if (l == 3 || l == 5) scaling.push_back({0.0, 1.0});
    else scaling.push_back({0.5 * (j.lower_rad + j.upper_rad), 0.5 * (j.upper_rad - j.lower_rad)});
  }
  checkTwoSamplesByHand(robot,
                        {{"lambda", "1000,1000,1000,1000,1000,1000,1000,1000"}, {"input_scaling", "joint_range"}},
                        scaling, std::vector<double>(actuated, 1.0), AdaptationNormalization::None);
}

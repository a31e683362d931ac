// The adaptation law (23) and its Remark-1 variants as integrated by the controller (forward
// Euler at the control rate), the d floor, and the seeded initialization of Section 4.
#include "controller_test_support.hpp"
#include "controllers/adaptive_backstepping.hpp"
#include "controllers/controller_registry.hpp"
#include "controllers/srwnn_adaptation.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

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
    controller->reset(NominalModel(dynamics), true);
    const auto& names = controller->diagnosticNames();
    const auto index = [&](const std::string& name) {
      const auto it = std::find(names.begin(), names.end(), name);
      REQUIRE(it != names.end());
      return it - names.begin();
    };

    std::mt19937 rng(5);
    const double dt = 1e-3;
    std::vector<double> values, initial_norm(actuated + 1);
    for (int n = 0; n <= 500; ++n) {
      ControlInput in = test::randomInput(rng, n * dt, n == 0 ? 0.0 : dt, *robot);
      // Exactly on the reference: Z1 = 0 and Z2 = Z1' + K1 Z1 = 0, so only the leakage acts.
      in.reference.q = in.q;
      in.reference.qdot = in.qdot;
      controller->computeTorque(in);
      controller->diagnostics(values);
      for (int l = 1; l <= actuated; ++l) {
        const double norm = values[index("W_norm" + std::to_string(l))];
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

TEST_CASE("e-modification has no leakage when Z2 = 0; projection keeps ||W|| within the bound") {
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
    controller->reset(NominalModel(dynamics), true);
    std::mt19937 rng(11);
    VectorN tau = VectorN::Zero(9);
    for (int n = 0; n < 20; ++n) tau += controller->computeTorque(test::randomInput(rng, n * 1e-4, 1e-4));
    return tau;
  };
  CHECK((run("3") - run("3")).norm() == 0.0);
  CHECK((run("3") - run("4")).norm() > 0.0);
}

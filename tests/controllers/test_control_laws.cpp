// The laws as control laws: eq. (37) leaves the stance toe without torque at every sample for
// every registered controller, CTC, IABC and the ablation make the nominal plant accelerate
// exactly as their command says, a sample allocates nothing, and reset means what it says; with an
// actuated stance toe every law drives q0 by the shared joint-0 law.
#include "support/allocation_counter.hpp"
#include "controller_test_support.hpp"
#include "controllers/adaptive_backstepping.hpp"
#include "controllers/controller_registry.hpp"
#include "controllers/plugin_loader.hpp"
#include "controllers/underactuation.hpp"

#include <catch2/catch.hpp>

#include <Eigen/LU>


using namespace biped;

namespace {

ControllerRegistry registryWithEverything() {
  ControllerRegistry registry("controller");
  registerBuiltinControllers(registry);
  loadControllerPlugin(EXAMPLE_PD_PLUGIN_PATH, registry);
  return registry;
}

std::size_t index(const std::vector<std::string>& names, const std::string& name) {
  const auto it = std::find(names.begin(), names.end(), name);
  REQUIRE(it != names.end());
  return static_cast<std::size_t>(it - names.begin());
}

// qdd = M^{-1} (tau - C - G - F): the nominal plant's response to tau.
Vector9 nominalAcceleration(const BipedDynamics& dynamics, const ControlInput& in, const Vector9& tau) {
  DynamicsTerms t;
  dynamics.nominal(in.q, in.qdot, t);
  return t.M.partialPivLu().solve(tau - t.C - t.G - t.F);
}

}  // namespace

TEST_CASE("Eq. (37): the toe row of M U + C + G + F vanishes and U keeps the law's command") {
  std::mt19937 rng(1);
  for (const Stance stance : {Stance::Right, Stance::Left}) {
    const BipedDynamics dynamics = test::nominalDynamics(stance);
    for (int n = 0; n < 50; ++n) {
      const ControlInput in = test::randomInput(rng, 0, 0);
      DynamicsTerms t;
      dynamics.nominal(in.q, in.qdot, t);
      const ActuatedVector u = actuatedPart(test::uniformVector(rng, 50.0));
      const UnderactuatedTorque out = torqueWithPassiveToe(t, u);
      CHECK(out.tau[0] == 0.0);
      CHECK((actuatedPart(out.U) - u).norm() == 0.0);
      const Vector9 full = t.M * out.U + t.C + t.G + t.F;
      CHECK(std::abs(full[0]) <= 1e-12 * (t.M.row(0).cwiseAbs() * out.U.cwiseAbs() + std::abs(t.G[0])));
      CHECK((actuatedPart(full) - actuatedPart(out.tau)).cwiseAbs().maxCoeff() <= 1e-12 * out.tau.cwiseAbs().maxCoeff());
    }
  }
}

TEST_CASE("tau_0 = 0 at every sample for every controller, in both stances") {
  const ControllerRegistry registry = registryWithEverything();
  REQUIRE(registry.entries().size() >= 4);
  std::mt19937 rng(2);
  for (const auto& entry : registry.entries()) {
    // The stance set on one model object (as at an exchange), and a model built for it.
    BipedDynamics exchanged = test::nominalDynamics(Stance::Right);
    const BipedDynamics left = test::nominalDynamics(Stance::Left);
    auto controller = registry.create(entry.name, {});
    controller->reset(NominalModel(exchanged), true);
    for (int n = 0; n < 300; ++n) {
      if (n == 100) {
        exchanged.setStance(Stance::Left);
        controller->reset(NominalModel(exchanged), false);
      }
      if (n == 200) controller->reset(NominalModel(left), false);
      const Vector9 tau = controller->computeTorque(test::randomInput(rng, n * 1e-4, n ? 1e-4 : 0.0));
      INFO(entry.name << ", sample " << n);
      REQUIRE(tau.allFinite());
      REQUIRE(tau[0] == 0.0);
    }
  }
}

TEST_CASE("CTC drives the nominal plant exactly: qdd_l = q_d'' + Kd e' + Kp e on joints 1..8") {
  ControllerRegistry registry("controller");
  registerBuiltinControllers(registry);
  const ActuatedVector Kp = ActuatedVector::Constant(1e4), Kd = ActuatedVector::Constant(500);
  std::mt19937 rng(3);
  for (const Stance stance : {Stance::Right, Stance::Left}) {
    const BipedDynamics dynamics = test::nominalDynamics(stance);
    auto ctc = registry.create("ctc", {});
    ctc->reset(NominalModel(dynamics), true);
    std::vector<double> diagnostics;
    for (int n = 0; n < 50; ++n) {
      const ControlInput in = test::randomInput(rng, n * 1e-4, 1e-4);
      const Vector9 qdd = nominalAcceleration(dynamics, in, ctc->computeTorque(in));
      const JointReference& r = in.reference;
      const ActuatedVector u = actuatedPart(r.qddot) +
                               Kd.cwiseProduct(actuatedPart(r.qdot) - actuatedPart(in.qdot)) +
                               Kp.cwiseProduct(actuatedPart(r.q) - actuatedPart(in.q));
      INFO("sample " << n);
      REQUIRE((actuatedPart(qdd) - u).cwiseAbs().maxCoeff() <= 1e-8 * u.cwiseAbs().maxCoeff());
      ctc->diagnostics(diagnostics);
      REQUIRE(diagnostics.at(index(ctc->diagnosticNames(), "U0")) == Approx(qdd[0]).epsilon(1e-8).margin(1e-8));
    }
  }
}

TEST_CASE("IABC and the ablation drive the nominal plant exactly: qdd_l = u_l of eq. (38)") {
  ControllerRegistry registry("controller");
  registerBuiltinControllers(registry);
  ActuatedVector K1, K2;
  K1 << 700, 300, 300, 500, 900, 900, 900, 900;
  K2 << 200, 100, 100, 100, 100, 100, 200, 200;
  std::mt19937 rng(4);
  for (const std::string name : {"iabc", "backstepping"}) {
    for (const Stance stance : {Stance::Right, Stance::Left}) {
      const BipedDynamics dynamics = test::nominalDynamics(stance);
      auto controller = name == "iabc" ? registry.create(name, {{"derivative", "recursive"}}) : registry.create(name, {});
      controller->reset(NominalModel(dynamics), true);
      const auto& names = controller->diagnosticNames();
      std::vector<double> diagnostics;
      double largest_gamma_hat = 0;
      for (int n = 0; n < 50; ++n) {
        const ControlInput in = test::randomInput(rng, n * 1e-4, 1e-4);
        const Vector9 qdd = nominalAcceleration(dynamics, in, controller->computeTorque(in));
        controller->diagnostics(diagnostics);
        REQUIRE(diagnostics.size() == names.size());
        const JointReference& r = in.reference;
        const ActuatedVector Z1 = actuatedPart(in.q) - actuatedPart(r.q);
        const ActuatedVector Z1_dot = actuatedPart(in.qdot) - actuatedPart(r.qdot);
        const ActuatedVector Z2 = Z1_dot + K1.cwiseProduct(Z1);
        ActuatedVector gamma_hat;
        for (int l = 1; l <= 8; ++l) gamma_hat[l - 1] = diagnostics[index(names, "Gamma_hat" + std::to_string(l))];
        const ActuatedVector u = -gamma_hat - K1.cwiseProduct(Z1_dot) + actuatedPart(r.qddot) - K2.cwiseProduct(Z2) - Z1;
        INFO(name << ", sample " << n);
        REQUIRE((actuatedPart(qdd) - u).cwiseAbs().maxCoeff() <= 1e-8 * u.cwiseAbs().maxCoeff());
        REQUIRE(diagnostics[index(names, "U0")] == Approx(qdd[0]).epsilon(1e-8).margin(1e-8));
        largest_gamma_hat = std::max(largest_gamma_hat, gamma_hat.cwiseAbs().maxCoeff());
      }
      if (name == "iabc")
        CHECK(largest_gamma_hat > 0.0);  // the observer is in the loop
      else
        CHECK(largest_gamma_hat == 0.0);  // the ablation: Gamma_hat = 0
    }
  }
}

TEST_CASE("IABC's Gamma_hat is its networks' output for inputs (q_l, q_l'), and W_norm their weight norm") {
  AdaptiveBacksteppingSettings s;
  s.K1 = ActuatedVector::Constant(100);
  s.K2 = ActuatedVector::Constant(50);
  s.lambda = ActuatedVector::Constant(0.5);
  s.seed = 9;
  AdaptiveBacksteppingController controller(s);
  const BipedDynamics dynamics = test::nominalDynamics(Stance::Right);
  controller.reset(NominalModel(dynamics), true);
  std::mt19937 rng(6);
  std::vector<double> diagnostics;
  for (int n = 0; n < 10; ++n) {
    const ControlInput in = test::randomInput(rng, n * 1e-3, 1e-3);
    // The first sample runs each network from its initial weights and an empty memory.
    std::array<double, 8> first_output{};
    if (n == 0)
      for (int l = 1; l <= 8; ++l) {
        Srwnn fresh = controller.network(l);
        first_output[l - 1] = fresh.step(Srwnn::Input(in.q[l], in.qdot[l]));
      }
    controller.computeTorque(in);
    controller.diagnostics(diagnostics);
    REQUIRE(controller.diagnosticNames()[0] == "Gamma_hat1");
    REQUIRE(controller.diagnosticNames()[8] == "W_norm1");
    for (int l = 1; l <= 8; ++l) {
      const Srwnn& net = controller.network(l);
      CHECK(diagnostics[l - 1] == net.output());
      CHECK(diagnostics[8 + l - 1] == net.weights().norm());
      if (n == 0) CHECK(net.output() == first_output[l - 1]);
    }
  }
}

TEST_CASE("A control sample allocates nothing") {
  const ControllerRegistry registry = registryWithEverything();
  const BipedDynamics dynamics = test::nominalDynamics(Stance::Right);
  std::mt19937 rng(7);
  for (const auto& entry : registry.entries()) {
    for (const StanceToe toe : {StanceToe::Passive, StanceToe::Actuated}) {
      auto controller = registry.create(entry.name, {});
      controller->reset(NominalModel(dynamics, toe), true);
      std::vector<double> diagnostics;
      ControlInput in = test::randomInput(rng, 0, 0);
      controller->computeTorque(in);
      controller->diagnostics(diagnostics);  // sizes the vector once
      const long before = test::heapAllocations();
      for (int n = 1; n <= 100; ++n) {
        in.t = n * 1e-4;
        in.dt = 1e-4;
        controller->computeTorque(in);
        controller->diagnostics(diagnostics);
      }
      const long allocations = test::heapAllocations() - before;
      INFO(entry.name << ", stance toe " << toString(toe));
      CHECK(allocations == 0);
    }
  }
}

TEST_CASE("reset: a first run starts from the seeded weights, an exchange keeps them unless told otherwise") {
  ControllerRegistry registry("controller");
  registerBuiltinControllers(registry);
  const BipedDynamics dynamics = test::nominalDynamics(Stance::Right);
  const NominalModel model(dynamics);
  const auto weights = [](const Controller& c) {
    const auto& iabc = dynamic_cast<const AdaptiveBacksteppingController&>(c);
    std::array<Srwnn::Weights, 8> W;
    std::array<Srwnn::NodeValues, 8> memory;
    for (int l = 1; l <= 8; ++l) {
      W[l - 1] = iabc.network(l).weights();
      memory[l - 1] = iabc.network(l).memory();
    }
    return std::make_pair(W, memory);
  };
  const auto drive = [](Controller& c) {
    std::mt19937 rng(8);
    for (int n = 0; n < 50; ++n) c.computeTorque(test::randomInput(rng, n * 1e-3, 1e-3));
  };
  for (const std::string on_exchange : {"keep", "reinitialize"}) {
    INFO("on_exchange = " << on_exchange);
    auto controller = registry.create("iabc", {{"lambda", "5,5,5,5,5,5,5,5"}, {"on_exchange", on_exchange}});
    controller->reset(model, true);
    const auto initial = weights(*controller);
    drive(*controller);
    const auto learned = weights(*controller);
    CHECK(learned.first != initial.first);
    controller->reset(model, false);  // a stance exchange
    CHECK(weights(*controller) == (on_exchange == "keep" ? learned : initial));
    drive(*controller);
    controller->reset(model, true);  // a new run: the seeded weights and an empty memory
    CHECK(weights(*controller) == initial);
    for (const auto& memory : initial.second) CHECK(memory.isZero(0.0));
  }
}

TEST_CASE("A sample before reset or with a bad period is refused with a reason") {
  ControllerRegistry registry("controller");
  registerBuiltinControllers(registry);
  std::mt19937 rng(9);
  for (const std::string name : {"ctc", "iabc", "backstepping"}) {
    auto controller = registry.create(name, {});
    CHECK_THROWS_WITH(controller->computeTorque(test::randomInput(rng, 0, 0)), Catch::Contains("before reset"));
    const BipedDynamics dynamics = test::nominalDynamics(Stance::Right);
    controller->reset(NominalModel(dynamics), true);
    CHECK_THROWS_WITH(controller->computeTorque(test::randomInput(rng, 0, -1e-4)),
                      Catch::Contains("'" + name + "'") && Catch::Contains("finite and >= 0"));
  }
}

TEST_CASE("Actuated stance toe: every controller drives the nominal plant's q0 by the shared joint-0 law") {
  const ControllerRegistry registry = registryWithEverything();
  const StanceToeGains toe{2.0e4, 300.0};
  std::mt19937 rng(10);
  for (const auto& entry : registry.entries()) {
    for (const Stance stance : {Stance::Right, Stance::Left}) {
      const BipedDynamics dynamics = test::nominalDynamics(stance);
      auto controller = registry.create(entry.name, {{"toe_kp", "20000"}, {"toe_kd", "300"}});
      auto passive = registry.create(entry.name, {{"toe_kp", "20000"}, {"toe_kd", "300"}});
      controller->reset(NominalModel(dynamics, StanceToe::Actuated), true);
      passive->reset(NominalModel(dynamics), true);
      std::vector<double> diagnostics;
      for (int n = 0; n < 30; ++n) {
        const ControlInput in = test::randomInput(rng, n * 1e-4, n ? 1e-4 : 0.0);
        INFO(entry.name << ", sample " << n);
        const Vector9 tau = controller->computeTorque(in);
        const Vector9 qdd = nominalAcceleration(dynamics, in, tau);
        const JointReference& r = in.reference;
        const double u0 = r.qddot[0] + toe.kd * (r.qdot[0] - in.qdot[0]) + toe.kp * (r.q[0] - in.q[0]);
        REQUIRE(tau[0] != 0.0);
        REQUIRE(qdd[0] == Approx(u0).epsilon(1e-8).margin(1e-8 * std::abs(u0)));
        const Vector9 tau_passive = passive->computeTorque(in);
        REQUIRE(tau_passive[0] == 0.0);
        if (entry.name == "pd_gravity") {
          // A torque-level law keeps its own torques on joints 1..8; only tau_0 is added.
          REQUIRE((actuatedPart(tau) - actuatedPart(tau_passive)).cwiseAbs().maxCoeff() == 0.0);
          continue;
        }
        // An acceleration-level law keeps its command on joints 1..8 (eq. 36 with all rows).
        const Vector9 qdd_passive = nominalAcceleration(dynamics, in, tau_passive);
        REQUIRE((actuatedPart(qdd) - actuatedPart(qdd_passive)).cwiseAbs().maxCoeff() <=
                1e-8 * actuatedPart(qdd).cwiseAbs().maxCoeff());
        // toe_moment_required: tau_0 when actuated; what the passive toe would have needed, the
        // same number, since both see the same state and command.
        controller->diagnostics(diagnostics);
        const double actuated_moment = diagnostics.at(index(controller->diagnosticNames(), "toe_moment_required"));
        REQUIRE(actuated_moment == tau[0]);
        passive->diagnostics(diagnostics);
        const double passive_moment = diagnostics.at(index(passive->diagnosticNames(), "toe_moment_required"));
        REQUIRE(passive_moment == Approx(tau[0]).epsilon(1e-9));
      }
    }
  }
}

TEST_CASE("stanceToeTorque and torqueWithStanceToe: passive gives exactly no toe torque") {
  std::mt19937 rng(11);
  const BipedDynamics dynamics = test::nominalDynamics(Stance::Right);
  for (int n = 0; n < 20; ++n) {
    const ControlInput in = test::randomInput(rng, 0, 0);
    DynamicsTerms t;
    dynamics.nominal(in.q, in.qdot, t);
    const ActuatedVector u = actuatedPart(test::uniformVector(rng, 50.0));
    const UnderactuatedTorque out = torqueWithStanceToe(t, StanceToe::Passive, {1e4, 500}, in, u);
    CHECK(out.tau[0] == 0.0);
    CHECK(out.tau == torqueWithPassiveToe(t, u).tau);
    CHECK(stanceToeTorque(t, StanceToe::Passive, {1e4, 500}, in, u) == 0.0);
  }
  CHECK(stanceToeFromString("actuated") == StanceToe::Actuated);
  CHECK_THROWS_WITH(stanceToeFromString("pinned"), Catch::Contains("'pinned'") && Catch::Contains("passive, actuated"));
}

// The laws as control laws, on every shipped robot (the nine-link robot of the paper and
// RABBIT): eq. (37) leaves the stance contact without torque at every sample for every
// registered controller, CTC, IABC and the ablation make the nominal plant accelerate exactly as
// their command says, a sample allocates nothing, reset means what it says and refuses gains
// that do not fit the robot; with an actuated stance toe every law drives q0 by the shared
// joint-0 law; and on RABBIT's nominal closed-form plant the built-in laws hold its standing
// posture.
#include "support/allocation_counter.hpp"
#include "controller_test_support.hpp"
#include "biped/plants/closed_form_plant.hpp"
#include "controllers/adaptive_backstepping.hpp"
#include "controllers/computed_torque.hpp"
#include "controllers/controller_registry.hpp"
#include "controllers/plugin_loader.hpp"
#include "controllers/underactuation.hpp"

#include <catch2/catch.hpp>

#include <Eigen/LU>

using namespace biped;

namespace {

ControllerRegistry registryWithEverything(const RobotDescription& robot) {
  ControllerRegistry registry = test::builtinRegistry(robot);
  loadControllerPlugin(EXAMPLE_PD_PLUGIN_PATH, registry);
  return registry;
}

std::size_t index(const std::vector<std::string>& names, const std::string& name) {
  const auto it = std::find(names.begin(), names.end(), name);
  REQUIRE(it != names.end());
  return static_cast<std::size_t>(it - names.begin());
}

// qdd = M^{-1} (tau - C - G - F): the nominal plant's response to tau.
VectorN nominalAcceleration(const BipedDynamics& dynamics, const ControlInput& in, const VectorN& tau) {
  DynamicsTerms t(dynamics.dof());
  dynamics.nominal(in.q, in.qdot, t);
  return t.M.partialPivLu().solve(tau - t.C - t.G - t.F);
}

// The default gains of each robot, written out (controllers/gains/<robot>.toml is what is tested).
struct LawGains {
  ActuatedVector Kp, Kd, K1, K2;
};

LawGains defaultGains(const RobotDescription& robot) {
  LawGains g;
  if (robot.name == "nine_link") {
    g.Kp = ActuatedVector::Constant(8, 1e4);
    g.Kd = ActuatedVector::Constant(8, 500);
    g.K1.resize(8);
    g.K2.resize(8);
    g.K1 << 700, 300, 300, 500, 900, 900, 900, 900;
    g.K2 << 200, 100, 100, 100, 100, 100, 200, 200;
    return g;
  }
  REQUIRE(robot.name == "rabbit");
  g.Kp = ActuatedVector::Constant(4, 1e4);
  g.Kd = ActuatedVector::Constant(4, 200);
  g.K1 = ActuatedVector::Constant(4, 100);
  g.K2 = ActuatedVector::Constant(4, 100);
  return g;
}

}  // namespace

TEST_CASE("Eq. (37): the toe row of M U + C + G + F vanishes and U keeps the law's command") {
  std::mt19937 rng(1);
  for (const RobotDescription* robot : test::shippedRobots()) {
    const int n = robot->dof();
    for (const Stance stance : {Stance::Right, Stance::Left}) {
      const BipedDynamics dynamics = test::nominalDynamics(stance, *robot);
      for (int k = 0; k < 50; ++k) {
        INFO(robot->name << ", sample " << k);
        const ControlInput in = test::randomInput(rng, 0, 0, *robot);
        DynamicsTerms t(n);
        dynamics.nominal(in.q, in.qdot, t);
        const ActuatedVector u = actuatedPart(test::uniformVector(rng, 50.0, n));
        const UnderactuatedTorque out = torqueWithPassiveToe(t, u);
        REQUIRE(out.tau.size() == n);
        REQUIRE(out.U.size() == n);
        CHECK(out.tau[0] == 0.0);
        CHECK((actuatedPart(out.U) - u).norm() == 0.0);
        const VectorN full = t.M * out.U + t.C + t.G + t.F;
        CHECK(std::abs(full[0]) <= 1e-12 * (t.M.row(0).cwiseAbs() * out.U.cwiseAbs() + std::abs(t.G[0])));
        CHECK((actuatedPart(full) - actuatedPart(out.tau)).cwiseAbs().maxCoeff() <= 1e-12 * out.tau.cwiseAbs().maxCoeff());
      }
    }
  }
}

TEST_CASE("tau_0 = 0 at every sample for every controller, in both stances") {
  for (const RobotDescription* robot : test::shippedRobots()) {
    const ControllerRegistry registry = registryWithEverything(*robot);
    REQUIRE(registry.entries().size() >= 4);
    std::mt19937 rng(2);
    for (const auto& entry : registry.entries()) {
      // An exchange to the other stance of one shared model, then a model built for that stance.
      const NominalModel right = test::nominalDynamics(Stance::Right, *robot).nominalModel();
      const NominalModel left = test::nominalDynamics(Stance::Left, *robot).nominalModel();
      NominalModel model = right;
      auto controller = registry.create(entry.name, {});
      controller->reset(model, true);
      for (int n = 0; n < 300; ++n) {
        if (n == 100) {
          model = NominalModel(right.model(), Stance::Left);
          controller->reset(model, false);
        }
        if (n == 200) controller->reset(model = left, false);
        const VectorN tau = test::torqueAt(*controller, model, test::randomInput(rng, n * 1e-4, n ? 1e-4 : 0.0, *robot));
        INFO(robot->name << ", " << entry.name << ", sample " << n);
        REQUIRE(tau.size() == robot->dof());
        REQUIRE(tau.allFinite());
        REQUIRE(tau[0] == 0.0);
      }
    }
  }
}

TEST_CASE("CTC drives the nominal plant exactly: qdd_l = q_d'' + Kd e' + Kp e on the actuated joints") {
  // ctc with the gains file's Kp, Kd; ctc_matched with Kp = K1 K2 + 1, Kd = K1 + K2 from K1, K2.
  std::mt19937 rng(3);
  for (const RobotDescription* robot : test::shippedRobots()) {
    const ControllerRegistry registry = test::builtinRegistry(*robot);
    for (const std::string name : {"ctc", "ctc_matched"})
    for (const Stance stance : {Stance::Right, Stance::Left}) {
      LawGains g = defaultGains(*robot);
      if (name == "ctc_matched") {
        g.Kp = (g.K1.cwiseProduct(g.K2).array() + 1.0).matrix();
        g.Kd = g.K1 + g.K2;
      }
      const BipedDynamics dynamics = test::nominalDynamics(stance, *robot);
      auto ctc = registry.create(name, {});
      ctc->reset(dynamics.nominalModel(), true);
      std::vector<double> diagnostics;
      for (int n = 0; n < 50; ++n) {
        const ControlInput in = test::randomInput(rng, n * 1e-4, 1e-4, *robot);
        const VectorN qdd = nominalAcceleration(dynamics, in, test::torqueAt(*ctc, dynamics.nominalModel(), in));
        const JointReference& r = in.reference;
        const ActuatedVector u = actuatedPart(r.qddot) +
                                 g.Kd.cwiseProduct(actuatedPart(r.qdot) - actuatedPart(in.qdot)) +
                                 g.Kp.cwiseProduct(actuatedPart(r.q) - actuatedPart(in.q));
        INFO(robot->name << ", " << name << ", sample " << n);
        REQUIRE((actuatedPart(qdd) - u).cwiseAbs().maxCoeff() <= 1e-8 * u.cwiseAbs().maxCoeff());
        ctc->diagnostics(diagnostics);
        REQUIRE(diagnostics.at(index(ctc->diagnosticNames(), "U0")) == Approx(qdd[0]).epsilon(1e-8).margin(1e-8));
      }
    }
  }
}

TEST_CASE("ctc_matched is the backstepping ablation's law: the same torque at every state, and it follows K1, K2") {
  // u = q_d'' - K1 e' - K2 (e' + K1 e) - e = q_d'' - (K1 + K2) e' - (K1 K2 + 1) e: equal to rounding.
  std::mt19937 rng(31);
  for (const RobotDescription* robot : test::shippedRobots()) {
    const ControllerRegistry registry = test::builtinRegistry(*robot);
    const int actuated = robot->dof() - 1;
    std::string k1, k2;
    for (int i = 0; i < actuated; ++i) {
      k1 += (i ? "," : "") + std::to_string(50 + 37 * i);
      k2 += (i ? "," : "") + std::to_string(20 + 11 * i);
    }
    using Overrides = std::map<std::string, std::string>;
    for (const Overrides& overrides : {Overrides{}, Overrides{{"K1", k1}, {"K2", k2}}}) {
      const BipedDynamics dynamics = test::nominalDynamics(Stance::Right, *robot);
      auto matched = registry.create("ctc_matched", overrides);
      auto ablation = registry.create("backstepping", overrides);
      matched->reset(dynamics.nominalModel(), true);
      ablation->reset(dynamics.nominalModel(), true);
      for (int n = 0; n < 50; ++n) {
        const ControlInput in = test::randomInput(rng, n * 1e-4, 1e-4, *robot);
        const VectorN a = test::torqueAt(*matched, dynamics.nominalModel(), in);
        const VectorN b = test::torqueAt(*ablation, dynamics.nominalModel(), in);
        INFO(robot->name << ", overrides " << overrides.size() << ", sample " << n);
        REQUIRE((a - b).cwiseAbs().maxCoeff() <= 1e-9 * (1.0 + b.cwiseAbs().maxCoeff()));
      }
    }
  }
}

TEST_CASE("IABC and the ablation drive the nominal plant exactly: qdd_l = u_l of eq. (38)") {
  std::mt19937 rng(4);
  for (const RobotDescription* robot : test::shippedRobots()) {
    const ControllerRegistry registry = test::builtinRegistry(*robot);
    const LawGains g = defaultGains(*robot);
    const int actuated = robot->dof() - 1;
    for (const std::string name : {"iabc", "backstepping"}) {
      for (const Stance stance : {Stance::Right, Stance::Left}) {
        const BipedDynamics dynamics = test::nominalDynamics(stance, *robot);
        auto controller =
            name == "iabc" ? registry.create(name, {{"derivative", "recursive"}}) : registry.create(name, {});
        controller->reset(dynamics.nominalModel(), true);
        const auto& names = controller->diagnosticNames();
        std::vector<double> diagnostics;
        double largest_gamma_hat = 0;
        for (int n = 0; n < 50; ++n) {
          const ControlInput in = test::randomInput(rng, n * 1e-4, 1e-4, *robot);
          const ControlOutput out = test::outputAt(*controller, dynamics.nominalModel(), in);
          const VectorN qdd = nominalAcceleration(dynamics, in, out.tau);
          controller->diagnostics(diagnostics);
          REQUIRE(diagnostics.size() == names.size());
          const JointReference& r = in.reference;
          const ActuatedVector Z1 = actuatedPart(in.q) - actuatedPart(r.q);
          const ActuatedVector Z1_dot = actuatedPart(in.qdot) - actuatedPart(r.qdot);
          const ActuatedVector Z2 = Z1_dot + g.K1.cwiseProduct(Z1);
          REQUIRE(out.gamma_hat.size() == actuated + 1);  // both report it (the ablation's is 0)
          const ActuatedVector gamma_hat = actuatedPart(out.gamma_hat);
          const ActuatedVector u =
              -gamma_hat - g.K1.cwiseProduct(Z1_dot) + actuatedPart(r.qddot) - g.K2.cwiseProduct(Z2) - Z1;
          INFO(robot->name << ", " << name << ", sample " << n);
          REQUIRE((actuatedPart(qdd) - u).cwiseAbs().maxCoeff() <= 1e-8 * u.cwiseAbs().maxCoeff());
          REQUIRE(diagnostics[index(names, "U0")] == Approx(qdd[0]).epsilon(1e-8).margin(1e-8));
          largest_gamma_hat = std::max(largest_gamma_hat, gamma_hat.cwiseAbs().maxCoeff());
        }
        INFO(robot->name << ", " << name);
        if (name == "iabc")
          CHECK(largest_gamma_hat > 0.0);  // the observer is in the loop
        else
          CHECK(largest_gamma_hat == 0.0);  // the ablation: Gamma_hat = 0
      }
    }
  }
}

TEST_CASE("IABC's Gamma_hat is its networks' output for inputs (q_l, q_l'), and W_norm their weight norm") {
  for (const RobotDescription* robot : test::shippedRobots()) {
    const int actuated = robot->dof() - 1;
    AdaptiveBacksteppingSettings s;
    s.K1 = ActuatedVector::Constant(actuated, 100);
    s.K2 = ActuatedVector::Constant(actuated, 50);
    s.lambda = ActuatedVector::Constant(actuated, 0.5);
    s.seed = 9;
    AdaptiveBacksteppingController controller(s);
    const BipedDynamics dynamics = test::nominalDynamics(Stance::Right, *robot);
    controller.reset(dynamics.nominalModel(), true);
    REQUIRE(controller.diagnosticNames() == std::vector<std::string>{"U0"});
    const ControlOutputs outputs = controller.outputs();
    CHECK((outputs.toe_moment && outputs.uncertainty_estimate && outputs.weight_norms));
    CHECK_THROWS_WITH(controller.network(actuated + 1),
                      Catch::Contains("valid: 1.." + std::to_string(actuated)));
    std::mt19937 rng(6);
    for (int n = 0; n < 10; ++n) {
      INFO(robot->name << ", sample " << n);
      const ControlInput in = test::randomInput(rng, n * 1e-3, 1e-3, *robot);
      // The first sample runs each network from its initial weights and an empty memory.
      std::vector<double> first_output(actuated);
      if (n == 0)
        for (int l = 1; l <= actuated; ++l) {
          Srwnn fresh = controller.network(l);
          first_output[l - 1] = fresh.step(Srwnn::Input(in.q[l], in.qdot[l]));
        }
      const ControlOutput out = test::outputAt(controller, dynamics.nominalModel(), in);
      REQUIRE(out.gamma_hat.size() == actuated + 1);
      REQUIRE(out.weight_norm.size() == actuated + 1);
      for (int l = 1; l <= actuated; ++l) {
        const Srwnn& net = controller.network(l);
        CHECK(out.gamma_hat[l] == net.output());
        CHECK(out.weight_norm[l] == net.weights().norm());
        if (n == 0) CHECK(net.output() == first_output[l - 1]);
      }
    }
  }
}

TEST_CASE("A control sample allocates nothing, for every controller on every shipped robot") {
  std::mt19937 rng(7);
  for (const RobotDescription* robot : test::shippedRobots()) {
    const ControllerRegistry registry = registryWithEverything(*robot);
    const BipedDynamics dynamics = test::nominalDynamics(Stance::Right, *robot);
    for (const auto& entry : registry.entries()) {
      for (const StanceToe toe : {StanceToe::Passive, StanceToe::Actuated}) {
        auto controller = registry.create(entry.name, {});
        const NominalModel model = dynamics.nominalModel(toe);
        controller->reset(model, true);
        std::vector<double> diagnostics;
        ControlInput in = test::randomInput(rng, 0, 0, *robot);
        model.terms(in.q, in.qdot, in.nominal);
        ControlOutput out;
        controller->computeControl(in, out);
        controller->diagnostics(diagnostics);  // sizes the vector once
        const long before = test::heapAllocations();
        for (int n = 1; n <= 100; ++n) {
          in.t = n * 1e-4;
          in.dt = 1e-4;
          controller->computeControl(in, out);
          controller->diagnostics(diagnostics);
        }
        const long allocations = test::heapAllocations() - before;
        INFO(robot->name << ", " << entry.name << ", stance toe " << toString(toe));
        CHECK(allocations == 0);
      }
    }
  }
}

TEST_CASE("reset: a first run starts from the seeded weights, an exchange keeps them unless told otherwise") {
  for (const RobotDescription* robot : test::shippedRobots()) {
    const int actuated = robot->dof() - 1;
    const ControllerRegistry registry = test::builtinRegistry(*robot);
    const BipedDynamics dynamics = test::nominalDynamics(Stance::Right, *robot);
    const NominalModel model = dynamics.nominalModel();
    const auto weights = [actuated](const Controller& c) {
      const auto& iabc = dynamic_cast<const AdaptiveBacksteppingController&>(c);
      std::vector<Srwnn::Weights> W;
      std::vector<Srwnn::NodeValues> memory;
      for (int l = 1; l <= actuated; ++l) {
        W.push_back(iabc.network(l).weights());
        memory.push_back(iabc.network(l).memory());
      }
      return std::make_pair(W, memory);
    };
    const auto drive = [robot, &model](Controller& c) {
      std::mt19937 rng(8);
      for (int n = 0; n < 50; ++n) test::torqueAt(c, model, test::randomInput(rng, n * 1e-3, 1e-3, *robot));
    };
    for (const std::string on_exchange : {"keep", "reinitialize"}) {
      INFO(robot->name << ", on_exchange = " << on_exchange);
      auto controller =
          registry.create("iabc", {{"lambda", test::constantList(actuated, "5")}, {"on_exchange", on_exchange}});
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
}

TEST_CASE("A sample before reset, with a bad period or of another size is refused with a reason") {
  const ControllerRegistry registry = test::builtinRegistry(test::nineLinkRobot());
  std::mt19937 rng(9);
  for (const std::string name : {"ctc", "ctc_matched", "iabc", "backstepping"}) {
    auto controller = registry.create(name, {});
    const BipedDynamics dynamics = test::nominalDynamics(Stance::Right);
    const NominalModel model = dynamics.nominalModel();
    CHECK_THROWS_WITH(test::torqueAt(*controller, model, test::randomInput(rng, 0, 0)), Catch::Contains("before reset"));
    controller->reset(model, true);
    CHECK_THROWS_WITH(test::torqueAt(*controller, model, test::randomInput(rng, 0, -1e-4)),
                      Catch::Contains("'" + name + "'") && Catch::Contains("finite and >= 0"));
    // A state of RABBIT's five joints for the nine-link robot's model.
    CHECK_THROWS_WITH(test::torqueAt(*controller, model, test::randomInput(rng, 0, 1e-4, test::rabbitRobot())),
                      Catch::Contains("'" + name + "'") && Catch::Contains("5 joint values") &&
                          Catch::Contains("robot with 9 joints"));
    // A sample whose nominal terms were not filled (ControlInput::nominal).
    CHECK_THROWS_WITH(
        [&] {
          ControlOutput out;
          controller->computeControl(test::randomInput(rng, 0, 1e-4), out);
        }(),
        Catch::Contains("'" + name + "'") && Catch::Contains("nominal terms"));
  }
}

TEST_CASE("A controller whose gains do not fit the robot's joint count is refused at reset") {
  const RobotDescription& nine_link = test::nineLinkRobot();
  const RobotDescription& rabbit = test::rabbitRobot();
  const BipedDynamics nine_link_model = test::nominalDynamics(Stance::Right, nine_link);
  const BipedDynamics rabbit_model = test::nominalDynamics(Stance::Right, rabbit);
  std::mt19937 rng(13);

  // The nine-link robot's controllers (eight gains per list) on RABBIT, and RABBIT's on the
  // nine-link robot: refused, naming the law, both counts and the robot.
  const auto refused = [&](Controller& c, const BipedDynamics& model, const std::string& law, int gains,
                           const RobotDescription& robot) {
    INFO(law << " with " << gains << " gains on " << robot.name);
    CHECK_THROWS_AS(c.reset(model.nominalModel(), true), std::invalid_argument);
    CHECK_THROWS_WITH(c.reset(model.nominalModel(), true),
                      Catch::Contains("controller '" + law + "'") && Catch::Contains(std::to_string(gains)) &&
                          Catch::Contains("robot '" + robot.name + "' has " + std::to_string(robot.dof() - 1)));
    // Nothing was reset: a sample is still refused as before any reset.
    CHECK_THROWS_WITH(test::torqueAt(c, model.nominalModel(), test::randomInput(rng, 0, 0, robot)),
                      Catch::Contains("before reset"));
  };
  const ControllerRegistry for_nine_link = test::builtinRegistry(nine_link);
  const ControllerRegistry for_rabbit = test::builtinRegistry(rabbit);
  for (const std::string name : {"ctc", "ctc_matched", "iabc", "backstepping"}) {
    auto eight = for_nine_link.create(name, {});
    refused(*eight, rabbit_model, name, 8, rabbit);
    auto four = for_rabbit.create(name, {});
    refused(*four, nine_link_model, name, 4, nine_link);
    // Once reset on its own robot, a later reset with the other robot is refused too.
    eight->reset(nine_link_model.nominalModel(), true);
    CHECK_THROWS_WITH(eight->reset(rabbit_model.nominalModel(), false), Catch::Contains("robot 'rabbit' has 4"));
  }

  // Built directly: CTC checks both lists.
  ComputedTorqueGains ctc_gains;
  ctc_gains.Kp = ActuatedVector::Constant(4, 1e4);
  ctc_gains.Kd = ActuatedVector::Constant(8, 200);
  ComputedTorqueController mixed(ctc_gains, "ctc");
  CHECK_THROWS_WITH(mixed.reset(rabbit_model.nominalModel(), true),
                    Catch::Contains("controller 'ctc'") && Catch::Contains("gains are for 8") &&
                        Catch::Contains("robot 'rabbit' has 4"));
  // IABC's lists must agree with each other when it is built.
  AdaptiveBacksteppingSettings s;
  s.K1 = ActuatedVector::Constant(4, 100);
  s.K2 = ActuatedVector::Constant(4, 100);
  s.lambda = ActuatedVector::Constant(8, 0.01);
  CHECK_THROWS_WITH(AdaptiveBacksteppingController(s), Catch::Contains("one entry per actuated joint (4)"));

  // The example plugin's per-joint lists are checked against the robot at reset.
  ControllerRegistry with_plugin = test::builtinRegistry(rabbit);
  loadControllerPlugin(EXAMPLE_PD_PLUGIN_PATH, with_plugin);
  auto pd = with_plugin.create("pd_limited", {{"omega", "50,50,50,50,50,50,50,50"}});
  CHECK_THROWS_WITH(pd->reset(rabbit_model.nominalModel(), true),
                    Catch::Contains("controller 'pd_limited'") && Catch::Contains("4 for robot 'rabbit'"));
  CHECK_THROWS_WITH(test::torqueAt(*pd, rabbit_model.nominalModel(), test::randomInput(rng, 0, 0, rabbit)),
                    Catch::Contains("before reset"));
}

TEST_CASE("Actuated stance toe: every controller drives the nominal plant's q0 by the shared joint-0 law") {
  const StanceToeGains toe{2.0e4, 300.0};
  std::mt19937 rng(10);
  for (const RobotDescription* robot : test::shippedRobots()) {
    const ControllerRegistry registry = registryWithEverything(*robot);
    for (const auto& entry : registry.entries()) {
      for (const Stance stance : {Stance::Right, Stance::Left}) {
        const BipedDynamics dynamics = test::nominalDynamics(stance, *robot);
        const std::map<std::string, std::string> overrides = {{"toe_kp", "20000"}, {"toe_kd", "300"}};
        auto controller = registry.create(entry.name, overrides);
        auto passive = registry.create(entry.name, overrides);
        controller->reset(dynamics.nominalModel(StanceToe::Actuated), true);
        passive->reset(dynamics.nominalModel(), true);
        for (int n = 0; n < 30; ++n) {
          const ControlInput in = test::randomInput(rng, n * 1e-4, n ? 1e-4 : 0.0, *robot);
          INFO(robot->name << ", " << entry.name << ", sample " << n);
          const ControlOutput out = test::outputAt(*controller, dynamics.nominalModel(), in);
          const VectorN& tau = out.tau;
          const VectorN qdd = nominalAcceleration(dynamics, in, tau);
          const JointReference& r = in.reference;
          const double u0 = r.qddot[0] + toe.kd * (r.qdot[0] - in.qdot[0]) + toe.kp * (r.q[0] - in.q[0]);
          REQUIRE(tau[0] != 0.0);
          REQUIRE(qdd[0] == Approx(u0).epsilon(1e-8).margin(1e-8 * std::abs(u0)));
          const ControlOutput passive_out = test::outputAt(*passive, dynamics.nominalModel(), in);
          const VectorN& tau_passive = passive_out.tau;
          REQUIRE(tau_passive[0] == 0.0);
          // An acceleration-level law keeps its command on the actuated joints (eq. 36 with all rows).
          const VectorN qdd_passive = nominalAcceleration(dynamics, in, tau_passive);
          REQUIRE((actuatedPart(qdd) - actuatedPart(qdd_passive)).cwiseAbs().maxCoeff() <=
                  1e-8 * actuatedPart(qdd).cwiseAbs().maxCoeff());
          // The toe moment (the built-ins report it): tau_0 when actuated; what the passive toe would
          // have needed, the same number, since both see the same state and command.
          if (!controller->outputs().toe_moment) continue;
          REQUIRE(out.toe_moment_required == tau[0]);
          REQUIRE(passive_out.toe_moment_required == Approx(tau[0]).epsilon(1e-9));
        }
      }
    }
  }
}

TEST_CASE("stanceToeTorque and torqueWithStanceToe: passive gives exactly no toe torque") {
  std::mt19937 rng(11);
  for (const RobotDescription* robot : test::shippedRobots()) {
    const int n = robot->dof();
    const BipedDynamics dynamics = test::nominalDynamics(Stance::Right, *robot);
    for (int k = 0; k < 20; ++k) {
      INFO(robot->name << ", sample " << k);
      const ControlInput in = test::randomInput(rng, 0, 0, *robot);
      DynamicsTerms t(n);
      dynamics.nominal(in.q, in.qdot, t);
      const ActuatedVector u = actuatedPart(test::uniformVector(rng, 50.0, n));
      const UnderactuatedTorque out = torqueWithStanceToe(t, StanceToe::Passive, {1e4, 500}, in, u);
      CHECK(out.tau[0] == 0.0);
      CHECK(out.tau == torqueWithPassiveToe(t, u).tau);
      CHECK(stanceToeTorque(t, StanceToe::Passive, {1e4, 500}, in, u) == 0.0);
    }
  }
  CHECK(stanceToeFromString("actuated") == StanceToe::Actuated);
  CHECK_THROWS_WITH(stanceToeFromString("pinned"), Catch::Contains("'pinned'") && Catch::Contains("passive, actuated"));
}

TEST_CASE("RABBIT: ctc, ctc_matched, iabc and backstepping hold its standing posture on the nominal closed-form plant") {
  // Single support on the right foot for 0.5 s at the default 0.25 ms sample period, the
  // controller driven here sample by sample with a zero-order hold, as the closed loop does. The
  // standing posture puts the nominal centre of mass over the foot, so on the nominal plant
  // (alpha = beta = 0) the passive contact angle q0 stays too: nothing but the controller's own
  // error moves the robot.
  const RobotDescription& robot = test::rabbitRobot();
  const int n = robot.dof();
  REQUIRE(robot.standing_posture_rad.size() == 5u);
  const VectorN posture = Eigen::Map<const Eigen::VectorXd>(robot.standing_posture_rad.data(), n);
  const ControllerRegistry registry = test::builtinRegistry(robot);
  const double h = 2.5e-4;
  const int samples = 2000;
  for (const std::string name : {"ctc", "ctc_matched", "iabc", "backstepping"}) {
    INFO(name);
    ClosedFormRk4Plant plant(RobotModel::make(robot), {0.0, 0.0}, 1);
    plant.setState(Stance::Right, posture, VectorN::Zero(n), 0.0);
    auto controller = registry.create(name, {});
    const NominalModel model = plant.dynamics().nominalModel();
    controller->reset(model, true);
    ControlInput in;
    ControlOutput out;
    in.reference.q = posture;
    in.reference.qdot = VectorN::Zero(n);
    in.reference.qddot = VectorN::Zero(n);
    double worst_actuated = 0.0, worst_contact = 0.0, worst_rate = 0.0;
    long allocations = 0;
    for (int k = 0; k < samples; ++k) {
      // One sample of the loop, counted (the assertions, which may allocate, come after).
      const long before = test::heapAllocations();
      in.t = k * h;
      in.dt = k ? h : 0.0;
      in.q = plant.q();
      in.qdot = plant.qdot();
      model.terms(in.q, in.qdot, in.nominal);
      controller->computeControl(in, out);
      const VectorN& tau = out.tau;
      plant.advance(tau, (k + 1) * h);
      if (k > 0) allocations += test::heapAllocations() - before;  // the first sample may size things
      REQUIRE(tau.size() == n);
      REQUIRE(tau.allFinite());
      REQUIRE(tau[0] == 0.0);  // the point foot is passive
      worst_actuated = std::max(worst_actuated, (actuatedPart(plant.q()) - actuatedPart(posture)).cwiseAbs().maxCoeff());
      worst_contact = std::max(worst_contact, std::abs(plant.q()[0] - posture[0]));
      worst_rate = std::max(worst_rate, plant.qdot().cwiseAbs().maxCoeff());
    }
    INFO("worst actuated error " << worst_actuated << " rad, contact drift " << worst_contact << " rad, rate "
                                 << worst_rate << " rad/s");
    CHECK(plant.time() == Approx(samples * h).epsilon(1e-12));
    // CTC and the ablation see the exact model and start on the reference: only rounding and
    // the 1e-8 m of the standing posture's centre of mass move anything (measured: 4e-8 rad on
    // q0, less on the others). IABC's networks start from random weights, an output of order
    // 1 rad/s^2 against error dynamics of 1e4 /s^2 (measured: 2e-5 rad, 8e-4 rad/s).
    const double tolerance = name == "iabc" ? 2e-4 : 1e-6;
    CHECK(worst_actuated < tolerance);
    CHECK(worst_contact < tolerance);
    CHECK(worst_rate < 10 * tolerance);
    // Still standing: every joint well above the ground, the lifted swing foot too.
    const Posture p = plant.dynamics().posture(plant.q());
    for (int j = 1; j < n; ++j) CHECK(p.joint[j].y() > 0.3);
    CHECK(p.swing_contact.y() > 0.0);
    // The closed loop's per-sample work, controller and plant, allocates nothing.
    CHECK(allocations == 0);
  }
}

// The closed-form RK4 plant against the Simbody plant (same plant equation, both stances, actual
// masses and disturbance, with and without the mass-rate term, every shipped robot), its
// fourth-order convergence in the substeps, the same unphysical-model errors, and no heap
// allocation per advance for any shipped robot.
#include "biped/plants/closed_form_plant.hpp"
#include "biped/plants/simbody_plant.hpp"
#include "fixtures.hpp"
#include "robot_test_support.hpp"
#include "support/allocation_counter.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

using namespace biped;

namespace {

RobotDescription clampedRobot(const std::string& path = defaultRobotPath()) {
  RobotDescription robot = loadRobotDescription(path);
  robot.mass_policy = MassPolicy::Clamp;  // as the paper's scenario
  return robot;
}

struct Sample {
  VectorN q, qdot;
};

// A computed-torque hold of the robot's reference posture (the paper's initial vector for the
// nine-link robot) on the nominal model (100 rad/s, critically
// damped: CTC's gains) plus a 3 Hz ripple of the target, tau_0 = 0, each plant driven by its own state every 0.25 ms
// as the closed loop drives it. The actual plant differs from the nominal one, so it moves.
std::vector<Sample> drive(PlantBackend& plant, Stance stance, double t0, double duration) {
  const double h = 2.5e-4;
  const int dof = plant.dynamics().dof();
  const VectorN q_hold = test::referencePosture(plant.dynamics().robot());
  plant.setState(stance, q_hold, VectorN::Constant(dof, 0.2), t0);
  std::vector<Sample> out;
  const int n = static_cast<int>(std::lround(duration / h));
  for (int k = 0; k < n; ++k) {
    const double t = t0 + k * h;
    VectorN target = q_hold;
    for (int j = 1; j < dof; ++j) target[j] += 0.1 * std::sin(2 * M_PI * 3.0 * t + j);
    DynamicsTerms n;
    plant.dynamics().nominal(plant.q(), plant.qdot(), n);
    VectorN qdd = -1e4 * (plant.q() - target) - 200.0 * plant.qdot();
    // The free joint's acceleration that tau_0 = 0 implies (row 0 of the nominal model), so the
    // actuated torques do not fight it.
    const VectorN bias = n.C + n.G + n.F;
    qdd[0] = -(n.M.row(0).tail(dof - 1).dot(qdd.tail(dof - 1)) + bias[0]) / n.M(0, 0);
    VectorN tau = n.M * qdd + bias;
    tau[0] = 0.0;
    plant.advance(tau, t0 + (k + 1) * h);
    out.push_back({plant.q(), plant.qdot()});
  }
  return out;
}

struct RunDifference {
  double q = 0, qdot = 0;  // rad, rad/s: largest over the run
};

RunDifference difference(const std::vector<Sample>& a, const std::vector<Sample>& b) {
  RunDifference d;
  for (std::size_t k = 0; k < a.size(); ++k) {
    d.q = std::max(d.q, (a[k].q - b[k].q).cwiseAbs().maxCoeff());
    d.qdot = std::max(d.qdot, (a[k].qdot - b[k].qdot).cwiseAbs().maxCoeff());
  }
  return d;
}

// The two backends on the same driven run. From t = 0.3 s, where Table 1's m1 and m3 are both
// near their nominal values (the clamp at the start is crossed by the closed-loop comparison,
// tests/experiments).
void checkPlantsAgree(const RobotDescription& robot) {
  for (Stance stance : {Stance::Right, Stance::Left}) {
    INFO(toString(stance));
    SimbodyPlant reference(RobotModel::make(robot), {1.0, 1.0}, 1e-10);
    ClosedFormRk4Plant closed_form(RobotModel::make(robot), {1.0, 1.0}, 1);
    const auto a = drive(reference, stance, 0.3, 0.2);
    const auto b = drive(closed_form, stance, 0.3, 0.2);
    const RunDifference e = difference(a, b);
    double motion = 0;
    for (const auto& s : a) motion = std::max(motion, (s.q - test::referencePosture(robot)).cwiseAbs().maxCoeff());
    INFO(robot.name << ": max |q error| " << e.q << " rad, max |qdot error| " << e.qdot << " rad/s, motion " << motion);
    CHECK(motion > 0.05);  // the run really moves
    CHECK(e.q < 1e-8);
    CHECK(e.qdot < 1e-6);
  }
}

}  // namespace

TEST_CASE("the closed-form RK4 plant follows the Simbody plant on a driven run, both stances") {
  for (const std::string& path : test::shippedRobotPaths()) checkPlantsAgree(clampedRobot(path));
}

TEST_CASE("with the mass-rate term both plants still agree, and the term changes the run") {
  RobotDescription robot = clampedRobot();
  robot.mass_rate_term = true;
  checkPlantsAgree(robot);
  ClosedFormRk4Plant with(RobotModel::make(robot), {1.0, 1.0}, 1), without(RobotModel::make(clampedRobot()), {1.0, 1.0}, 1);
  const RunDifference effect = difference(drive(with, Stance::Right, 0.3, 0.2), drive(without, Stance::Right, 0.3, 0.2));
  INFO("effect of the term: " << effect.q << " rad, " << effect.qdot << " rad/s");
  CHECK(effect.q > 1e-6);  // far above the backends' agreement, so both really apply it
}

TEST_CASE("the closed-form plant converges at fourth order in its substeps") {
  const RobotDescription robot = clampedRobot();
  VectorN tau = VectorN::Constant(9, 8.0);
  tau[0] = 0.0;
  // One interval of 2 ms (away from the clamp), long enough that the error is far above round-off.
  auto endState = [&](int substeps) {
    ClosedFormRk4Plant plant(RobotModel::make(robot), {1.0, 1.0}, substeps);
    plant.setState(Stance::Left, test::paperInitialQ(), VectorN::Constant(9, -0.5), 0.1);
    plant.advance(tau, 0.102);
    VectorN x = plant.q();
    return std::make_pair(x, plant.qdot());
  };
  const auto exact = endState(256);
  std::vector<double> errors;
  for (int n : {2, 4, 8, 16}) {
    const auto s = endState(n);
    errors.push_back(std::max((s.first - exact.first).cwiseAbs().maxCoeff(), 1e-3 * (s.second - exact.second).cwiseAbs().maxCoeff()));
  }
  for (std::size_t i = 0; i + 1 < errors.size(); ++i) {
    const double ratio = errors[i] / errors[i + 1];
    INFO("error at " << (2 << i) << " substeps " << errors[i] << ", ratio to twice as many " << ratio);
    CHECK(ratio > 12.0);  // 2^4 = 16
    CHECK(ratio < 20.0);
  }
}

TEST_CASE("both plants stop with the same unphysical-model error") {
  RobotDescription robot = loadRobotDescription(defaultRobotPath());
  robot.mass_policy = MassPolicy::Error;  // m1 = 1.6 cos t < 0 from pi/2 s on
  SimbodyPlant simbody(RobotModel::make(robot), {1.0, 1.0}, 1e-7);
  ClosedFormRk4Plant closed_form(RobotModel::make(robot), {1.0, 1.0}, 1);
  std::string messages[2];
  int i = 0;
  for (PlantBackend* plant : {static_cast<PlantBackend*>(&simbody), static_cast<PlantBackend*>(&closed_form)}) {
    plant->setState(Stance::Right, test::paperInitialQ(), VectorN::Zero(9), 1.0);
    try {
      plant->advance(VectorN::Zero(9), 2.0);
    } catch (const UnphysicalModelError& e) {
      messages[i] = e.what();
    }
    ++i;
  }
  CHECK_THAT(messages[0], Catch::Contains("right_toe") && Catch::Contains("negative"));
  CHECK_THAT(messages[1], Catch::Contains("right_toe") && Catch::Contains("negative"));
  CHECK_THROWS_WITH(ClosedFormRk4Plant(RobotModel::make(robot), {1.0, 1.0}, 0), Catch::Contains("substeps") && Catch::Contains(">= 1"));
  CHECK_THROWS_WITH(plantKindFromString("ode45"), Catch::Contains("simbody") && Catch::Contains("closed-form"));
}

TEST_CASE("the closed-form plant allocates nothing per advance or stance exchange") {
  const std::string path = GENERATE(from_range(test::shippedRobotPaths()));
  RobotDescription robot = clampedRobot(path);
  robot.mass_rate_term = GENERATE(false, true);
  INFO(robot.name << ", mass_rate_term " << robot.mass_rate_term);
  ClosedFormRk4Plant plant(RobotModel::make(robot), {1.0, 1.0}, 2);
  const int n = robot.dof();
  const VectorN q0 = test::referencePosture(robot);
  VectorN tau = VectorN::Constant(n, 3.0);
  // Warm-up on both stances: muParser compiles an expression at its first evaluation.
  plant.setState(Stance::Left, q0, VectorN::Zero(n), 0.0);
  plant.advance(tau, 2.5e-4);
  plant.setState(Stance::Right, q0, VectorN::Zero(n), 0.0);
  plant.advance(tau, 2.5e-4);
  const long before = test::heapAllocations();
  VectorN qdd;
  for (int k = 1; k < 200; ++k) {
    plant.startAcceleration(tau, {}, qdd);
    plant.advance(tau, (k + 1) * 2.5e-4);
  }
  plant.setState(Stance::Left, plant.q(), plant.qdot(), plant.time());
  for (int k = 200; k < 210; ++k) plant.advance(tau, (k + 1) * 2.5e-4);
  CHECK(test::heapAllocations() - before == 0);
  CHECK(plant.q().allFinite());
}

TEST_CASE("the closed-form plant's start acceleration is the plant equation's and changes no advance") {
  const RobotDescription robot = clampedRobot();
  ClosedFormRk4Plant asked(RobotModel::make(robot), {1.0, 1.0}, 1), plain(RobotModel::make(robot), {1.0, 1.0}, 1);
  SimbodyPlant simbody(RobotModel::make(robot), {1.0, 1.0}, 1e-7);
  const VectorN tau = VectorN::Constant(9, 4.0), other = VectorN::Constant(9, -2.0);
  for (const Stance stance : {Stance::Right, Stance::Left}) {
    asked.setState(stance, test::paperInitialQ(), VectorN::Constant(9, 0.3), 0.1);
    plain.setState(stance, test::paperInitialQ(), VectorN::Constant(9, 0.3), 0.1);
    simbody.setState(stance, test::paperInitialQ(), VectorN::Constant(9, 0.3), 0.1);
    for (int k = 0; k < 20; ++k) {
      const double t_next = 0.1 + (k + 1) * 2.5e-4;
      VectorN qdd, expected, qdd_simbody;
      // Odd samples ask with another torque than the advance holds: the advance must not reuse it.
      asked.startAcceleration(k % 2 ? other : tau, {}, qdd);
      const BipedDynamics& dyn = asked.dynamics();
      dyn.actualAcceleration(dyn.actualInstant(asked.time()), asked.q(), asked.qdot(), k % 2 ? other : tau, expected);
      CHECK(qdd == expected);
      simbody.setState(stance, asked.q(), asked.qdot(), asked.time());
      simbody.startAcceleration(k % 2 ? other : tau, {}, qdd_simbody);
      CHECK(test::relativeError(qdd_simbody, expected) < 1e-12);
      asked.advance(tau, t_next);
      plain.advance(tau, t_next);
      CHECK(asked.q() == plain.q());
      CHECK(asked.qdot() == plain.qdot());
    }
  }
}

TEST_CASE("the plant takes the caller's nominal terms exactly where the actual model is the nominal one") {
  const std::string path = GENERATE_COPY(from_range(test::shippedRobotPaths()));
  const double alpha = GENERATE(0.0, 0.5);
  const bool mass_rate_term = GENERATE(false, true);
  const bool friction = GENERATE(false, true);
  RobotDescription robot = clampedRobot(path);
  robot.mass_rate_term = mass_rate_term;
  if (friction) {
    robot.joints[1].viscous_nominal_Nms = 0.3;
    robot.joints[1].viscous_actual_Nms = 0.5;
    robot.joints[2].coulomb_nominal_Nm = 0.2;
    robot.joints[2].coulomb_actual_Nm = 0.1;
  }
  INFO(robot.name << ", alpha " << alpha << ", mass_rate_term " << mass_rate_term << ", friction " << friction);
  const auto model = RobotModel::make(robot);
  ClosedFormRk4Plant computing(model, {alpha, 0.0}, 1), given(model, {alpha, 0.0}, 1), misled(model, {alpha, 0.0}, 1);
  const int n = robot.dof();
  const VectorN q = test::referencePosture(robot), qdot = VectorN::LinSpaced(n, -0.8, 0.6);
  const VectorN tau = VectorN::LinSpaced(n, 2.0, -3.0);
  for (ClosedFormRk4Plant* plant : {&computing, &given, &misled}) plant->setState(Stance::Right, q, qdot, 0.1);
  const BipedDynamics& dyn = computing.dynamics();
  // Nominal means: masses constant and nominal, the same friction, no mass-rate term.
  const bool nominal_model = alpha == 0.0 && !mass_rate_term;
  CHECK(dyn.actualTermsAreNominal() == nominal_model);
  AngleTrig trig;
  absoluteAngleTrig(dyn.chain(), q, trig);
  DynamicsTerms nominal(n);
  dyn.nominal(trig, qdot, nominal);
  DynamicsTerms wrong = nominal;  // positive definite, and not this state's terms
  wrong.M *= 2.0;
  wrong.C.array() += 1.0;
  VectorN qdd_computed, qdd_given, qdd_misled;
  computing.startAcceleration(tau, {}, qdd_computed);
  given.startAcceleration(tau, {&trig, &nominal}, qdd_given);
  misled.startAcceleration(tau, {&trig, &wrong}, qdd_misled);
  CHECK(qdd_given == qdd_computed);  // to the bit, taken or not
  // Taken where the model is nominal (so terms from elsewhere show), ignored otherwise.
  CHECK((qdd_misled == qdd_computed) == !nominal_model);
  computing.advance(tau, 0.1 + 2.5e-4);
  given.advance(tau, 0.1 + 2.5e-4);
  CHECK(given.q() == computing.q());
  CHECK(given.qdot() == computing.qdot());
}

// Physics of the models, for every shipped robot: the passive frictionless nominal robot
// conserves energy (Simbody's error-controlled integration, and the closed form under fixed-step
// RK4), and the power balance d/dt (T + V) = qdot . (tau - F) holds along a driven Simbody run
// with friction and, instantaneously, for the closed form at random states and torques (random
// planar trees too).
#include "biped/dynamics/biped_dynamics.hpp"
#include "biped/plants/simbody_biped.hpp"
#include "robot_test_support.hpp"

#include <catch2/catch.hpp>

#include <Eigen/Cholesky>

#include <cmath>
#include <random>

using namespace biped;

namespace {

double totalEnergy(const SimbodyBiped& m, const SimTK::State& s) {
  m.system().realize(s, SimTK::Stage::Velocity);
  return m.kineticEnergy(s) + m.potentialEnergy(s);
}

double totalEnergy(const BipedDynamics& d, const VectorN& q, const VectorN& qdot) {
  return d.kineticEnergy(q, qdot) + d.potentialEnergy(q);
}

// A start that moves every joint: the reference posture leaning forward, and joint rates of
// either sign (the nine-link robot's are those this test always used).
test::RobotState fallingStart(const RobotDescription& robot) {
  const int n = robot.dof();
  test::RobotState s{test::referencePosture(robot), VectorN(n)};
  s.q[0] += 0.05;
  if (robot.name == "nine_link") {
    s.qdot << 0.3, -0.5, 0.4, 0.8, -0.6, 1.0, -0.7, 0.5, -0.4;
  } else {
    for (int i = 0; i < n; ++i) s.qdot[i] = 0.9 * std::sin(1.9 * i + 0.3);
  }
  return s;
}

// Viscous and Coulomb friction on every joint, the nominal model's (alpha = 0 plants use it).
RobotDescription withFriction(RobotDescription robot) {
  for (int j = 0; j < robot.dof(); ++j) {
    robot.joints[j].viscous_nominal_Nms = 0.5 + 0.1 * j;
    robot.joints[j].coulomb_nominal_Nm = 0.2;
  }
  return robot;
}

VectorN nominalAcceleration(const BipedDynamics& dyn, const VectorN& q, const VectorN& qdot, const VectorN& tau) {
  DynamicsTerms t(dyn.dof());
  dyn.nominal(q, qdot, t);
  return t.M.llt().solve(tau - t.C - t.G - t.F);
}

struct Rk4Run {
  test::RobotState end;
  double relative_drift = 0;  // largest |E - E0| over the run / max(|E0|, largest T)
};

// Classic RK4 of the unforced nominal model from `start`, at step h for `duration` seconds.
Rk4Run rk4Run(const BipedDynamics& dyn, test::RobotState x, double h, double duration) {
  const VectorN zero = VectorN::Zero(dyn.dof());
  const double e0 = totalEnergy(dyn, x.q, x.qdot);
  double worst = 0, scale = std::abs(e0);
  const long steps = std::lround(duration / h);
  for (long k = 0; k < steps; ++k) {
    const VectorN a1 = nominalAcceleration(dyn, x.q, x.qdot, zero);
    const VectorN v2 = x.qdot + 0.5 * h * a1;
    const VectorN a2 = nominalAcceleration(dyn, x.q + 0.5 * h * x.qdot, v2, zero);
    const VectorN v3 = x.qdot + 0.5 * h * a2;
    const VectorN a3 = nominalAcceleration(dyn, x.q + 0.5 * h * v2, v3, zero);
    const VectorN v4 = x.qdot + h * a3;
    const VectorN a4 = nominalAcceleration(dyn, x.q + h * v3, v4, zero);
    x.q += (h / 6.0) * (x.qdot + 2.0 * (v2 + v3) + v4);
    x.qdot += (h / 6.0) * (a1 + 2.0 * (a2 + a3) + a4);
    worst = std::max(worst, std::abs(totalEnergy(dyn, x.q, x.qdot) - e0));
    scale = std::max(scale, dyn.kineticEnergy(x.q, x.qdot));
  }
  return {x, worst / scale};
}

}  // namespace

TEST_CASE("the passive frictionless nominal Simbody model conserves energy over 2 s") {
  for (const std::string& path : test::shippedRobotPaths()) {
    const RobotDescription robot = loadRobotDescription(path);
    for (Stance stance : {Stance::Right, Stance::Left}) {
      SimbodyBiped model(robot, stance, {0.0, 0.0});
      const test::RobotState start = fallingStart(robot);
      SimTK::State s = model.makeState(start.q, start.qdot);
      const double e0 = totalEnergy(model, s);
      SimTK::RungeKuttaMersonIntegrator integ(model.system());
      integ.setAccuracy(1e-10);
      SimTK::TimeStepper ts(model.system(), integ);
      ts.initialize(s);
      double worst = 0, scale = std::abs(e0);
      for (int k = 1; k <= 20; ++k) {
        ts.stepTo(0.1 * k);
        const SimTK::State& now = integ.getState();
        const double e = totalEnergy(model, now);
        worst = std::max(worst, std::abs(e - e0));
        scale = std::max(scale, model.kineticEnergy(now));
      }
      INFO(robot.name << ", stance " << toString(stance) << " E0 " << e0 << " J, worst drift " << worst << " J, "
                      << integ.getNumStepsTaken() << " steps");
      CHECK(worst / scale < 1e-8);
      CHECK(model.qdot(integ.getState()).norm() > 1.0);  // it really moved
    }
  }
}

TEST_CASE("the closed-form nominal model conserves energy under RK4 at a small step") {
  // Unforced and frictionless: M qdd + C + G = 0, half a second from a start that moves every
  // joint (the nine-link robot falls to 40 rad/s, its light toe links make it stiff). The drift
  // must be tiny, and be RK4's own: 16 times smaller at half the step (fourth order), where a
  // model whose C or G do not come from the Lagrangian of its energies would drift at any step.
  for (const std::string& path : test::shippedRobotPaths()) {
    const RobotDescription robot = loadRobotDescription(path);
    for (Stance stance : {Stance::Right, Stance::Left}) {
      const BipedDynamics dyn(robot, stance, {0.0, 0.0});
      const Rk4Run fine = rk4Run(dyn, fallingStart(robot), 1e-5, 0.5);
      const Rk4Run coarse = rk4Run(dyn, fallingStart(robot), 2e-5, 0.5);
      INFO(robot.name << ", stance " << toString(stance) << ": relative drift " << fine.relative_drift
                      << " at h = 10 us, " << coarse.relative_drift << " at 20 us; final |qdot| "
                      << fine.end.qdot.norm() << " rad/s");
      CHECK(fine.relative_drift < 1e-9);
      if (coarse.relative_drift > 1e-11) CHECK(coarse.relative_drift / fine.relative_drift > 12.0);
      CHECK(fine.end.qdot.norm() > 1.0);  // it really moved
      // Simbody's energies are the closed form's at the end state.
      SimbodyBiped model(robot, stance, {0.0, 0.0}, SimbodyBiped::PlantForce::None);
      SimTK::State s = model.makeState(fine.end.q, fine.end.qdot);
      model.system().realize(s, SimTK::Stage::Velocity);
      CHECK(model.kineticEnergy(s) == Approx(dyn.kineticEnergy(fine.end.q, fine.end.qdot)).epsilon(1e-12));
      CHECK(model.potentialEnergy(s) == Approx(dyn.potentialEnergy(fine.end.q)).epsilon(1e-12).margin(1e-9));
    }
  }
}

TEST_CASE("power balance along a driven Simbody run with friction") {
  for (const std::string& path : test::shippedRobotPaths()) {
    const RobotDescription robot = withFriction(loadRobotDescription(path));
    const int n = robot.dof();
    SimbodyBiped model(robot, Stance::Right, {0.0, 0.0});
    VectorN q = test::referencePosture(robot), qdot(n);
    if (robot.name == "nine_link")
      qdot << 0.2, -0.3, 0.4, 0.5, -0.6, 0.7, -0.2, 0.3, -0.4;
    else
      for (int j = 0; j < n; ++j) qdot[j] = 0.5 * std::cos(1.3 * j + 0.2);
    SimTK::State s = model.makeState(q, qdot);
    SimTK::RungeKuttaMersonIntegrator integ(model.system());
    integ.setAccuracy(1e-12);
    SimTK::TimeStepper ts(model.system(), integ);
    ts.initialize(s);
    int checked = 0;
    for (int k = 0; k < 5; ++k) {
      // A new held torque each interval: the zero-order hold the controllers will use.
      VectorN tau(n);
      for (int j = 0; j < n; ++j) tau[j] = j == 0 ? 0.0 : 20.0 * std::sin(1.0 + k + 0.7 * j);
      SimTK::State& st = ts.updIntegrator().updAdvancedState();
      model.setTorque(st, tau);
      ts.initialize(st);
      const double t0 = st.getTime();
      const double h = 1e-4;
      ts.stepTo(t0 + 0.05);
      const double e_minus = totalEnergy(model, integ.getState());
      ts.stepTo(t0 + 0.05 + h);
      const SimTK::State mid = integ.getState();
      const VectorN v = model.qdot(mid);
      const double power = v.dot(tau - model.dynamics().nominalFriction(v));
      ts.stepTo(t0 + 0.05 + 2 * h);
      const double e_plus = totalEnergy(model, integ.getState());
      const double de_dt = (e_plus - e_minus) / (2 * h);
      INFO(robot.name << " interval " << k << " dE/dt " << de_dt << " power " << power);
      CHECK(std::abs(de_dt - power) < 1e-5 * std::max(1.0, std::abs(power)));
      ++checked;
      ts.stepTo(t0 + 0.1);
    }
    CHECK(checked == 5);
  }
}

TEST_CASE("the closed form's power balance dE/dt = qdot . (tau - F) at random states and torques") {
  // Along the motion through (q, qdot) with the acceleration qdd of M qdd + C + G + F = tau:
  // q(s) = q + s qdot + s^2/2 qdd, qdot(s) = qdot + s qdd, whose E(s) has dE/ds = dE/dt at s = 0;
  // a central difference of E in s against qdot . (tau - F).
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<std::pair<RobotDescription, std::vector<Stance>>> cases;
  for (const std::string& path : test::shippedRobotPaths())
    cases.push_back({withFriction(loadRobotDescription(path)), {Stance::Right, Stance::Left}});
  for (int k = 0; k < 10; ++k)
    cases.push_back({withFriction(test::randomTree(rng, std::uniform_int_distribution<int>(2, 12)(rng))), {Stance::Right}});
  double worst = 0;
  for (const auto& [robot, stances] : cases) {
    for (Stance stance : stances) {
      const BipedDynamics dyn(robot, stance, {0.0, 0.0});
      const int n = dyn.dof();
      for (int trial = 0; trial < 10; ++trial) {
        const test::RobotState x = test::randomState(robot, rng, 0.6, 2.0);
        VectorN tau(n);
        for (int j = 0; j < n; ++j) tau[j] = j == 0 ? 0.0 : 40.0 * u(rng);
        const VectorN qdd = nominalAcceleration(dyn, x.q, x.qdot, tau);
        const auto energyAt = [&](double t) {
          return totalEnergy(dyn, VectorN(x.q + t * x.qdot + 0.5 * t * t * qdd), VectorN(x.qdot + t * qdd));
        };
        const auto centralDifference = [&](double s) { return (energyAt(s) - energyAt(-s)) / (2 * s); };
        // Richardson's extrapolation of two central differences (error O(s^4)): the nine-link
        // robot's light toe links accelerate at 1e5 rad/s^2, which makes E(s) strongly curved.
        const double s = 2e-6;
        const double de_dt = (4.0 * centralDifference(0.5 * s) - centralDifference(s)) / 3.0;
        const VectorN friction = dyn.nominalFriction(x.qdot);
        const double power = x.qdot.dot(tau - friction);
        // The scale of the terms that cancel: the power of each generalized force.
        DynamicsTerms t(n);
        dyn.nominal(x.q, x.qdot, t);
        const double scale = std::max({1.0, std::abs(x.qdot.dot(tau)), std::abs(x.qdot.dot(t.G)),
                                       std::abs(x.qdot.dot(t.C)), std::abs(x.qdot.dot(friction))});
        INFO(robot.name << " (" << n << " links), " << toString(stance) << " trial " << trial << ": dE/dt " << de_dt
                        << " W, qdot.(tau - F) " << power << " W");
        worst = std::max(worst, std::abs(de_dt - power) / scale);
        CHECK(std::abs(de_dt - power) < 2e-8 * scale);
      }
    }
  }
  INFO("worst relative power imbalance " << worst);
  CHECK(worst < 2e-8);
}

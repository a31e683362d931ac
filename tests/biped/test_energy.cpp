// Physics of the Simbody model: the passive frictionless nominal robot conserves energy, and a
// driven run with friction satisfies the power balance d/dt (T + V) = qdot . (tau - F).
#include "biped/plants/simbody_biped.hpp"
#include "fixtures.hpp"

#include <catch2/catch.hpp>

using namespace biped;

namespace {

double totalEnergy(const SimbodyBiped& m, const SimTK::State& s) {
  m.system().realize(s, SimTK::Stage::Velocity);
  return m.kineticEnergy(s) + m.potentialEnergy(s);
}

}  // namespace

TEST_CASE("the passive frictionless nominal model conserves energy over 2 s") {
  for (Stance stance : {Stance::Right, Stance::Left}) {
    SimbodyBiped model(loadRobotDescription(defaultRobotPath()), stance, {0.0, 0.0});
    Vector9 q = test::paperInitialQ(), qdot;
    q[0] += 0.05;  // lean forward so it falls and every joint moves
    qdot << 0.3, -0.5, 0.4, 0.8, -0.6, 1.0, -0.7, 0.5, -0.4;
    SimTK::State s = model.makeState(q, qdot);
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
    INFO("stance " << toString(stance) << " E0 " << e0 << " J, worst drift " << worst << " J, " << integ.getNumStepsTaken() << " steps");
    CHECK(worst / scale < 1e-8);
    CHECK(SimbodyBiped::qdot(integ.getState()).norm() > 1.0);  // it really moved
  }
}

TEST_CASE("power balance along a driven run with friction") {
  RobotDescription robot = loadRobotDescription(defaultRobotPath());
  for (int j = 0; j < kDof; ++j) {
    robot.friction_nominal.viscous_Nms[j] = 0.5 + 0.1 * j;
    robot.friction_nominal.coulomb_Nm[j] = 0.2;
  }
  SimbodyBiped model(robot, Stance::Right, {0.0, 0.0});
  Vector9 q = test::paperInitialQ(), qdot;
  qdot << 0.2, -0.3, 0.4, 0.5, -0.6, 0.7, -0.2, 0.3, -0.4;
  SimTK::State s = model.makeState(q, qdot);
  SimTK::RungeKuttaMersonIntegrator integ(model.system());
  integ.setAccuracy(1e-12);
  SimTK::TimeStepper ts(model.system(), integ);
  ts.initialize(s);
  int checked = 0;
  for (int k = 0; k < 5; ++k) {
    // A new held torque each interval: the zero-order hold the controllers will use.
    Vector9 tau;
    for (int j = 0; j < kDof; ++j) tau[j] = j == 0 ? 0.0 : 20.0 * std::sin(1.0 + k + 0.7 * j);
    SimTK::State& st = ts.updIntegrator().updAdvancedState();
    model.setTorque(st, tau);
    ts.initialize(st);
    const double t0 = st.getTime();
    const double h = 1e-4;
    ts.stepTo(t0 + 0.05);
    const double e_minus = totalEnergy(model, integ.getState());
    ts.stepTo(t0 + 0.05 + h);
    const SimTK::State mid = integ.getState();
    const Vector9 v = SimbodyBiped::qdot(mid);
    const double power = v.dot(tau - model.dynamics().nominalFriction(v));
    ts.stepTo(t0 + 0.05 + 2 * h);
    const double e_plus = totalEnergy(model, integ.getState());
    const double de_dt = (e_plus - e_minus) / (2 * h);
    INFO("interval " << k << " dE/dt " << de_dt << " power " << power);
    CHECK(std::abs(de_dt - power) < 1e-5 * std::max(1.0, std::abs(power)));
    ++checked;
    ts.stepTo(t0 + 0.1);
  }
  CHECK(checked == 5);
}

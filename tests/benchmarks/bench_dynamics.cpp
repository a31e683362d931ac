// Cost of the dynamics on the hot path: the nominal M, C, G a controller evaluates every sample,
// and one right-hand side of the actual plant (Simbody forward dynamics with ActualPlantForce)
// against Simbody's plain forward dynamics of the same tree, for each shipped robot (nine_link:
// Table 1 of the paper, rabbit: RABBIT); and what making a run's actual model costs. Run:
// scripts/bench.sh
#include "biped/dynamics/biped_dynamics.hpp"
#include "biped/plants/simbody_biped.hpp"

#include <benchmark/benchmark.h>


using namespace biped;

namespace {

enum class Robot { NineLink, Rabbit };

const RobotDescription& robot(Robot which) {
  static const RobotDescription nine_link = loadRobotDescription(defaultRobotPath());
  static const RobotDescription rabbit = loadRobotDescription(rabbitRobotPath());
  return which == Robot::NineLink ? nine_link : rabbit;
}

// A generic posture of each robot: the paper's initial vector, a walking posture of RABBIT.
VectorN postureQ(Robot which) {
  if (which == Robot::NineLink) {
    VectorN q(9);
    q << 1.92, 1.92, 1.57, 0, 0, 0, 0, 1.57, 1.92;
    return q;
  }
  VectorN q(5);
  q << 1.40, 0.35, -0.20, 0.45, -0.50;
  return q;
}

int dof(Robot which) { return robot(which).dof(); }

// Each iteration perturbs q so no cached result is reused.
void BM_NominalClosedForm(benchmark::State& st, Robot which) {
  const BipedDynamics dyn(robot(which), Stance::Right, {1, 1});
  VectorN q = postureQ(which), qdot = VectorN::Constant(dof(which), 0.3);
  DynamicsTerms t(dof(which));
  for (auto _ : st) {
    q[3] += 1e-9;
    dyn.nominal(q, qdot, t);
    benchmark::DoNotOptimize(t);
  }
}
BENCHMARK_CAPTURE(BM_NominalClosedForm, nine_link, Robot::NineLink);
BENCHMARK_CAPTURE(BM_NominalClosedForm, rabbit, Robot::Rabbit);

void BM_NominalSimbody(benchmark::State& st, Robot which) {
  SimbodyBiped model(robot(which), Stance::Right, {1, 1}, SimbodyBiped::PlantForce::None);
  SimTK::State s = model.makeState(postureQ(which), VectorN::Constant(dof(which), 0.3));
  for (auto _ : st) {
    s.updQ()[3] += 1e-9;
    model.system().realize(s, SimTK::Stage::Velocity);
    MatrixN m = model.massMatrix(s);
    VectorN c = model.coriolis(s), g = model.gravity(s);
    benchmark::DoNotOptimize(m);
    benchmark::DoNotOptimize(c);
    benchmark::DoNotOptimize(g);
  }
}
BENCHMARK_CAPTURE(BM_NominalSimbody, nine_link, Robot::NineLink);
BENCHMARK_CAPTURE(BM_NominalSimbody, rabbit, Robot::Rabbit);

void BM_Uncertainty(benchmark::State& st, Robot which) {
  const BipedDynamics dyn(robot(which), Stance::Right, {1, 1});
  const int n = dof(which);
  VectorN q = postureQ(which), qdot = VectorN::Constant(n, 0.3), tau = VectorN::Constant(n, 5.0);
  UncertaintyTerms u;
  double t = 0.5;
  for (auto _ : st) {
    t += 1e-9;
    dyn.uncertainty(t, q, qdot, tau, u);
    benchmark::DoNotOptimize(u);
  }
}
BENCHMARK_CAPTURE(BM_Uncertainty, nine_link, Robot::NineLink);
BENCHMARK_CAPTURE(BM_Uncertainty, rabbit, Robot::Rabbit);

void forwardDynamics(benchmark::State& st, Robot which, SimbodyBiped::PlantForce force) {
  SimbodyBiped model(robot(which), Stance::Right, {1, 1}, force);
  SimTK::State s = model.makeState(postureQ(which), VectorN::Constant(dof(which), 0.3), 0.5);
  for (auto _ : st) {
    // What an integrator does per stage: new time, q and u, then accelerations.
    s.updTime() += 1e-9;
    s.updQ()[3] += 1e-9;
    s.updU()[3] += 1e-9;
    model.system().realize(s, SimTK::Stage::Acceleration);
    benchmark::DoNotOptimize(s.getUDot()[0]);
  }
}

void BM_ForwardDynamicsPlain(benchmark::State& st, Robot which) {
  forwardDynamics(st, which, SimbodyBiped::PlantForce::None);
}
BENCHMARK_CAPTURE(BM_ForwardDynamicsPlain, nine_link, Robot::NineLink);
BENCHMARK_CAPTURE(BM_ForwardDynamicsPlain, rabbit, Robot::Rabbit);

void BM_ForwardDynamicsActualPlant(benchmark::State& st, Robot which) {
  forwardDynamics(st, which, SimbodyBiped::PlantForce::Actual);
}
BENCHMARK_CAPTURE(BM_ForwardDynamicsActualPlant, nine_link, Robot::NineLink);
BENCHMARK_CAPTURE(BM_ForwardDynamicsActualPlant, rabbit, Robot::Rabbit);

}  // namespace

// What a sweep's run pays to make its plant's model: the robot's time-varying expressions are
// copied, from the thread's parsers of earlier runs (TimeExpression), after the first run.
void BM_ActualModelMade(benchmark::State& st, Robot which) {
  const auto model = RobotModel::make(robot(which));
  for (auto _ : st) {
    const BipedDynamics dyn(model, Stance::Right, {1, 1});
    benchmark::DoNotOptimize(&dyn);
  }
}
BENCHMARK_CAPTURE(BM_ActualModelMade, nine_link, Robot::NineLink);

// A time-varying expression parsed (a text no parser of this thread holds) against one copied.
void BM_TimeExpressionParsed(benchmark::State& st) {
  long i = 0;
  for (auto _ : st) {
    const TimeExpression e("1.6*cos(t) + " + std::to_string(++i));
    benchmark::DoNotOptimize(&e);
  }
}
BENCHMARK(BM_TimeExpressionParsed);

void BM_TimeExpressionCopied(benchmark::State& st) {
  const TimeExpression original("1.6*cos(t)");
  for (auto _ : st) {
    const TimeExpression e(original);
    benchmark::DoNotOptimize(&e);
  }
}
BENCHMARK(BM_TimeExpressionCopied);

BENCHMARK_MAIN();

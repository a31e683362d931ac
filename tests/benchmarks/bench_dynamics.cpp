// Cost of the dynamics on the hot path: the nominal M, C, G a controller evaluates every sample,
// and one right-hand side of the actual plant (Simbody forward dynamics with ActualPlantForce)
// against Simbody's plain forward dynamics of the same tree. Run: scripts/bench.sh
#include "biped/dynamics/biped_dynamics.hpp"
#include "biped/plants/simbody_biped.hpp"

#include <benchmark/benchmark.h>

using namespace biped;

namespace {

Vector9 paperQ() {
  Vector9 q;
  q << 1.92, 1.92, 1.57, 0, 0, 0, 0, 1.57, 1.92;
  return q;
}

const RobotDescription& robot() {
  static const RobotDescription r = loadRobotDescription(defaultRobotPath());
  return r;
}

// Each iteration perturbs q so no cached result is reused.
void BM_NominalClosedForm(benchmark::State& st) {
  const BipedDynamics dyn(robot(), Stance::Right, {1, 1});
  Vector9 q = paperQ(), qdot = Vector9::Constant(0.3);
  DynamicsTerms t;
  for (auto _ : st) {
    q[3] += 1e-9;
    dyn.nominal(q, qdot, t);
    benchmark::DoNotOptimize(t);
  }
}
BENCHMARK(BM_NominalClosedForm);

void BM_NominalSimbody(benchmark::State& st) {
  SimbodyBiped model(robot(), Stance::Right, {1, 1}, SimbodyBiped::PlantForce::None);
  SimTK::State s = model.makeState(paperQ(), Vector9::Constant(0.3));
  for (auto _ : st) {
    s.updQ()[3] += 1e-9;
    model.system().realize(s, SimTK::Stage::Velocity);
    Matrix9 m = model.massMatrix(s);
    Vector9 c = model.coriolis(s), g = model.gravity(s);
    benchmark::DoNotOptimize(m);
    benchmark::DoNotOptimize(c);
    benchmark::DoNotOptimize(g);
  }
}
BENCHMARK(BM_NominalSimbody);

void BM_Uncertainty(benchmark::State& st) {
  const BipedDynamics dyn(robot(), Stance::Right, {1, 1});
  Vector9 q = paperQ(), qdot = Vector9::Constant(0.3), tau = Vector9::Constant(5.0);
  UncertaintyTerms u;
  double t = 0.5;
  for (auto _ : st) {
    t += 1e-9;
    dyn.uncertainty(t, q, qdot, tau, u);
    benchmark::DoNotOptimize(u);
  }
}
BENCHMARK(BM_Uncertainty);

void forwardDynamics(benchmark::State& st, SimbodyBiped::PlantForce force) {
  SimbodyBiped model(robot(), Stance::Right, {1, 1}, force);
  SimTK::State s = model.makeState(paperQ(), Vector9::Constant(0.3), 0.5);
  for (auto _ : st) {
    // What an integrator does per stage: new time, q and u, then accelerations.
    s.updTime() += 1e-9;
    s.updQ()[3] += 1e-9;
    s.updU()[3] += 1e-9;
    model.system().realize(s, SimTK::Stage::Acceleration);
    benchmark::DoNotOptimize(s.getUDot()[0]);
  }
}

void BM_ForwardDynamicsPlain(benchmark::State& st) { forwardDynamics(st, SimbodyBiped::PlantForce::None); }
BENCHMARK(BM_ForwardDynamicsPlain);

void BM_ForwardDynamicsActualPlant(benchmark::State& st) { forwardDynamics(st, SimbodyBiped::PlantForce::Actual); }
BENCHMARK(BM_ForwardDynamicsActualPlant);

}  // namespace

BENCHMARK_MAIN();

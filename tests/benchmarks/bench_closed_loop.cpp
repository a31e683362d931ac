// The closed loop on the paper's scenario (experiments/scenarios/paper.toml, single support: one
// 0.8 s step) with each plant backend and controller, as a real-time factor: simulated seconds
// per second of CPU time on one core (issue 4's target: 30 for IABC). Run: scripts/bench.sh
#include "experiments/engine/session.hpp"

#include <benchmark/benchmark.h>

using namespace biped;

namespace {

// Everything but the run itself is built once (Session::prepare, as `biped simulate` builds it).
void closedLoop(benchmark::State& st, const char* controller_name, PlantKind plant, bool keep_samples) {
  Session session;
  Scenario s = loadScenario(paperScenarioPath());
  applyScenarioSetting(s, "controller", controller_name);
  applyScenarioSetting(s, "mode", "single-support");
  s.simulation.plant = plant;
  s.simulation.keep_samples = keep_samples;
  const PreparedRun p = session.prepare(s);
  double simulated_s = 0.0;
  for (auto _ : st) {
    const SimulationResult r = simulateClosedLoop(p.robot, s.levels, *p.gait, *p.controller, s.simulation);
    if (r.status != RunStatus::Ok) st.SkipWithError(("run ended with status " + toString(r.status) + ": " + r.error).c_str());
    simulated_s += r.end_time;
    benchmark::DoNotOptimize(r.metrics);
  }
  st.counters["real_time_factor"] = benchmark::Counter(simulated_s, benchmark::Counter::kIsRate);
}

}  // namespace

BENCHMARK_CAPTURE(closedLoop, iabc_simbody, "iabc", PlantKind::Simbody, true)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(closedLoop, iabc_closed_form, "iabc", PlantKind::ClosedForm, true)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(closedLoop, iabc_closed_form_no_samples, "iabc", PlantKind::ClosedForm, false)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(closedLoop, ctc_closed_form, "ctc", PlantKind::ClosedForm, true)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();

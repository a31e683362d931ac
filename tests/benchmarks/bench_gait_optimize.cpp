// Gait optimisation for the zero dynamics (gaits/gait_optimizer.hpp): the shipped designs
// (gaits/periodic/<robot>.design.toml, as recorded in each gait file's [request]) solved from
// scratch, wall time per design on one core (issue 10's targets: RABBIT under 1 minute, the
// nine-link robot under 10 minutes on 2 cores). Run: scripts/bench.sh
#include "gaits/gait_optimizer.hpp"
#include "gaits/periodic_gait_file.hpp"

#include <benchmark/benchmark.h>

using namespace biped;
using namespace biped::gaits;

namespace {

void optimise(benchmark::State& st, const char* robot_file, const char* gait_file) {
  const RobotDescription robot = loadRobotDescription(std::string(BIPED_SOURCE_DIR) + "/" + robot_file);
  const GaitDesignRequest request = readGaitFile(std::string(BIPED_SOURCE_DIR) + "/" + gait_file, robot).request;
  int evaluations = 0;
  for (auto _ : st) {
    const PeriodicGaitDesign d = optimizeGait(robot, request);
    if (d.solver.max_violation > 10 * request.constraint_tolerance) st.SkipWithError("no feasible gait");
    evaluations = d.solver.evaluations;
    benchmark::DoNotOptimize(d.alpha);
  }
  st.counters["evaluations"] = evaluations;
}

}  // namespace

BENCHMARK_CAPTURE(optimise, rabbit, "biped/robots/rabbit.toml", "gaits/periodic/rabbit.toml")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(optimise, nine_link, "biped/robots/nine_link.toml", "gaits/periodic/nine_link.toml")
    ->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();

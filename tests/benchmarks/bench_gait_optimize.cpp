// Gait optimisation for the zero dynamics: the shipped designs (gaits/periodic/<robot>.design.toml,
// as recorded in each gait file's [request]) solved from scratch by both designers, wall time per
// design on one core (targets: RABBIT under 1 minute, the nine-link robot under 10 minutes).
// SLSQP (gaits/gait_optimizer.hpp) on RABBIT's request; direct collocation with IPOPT from straight
// steps (gaits/collocation_optimizer.hpp) on RABBIT's and on the shipped nine-link request. (SLSQP
// on the nine-link robot within its torque limits finds no gait: docs/gaits.md.)
// Run: scripts/bench.sh
#include "gaits/collocation_optimizer.hpp"
#include "gaits/gait_optimizer.hpp"
#include "gaits/periodic_gait_file.hpp"

#include <benchmark/benchmark.h>

using namespace biped;
using namespace biped::gaits;

namespace {

enum class Method { Slsqp, Collocation };

void optimise(benchmark::State& st, Method method, const char* robot_file, const char* gait_file) {
  const RobotDescription robot = loadRobotDescription(std::string(BIPED_SOURCE_DIR) + "/" + robot_file);
  const GaitDesignRequest request = readGaitFile(std::string(BIPED_SOURCE_DIR) + "/" + gait_file, robot).request;
  int evaluations = 0;
  for (auto _ : st) {
    const PeriodicGaitDesign d = method == Method::Slsqp ? optimizeGait(robot, request)
                                                         : optimizeGaitByCollocation(robot, request).design;
    if (d.solver.max_violation > 10 * request.constraint_tolerance) st.SkipWithError("no feasible gait");
    evaluations = d.solver.evaluations;
    benchmark::DoNotOptimize(d.alpha);
  }
  st.counters["evaluations"] = evaluations;
}

}  // namespace

BENCHMARK_CAPTURE(optimise, slsqp_rabbit, Method::Slsqp, "biped/robots/rabbit.toml", "gaits/periodic/rabbit.toml")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(optimise, collocation_rabbit, Method::Collocation, "biped/robots/rabbit.toml",
                  "gaits/periodic/rabbit.toml")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(optimise, collocation_nine_link, Method::Collocation, "biped/robots/nine_link.toml",
                  "gaits/periodic/nine_link.toml")
    ->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();

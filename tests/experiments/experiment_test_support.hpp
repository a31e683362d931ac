// Helpers shared by the experiment tests: the registries a user gets for the shipped nine-link
// robot, and the heap allocations of one closed-loop run of a given length (for the tests that
// a sample allocates nothing: a longer run must allocate exactly as much).
#pragma once

#include "experiments/engine/scenario_runner.hpp"
#include "support/allocation_counter.hpp"

namespace experiment_test {

struct Registries {
  biped::ControllerRegistry controllers{"controller"};
  biped::gaits::GaitRegistry gaits{"gait"};
  Registries() {
    biped::registerBuiltinControllers(controllers);
    biped::gaits::registerBuiltinGaits(gaits);
  }
};

inline const Registries& registries() {
  static const Registries r;
  return r;
}

// Heap allocations of a run of `duration_s` of the prepared scenario (its settings otherwise),
// and the run's result through `result`.
inline long runAllocations(const biped::PreparedScenario& p, const biped::Scenario& s, double duration_s,
                           biped::SimulationResult& result) {
  biped::SimulationSettings settings = s.simulation;
  settings.duration_s = duration_s;
  const long before = biped::test::heapAllocations();
  result = biped::simulateClosedLoop(p.robot, s.levels, *p.gait, *p.controller, settings);
  return biped::test::heapAllocations() - before;
}

}  // namespace experiment_test

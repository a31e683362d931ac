// Helpers shared by the experiment tests: the session a user gets (the shipped robots, their
// registries), the registries of the shipped nine-link robot, and the heap allocations of one
// closed-loop run of a given length (for the tests that a sample allocates nothing: a longer run
// must allocate exactly as much).
#pragma once

#include "experiments/engine/run_outputs.hpp"
#include "experiments/engine/session.hpp"
#include "support/allocation_counter.hpp"

namespace experiment_test {

// One session for the whole test binary (robots loaded once, as in a sweep).
inline biped::Session& session() {
  static biped::Session s;
  return s;
}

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

// Heap allocations of a run of `duration_s` of the prepared run (its settings otherwise), and the
// run's result through `result`.
inline long runAllocations(const biped::PreparedRun& p, double duration_s, biped::SimulationResult& result) {
  biped::SimulationSettings settings = p.simulation;
  settings.duration_s = duration_s;
  const long before = biped::test::heapAllocations();
  result = biped::simulateClosedLoop(p.robot, p.levels, *p.gait, *p.controller, settings);
  return biped::test::heapAllocations() - before;
}

}  // namespace experiment_test

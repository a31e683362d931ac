// Fuzz target: the sweep-file parser (loadSweepBase, then loadSweep: expansion and validation
// of every run, running none), with the built-in controllers of the base scenario's robot, as
// `biped sweep FILE --check` does. Seeds: experiments/sweeps/*.toml, experiments/slurm/test_sweep.toml.
// The file sits in a temporary directory: a relative base.scenario falls back to the shipped sweeps'.
#include "fuzz_support.hpp"

#include "controllers/controller_registry.hpp"
#include "experiments/batch/sweep_file.hpp"
#include "experiments/engine/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = biped::fuzz::writeInput("sweep.toml", data, size);
  biped::fuzz::refusalOrSuccess([&] {
    biped::ControllerRegistry registry("controller");
    biped::registerBuiltinControllers(registry, biped::loadScenarioRobot(biped::loadSweepBase(path)));
    biped::loadSweep(path, registry);
  });
  return 0;
}

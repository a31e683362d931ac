// Fuzz target: the sweep-file parser (loadSweep: validation of its runs, running
// none) through a session, as `biped sweep FILE --check` does (one session for every input: its
// robots are loaded once, as a sweep's are). Seeds: experiments/sweeps/*.toml, experiments/slurm/test_sweep.toml.
// The file sits in a temporary directory: a relative base.scenario falls back to the shipped sweeps'.
#include "fuzz_support.hpp"

#include "experiments/batch/sweep_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = biped::fuzz::writeInput("sweep.toml", data, size);
  static biped::Session session;
  biped::fuzz::refusalOrSuccess([&] { biped::loadSweep(path, session); });
  return 0;
}

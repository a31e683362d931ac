// Fuzz target: the scenario-file parser (loadScenario) and the robot the scenario names with the
// scenario's actual-model settings (withScenarioActualModel). Seeds: experiments/scenarios/*.toml.
#include "fuzz_support.hpp"

#include "experiments/engine/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = biped::fuzz::writeInput("scenario.toml", data, size);
  biped::fuzz::refusalOrSuccess([&] {
    const biped::Scenario s = biped::loadScenario(path);
    biped::withScenarioActualModel(biped::loadRobotDescription(s.robot_path), s);
  });
  return 0;
}

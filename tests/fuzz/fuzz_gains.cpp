// Fuzz target: the gains-file parser (loadControllerGains), the input read as either robot's
// gains file and as its stance-toe gains file. Seeds: controllers/gains/*.toml.
#include "fuzz_support.hpp"

#include "biped/model/robot_description.hpp"
#include "controllers/controller_gains.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const biped::RobotDescription robots[] = {biped::loadRobotDescription(biped::defaultRobotPath()),
                                                   biped::loadRobotDescription(biped::rabbitRobotPath())};
  const std::string path = biped::fuzz::writeInput("gains.toml", data, size);
  for (const auto& robot : robots) {
    biped::fuzz::refusalOrSuccess(
        [&] { biped::loadControllerGains(robot, path, biped::defaultStanceToeGainsPath(robot)); });
    biped::fuzz::refusalOrSuccess(
        [&] { biped::loadControllerGains(robot, biped::defaultControllerGainsPath(robot), path); });
  }
  return 0;
}

// Fuzz target: the robot-file parser (parseRobotDescription, what loadRobotDescription reads).
// Seeds: biped/robots/*.toml.
#include "fuzz_support.hpp"

#include "biped/model/robot_description.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  biped::fuzz::refusalOrSuccess([&] { biped::parseRobotDescription(biped::fuzz::text(data, size), "<fuzz>"); });
  return 0;
}

// One rule for naming a data file (biped/support/data_directory.hpp, docs/experiments.md "Names and
// paths"): the file as given, a path under the data folder, a shipped name; refusals list what is
// shipped. The tests run in the build tree, outside the source tree (the data folder).
#include "biped/support/data_directory.hpp"

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

using namespace biped;
namespace fs = std::filesystem;

TEST_CASE("data files: a file as given, a path under the data folder, or a shipped name") {
  const std::string rabbit = dataPath("biped/robots/rabbit.toml");
  CHECK(resolveDataFile(DataFileKind::Robot, rabbit) == rabbit);  // absolute: as given
  CHECK(resolveDataFile(DataFileKind::Robot, "biped/robots/rabbit.toml") == rabbit);
  CHECK(resolveDataFile(DataFileKind::Robot, "rabbit") == rabbit);
  CHECK(resolveDataFile(DataFileKind::Scenario, "rabbit_walk") == dataPath("experiments/scenarios/rabbit_walk.toml"));
  CHECK(resolveDataFile(DataFileKind::Sweep, "uncertainty") == dataPath("experiments/sweeps/uncertainty.toml"));
  CHECK(resolveDataFile(DataFileKind::GaitFile, "rabbit") == dataPath("gaits/periodic/rabbit.toml"));
  // A bare name is of its kind only: no scenario is called "rabbit".
  CHECK_THROWS_WITH(resolveDataFile(DataFileKind::Scenario, "rabbit"), Catch::Contains("no scenario 'rabbit'"));
  CHECK(shippedFile(DataFileKind::Robot, "rabbit") == std::optional<std::string>(rabbit));
  CHECK_FALSE(shippedFile(DataFileKind::Robot, rabbit).has_value());  // absolute paths are never shipped names
  CHECK_FALSE(shippedFile(DataFileKind::Robot, "rabbit.toml").has_value());  // a file name is not a name
}

TEST_CASE("data files: a file in the current directory comes first") {
  const fs::path dir = fs::temp_directory_path() / "biped-data-files-test";
  fs::create_directories(dir);
  const fs::path before = fs::current_path();
  fs::current_path(dir);
  { std::ofstream("rabbit") << "not a robot\n"; }  // a local file of a shipped name
  CHECK(resolveDataFile(DataFileKind::Robot, "rabbit") == "rabbit");
  fs::remove("rabbit");
  CHECK(resolveDataFile(DataFileKind::Robot, "rabbit") == dataPath("biped/robots/rabbit.toml"));
  fs::current_path(before);
  fs::remove_all(dir);
}

TEST_CASE("data files: an unknown name lists where it looked and what is shipped") {
  CHECK_THROWS_WITH(resolveDataFile(DataFileKind::Robot, "rabit"),
                    Catch::Contains("no robot 'rabit' (looked for ") && Catch::Contains(dataPath("rabit")) &&
                        Catch::EndsWith("the name of a shipped robot: nine_link, rabbit; did you mean 'rabbit'?"));
  CHECK_THROWS_WITH(resolveDataFile(DataFileKind::Scenario, "experiments/scenarios/nothere.toml"),
                    Catch::Contains("no scenario 'experiments/scenarios/nothere.toml'") && Catch::Contains("paper, rabbit_hold"));
  CHECK_THROWS_WITH(resolveDataFile(DataFileKind::Robot, ""), "an empty robot name");
}

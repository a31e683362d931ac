// Where the shipped data lives (robots, gains, scenarios, sweeps, gait files, report scripts):
// one folder laid out like the source tree (biped/robots/, controllers/gains/, experiments/...,
// gaits/periodic/), found relative to the binary that contains this code, never through a path
// fixed at build time, so an installed tree can be moved (docs/installing.md).
//
// Lookup, first hit wins:
//  1. the environment variable BIPED_DATA_DIR (an error if it does not hold biped/robots/);
//  2. <ancestor>/BIPED_DATA_SUBDIR for the binary's folder and up to three of its parents, where the
//     binary is the executable or shared module holding this code (bin/biped, a Python module under
//     lib/python3/dist-packages/, a test in the build tree) and BIPED_DATA_SUBDIR is the install
//     layout's data folder (share/biped by default). The build tree has the same layout: configuring
//     links <build>/share/biped to the source tree.
#pragma once
#include <filesystem>
#include <optional>
#include <string>

namespace biped {

// The data folder, resolved once per process (canonical path); throws std::runtime_error naming
// every place it looked and how to set BIPED_DATA_DIR when none holds the data.
const std::filesystem::path& dataDirectory();

// dataDirectory() / relative, as a string ("biped/robots/rabbit.toml" -> ".../biped/robots/rabbit.toml").
std::string dataPath(const std::string& relative);

// `path` relative to the data folder when it lies inside it, else unchanged: what configurations
// echo, so results do not depend on where the data is installed.
std::string dataRelativePath(const std::string& path);

// The kinds of data file a user names, each with its folder under the data folder.
enum class DataFileKind {
  Robot,     // biped/robots/
  Scenario,  // experiments/scenarios/
  Sweep,     // experiments/sweeps/
  GaitFile,  // gaits/periodic/
};

// A shipped file a relative path or bare name stands for: the path under the data folder
// ("biped/robots/rabbit.toml"), else the bare name of a shipped file of that kind ("rabbit":
// biped/robots/rabbit.toml); none for an absolute path or when the data folder has neither.
std::optional<std::string> shippedFile(DataFileKind kind, const std::string& name_or_path);

// The rule for every command-line option and Python argument that names a data file, from any
// directory, first hit wins: the file as given (absolute, or relative to the current directory),
// then shippedFile(). Otherwise std::invalid_argument naming the places looked at, the shipped
// names of that kind and the nearest of them ("did you mean"). A path written in a scenario file
// follows the file instead (experiments/engine/scenario.cpp: the shipped file, else relative to
// the scenario file).
std::string resolveDataFile(DataFileKind kind, const std::string& name_or_path);

}  // namespace biped

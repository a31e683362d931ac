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

// For a relative path that names a shipped file (it exists under the data folder): that file;
// else the path unchanged. Absolute paths are returned unchanged.
std::string shippedFileOr(const std::string& path);

}  // namespace biped

// `biped import FILE.urdf|FILE.xml --out robot.toml`: a planar robot from URDF or MJCF as a robot
// file (biped/model/robot_import.hpp; docs/robot-file.md, "Importing a robot").
#pragma once

#include <CLI/CLI.hpp>

namespace biped {

void addImportCommand(CLI::App& app);

}  // namespace biped

// `biped export`: the robot's nominal single-support tree as a URDF or an MJCF (MuJoCo) model
// whose joint angles are the robot file's coordinates (biped/model/robot_export.hpp).
#pragma once

#include <CLI/CLI.hpp>

namespace biped {
void addExportCommand(CLI::App& app);
}

// `biped model`: the robot's kinematics and dynamics at one state, as one JSON object, and
// optionally a drawing of the posture.
#pragma once

#include <CLI/CLI.hpp>

namespace biped {
void addModelCommand(CLI::App& app);
}

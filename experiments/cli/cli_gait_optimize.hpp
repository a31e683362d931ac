// `biped gait optimize`: designs a periodic gait for the zero dynamics (gaits/gait_optimizer.hpp)
// and writes its gait file (gaits/periodic_gait_file.hpp). Options: docs/gaits.md.
#pragma once

#include <CLI/CLI.hpp>

namespace biped {

// Adds `optimize` under the `gait` subcommand.
void addGaitOptimizeCommand(CLI::App& gait_command);

}  // namespace biped

// The `biped sweep` subcommand (run, merge, plot), see experiments/batch/sweep.hpp.
#pragma once

#include <CLI/CLI.hpp>

namespace biped {

void addSweepCommand(CLI::App& app);

}  // namespace biped

// `biped simulate` (one closed-loop run to DIR/timeseries.csv and DIR/summary.json) and
// `biped list` (every controller and gait with its parameters and defaults).
#pragma once

#include <CLI/CLI.hpp>

namespace biped {

void addSimulateCommand(CLI::App& app);
void addListCommand(CLI::App& app);

}  // namespace biped

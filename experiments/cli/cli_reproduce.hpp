// `biped reproduce --out DIR`: the command-line face of experiments/report/reproduction.hpp (the
// paper's Section 4 as DIR/report.md with figures, a results table and each run's outputs in
// DIR/<controller>/; docs/experiments.md).
#pragma once

#include <CLI/CLI.hpp>

namespace biped {

void addReproduceCommand(CLI::App& app);

}  // namespace biped

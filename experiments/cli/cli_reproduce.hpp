// `biped reproduce --out DIR`: the paper's Section 4 (IABC, CTC and the backstepping ablation on
// experiments/scenarios/paper.toml, or another scenario) as DIR/report.md with figures, a
// results table and the runs' outputs in DIR/<controller>/ (docs/experiments.md).
#pragma once

#include "experiments/cli/cli_simulate.hpp"

#include <CLI/CLI.hpp>

#include <ostream>
#include <string>
#include <vector>

namespace biped {

struct ReproduceOptions {
  ScenarioOptions scenario;  // --config, --set, --plugin, --seed, as `biped simulate`
  std::vector<std::string> controllers = {"iabc", "ctc", "backstepping"};
  std::string out;
  std::string python = "/usr/bin/python3";
  int dpi = 300;
};

// Bad options, names and parameters throw before the first run; progress lines go to `progress`.
void runReproduce(const ReproduceOptions& o, std::ostream& progress);

void addReproduceCommand(CLI::App& app);

}  // namespace biped

// The reproduction of the paper's Section 4: the scenario run once per controller through the
// session, each run's outputs in DIR/<controller>/, the figures drawn by
// experiments/report/plot_reproduction.py, the walk as stick figures and an animated page, and
// DIR/report.md (reproduction_report.hpp). `biped reproduce` is its command-line face.
#pragma once

#include "experiments/engine/session.hpp"

#include <ostream>
#include <string>
#include <vector>

namespace biped {

struct ReproductionRequest {
  // The scenario file, robot, --set overrides and seed. A `controller.K` setting goes to every
  // selected controller that has parameter K (and is an error if none has it); `controller` is
  // refused (the controllers are `controllers`).
  ScenarioRequest scenario;
  std::vector<std::string> controllers = {"iabc", "ctc", "backstepping", "ctc_matched"};
  std::string out;
  std::string python = "/usr/bin/python3";
  int dpi = 300;
  std::string command;  // the command line that reproduces it, for the report
};

// Bad options, names and parameters throw before the first run; progress lines go to `progress`.
void runReproduction(Session& session, const ReproductionRequest& request, std::ostream& progress);

}  // namespace biped

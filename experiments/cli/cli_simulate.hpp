// `biped simulate` (one closed-loop run to DIR/timeseries.csv and DIR/summary.json) and
// `biped list` (every controller and gait with its parameters and defaults), and the scenario
// options they share with the other commands that run scenarios (`biped reproduce`).
#pragma once

#include "controllers/controller_registry.hpp"
#include "biped/model/robot_description.hpp"
#include "experiments/engine/scenario.hpp"

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

namespace biped {

// --config, --set, --plugin, --seed; `controller` and `gait` are set by commands that offer them.
struct ScenarioOptions {
  std::string config;  // empty: experiments/scenarios/paper.toml
  std::string robot;  // empty: the scenario's
  std::string controller, gait;
  std::vector<std::string> sets, plugins;
  long seed = -1;  // < 0: the scenario's
};

void addScenarioOptions(CLI::App& cmd, ScenarioOptions& o);
std::string scenarioFilePath(const ScenarioOptions& o);
// The file, then robot, controller and gait, then every --set in order, then --seed.
Scenario scenarioFromOptions(const ScenarioOptions& o);
ControllerRegistry controllersWithPlugins(const RobotDescription& robot, const std::vector<std::string>& plugins);

void addSimulateCommand(CLI::App& app);
void addListCommand(CLI::App& app);
}  // namespace biped

// Builds a scenario's robot, gait and controller through the registries and runs it: the one
// path from a configuration to a result, used by `biped simulate`, the reproduction and sweeps.
#pragma once

#include "controllers/controller_registry.hpp"
#include "experiments/engine/closed_loop.hpp"
#include "experiments/engine/scenario.hpp"
#include "gaits/builtin_gaits.hpp"

#include <nlohmann/json.hpp>

namespace biped {

struct ScenarioRun {
  SimulationResult result;
  nlohmann::ordered_json configuration;  // the scenario with every parameter resolved
};

// What a run is made of, built through the registries; runScenario runs it once, a benchmark
// many times (simulateClosedLoop resets the controller).
struct PreparedScenario {
  RobotDescription robot;
  std::unique_ptr<gaits::Gait> gait;
  std::unique_ptr<Controller> controller;
  nlohmann::ordered_json configuration;  // the scenario with every parameter resolved
};

// Bad names or parameters throw (ParameterError, std::invalid_argument) before anything runs.
PreparedScenario prepareScenario(const Scenario& scenario, const ControllerRegistry& controllers,
                                 const gaits::GaitRegistry& gaits);
ScenarioRun runScenario(const Scenario& scenario, const ControllerRegistry& controllers,
                        const gaits::GaitRegistry& gaits);

// The scenario's configuration with every parameter resolved, without running it; throws like
// runScenario for bad names or parameters (sweeps check all their runs with it first).
nlohmann::ordered_json resolveScenario(const Scenario& scenario, const ControllerRegistry& controllers,
                                       const gaits::GaitRegistry& gaits);

// summary.json content: configuration, metrics, touchdowns, status.
nlohmann::ordered_json summaryJson(const ScenarioRun& run);

// One column of timeseries.csv: its name, unit and meaning, as in the sidecar
// timeseries.columns.json. The Python module (experiments/python) keys its arrays by the names.
struct TimeseriesColumn {
  std::string name, unit, description;
};
// The columns of a run's timeseries.csv, in order.
std::vector<TimeseriesColumn> timeseriesColumns(const SimulationResult& result);

// DIR/timeseries.csv and DIR/summary.json (DIR is created).
void writeRunOutputs(const ScenarioRun& run, const std::string& directory);

}  // namespace biped

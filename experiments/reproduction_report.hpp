// The text of `biped reproduce`'s report.md: results table, findings computed from the runs,
// every choice the paper leaves open (read from the resolved configurations), the figures and
// the command that reproduces it all; and the stick-figure picture of a run's walk.
#pragma once

#include "biped/robot_description.hpp"
#include "experiments/closed_loop.hpp"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace biped {

struct ReproducedRun {
  std::string controller;
  nlohmann::ordered_json summary;  // summaryJson of the run (what DIR/<controller>/summary.json holds)
  bool has_network = false;        // the controller has SRWNN observers (W_norm diagnostics)
  // Stance-toe angle q0 at the first and last sample, planned (q_d0) and actual, rad.
  double q0_planned_start = 0.0, q0_planned_end = 0.0, q0_start = 0.0, q0_end = 0.0;
  double peak_torque_time = 0.0;  // s, when the largest |tau_l| of the run occurred
};

// Extracts the report's view of one run.
ReproducedRun reproducedRun(const std::string& controller, const nlohmann::ordered_json& summary,
                            const SimulationResult& result);

struct ReportContext {
  std::string command;                 // the shell command that reproduces the report
  std::string scenario_file;           // the scenario file it read
  std::string scenario_text;           // its content
  std::vector<std::string> overrides;  // --set and --seed as given, in order
  RobotDescription robot;              // the scenario's robot (friction, disturbance)
  nlohmann::json figures;              // [{file, caption}], paths relative to the report
  std::vector<std::string> walk_pictures;  // per run, relative to the report
};

std::string reproductionReport(const std::vector<ReproducedRun>& runs, const ReportContext& context);

// Stick figures of the actual posture at `figures` instants over the run, the planned and actual
// hip and swing-toe paths, and the planned posture at the end (faint), as SVG.
void writeWalkSvg(const SimulationResult& result, const RobotDescription& robot, const std::string& title,
                  const std::string& path, int figures = 9);

}  // namespace biped

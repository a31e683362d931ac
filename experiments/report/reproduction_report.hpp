// The text of `biped reproduce`'s report.md: results table, findings computed from the runs,
// every choice the paper leaves open (read from the resolved configurations), the figures and
// the command that reproduces it all; and the stick-figure picture of a run's walk.
#pragma once

#include "biped/model/robot_description.hpp"
#include "experiments/engine/run_result.hpp"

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
  std::vector<std::string> walk_animations;  // per run as walk_pictures: the animated walks (HTML pages)
};

std::string reproductionReport(const std::vector<ReproducedRun>& runs, const ReportContext& context);

// The time between two stick figures of a walk picture over `span_s` seconds: the smallest round
// interval (10 ms .. 5 s) that gives at most `max_figures` figures before the one at the last
// sample, so that the figures of a multi-step walk stay apart.
double walkFigureInterval(double span_s, int max_figures);

// Stick figures of the actual posture in world coordinates (each at its sample's stance pivot)
// every walkFigureInterval from the first sample, and at the last; the right leg dark blue, the
// left leg orange, the stance leg thick; the planned and actual hip and swing-toe paths, and the
// planned posture at the end (faint), as SVG. The title gets the interval appended.
void writeWalkSvg(const SimulationResult& result, const RobotDescription& robot, const std::string& title,
                  const std::string& path, int max_figures = 10);

}  // namespace biped

// `biped gait`: options, CSV of the joint reference, SVG of stick figures (docs/gaits.md).

#include "experiments/cli/cli_gait.hpp"
#include "biped/support/atomic_file.hpp"
#include "experiments/cli/cli_common.hpp"

#include "experiments/cli/cli_gait_check.hpp"
#include "experiments/cli/cli_gait_optimize.hpp"

#include "biped/model/chain_geometry.hpp"
#include "biped/support/number_text.hpp"
#include "biped/support/parameters.hpp"
#include "biped/model/robot_description.hpp"
#include "experiments/report/svg_canvas.hpp"
#include "gaits/builtin_gaits.hpp"
#include "gaits/gait_table.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

namespace biped {

namespace {

struct GaitOptions {
  std::string pattern;
  int steps = 0;             // 0: the gait's default
  double step_length_m = -1;  // < 0: the gait's default
  double step_time_s = -1;
  double dt_s = 0.001;
  double figure_interval_s = 0.3;
  std::vector<std::string> assignments;
  std::string csv_path;
  std::string svg_path;
  std::string robot_path;
  double max_output_bytes = gaits::kDefaultMaxGaitTableBytes;  // 0: no limit (docs/gaits.md)
};

std::string number(double v) {
  char buffer[kDataTextBytes];
  return std::string(buffer, writeDataText(buffer, v + 0.0));  // + 0.0: no "-0" in the CSV
}

std::map<std::string, std::string> collectOverrides(const GaitOptions& o) {
  std::map<std::string, std::string> overrides;
  for (const std::string& text : o.assignments) {
    const auto [key, value] = parseAssignment(text);
    if (!overrides.emplace(key, value).second) throw ParameterError("--set " + key + " is given twice");
  }
  // The dedicated options are shorthands for --set; giving both is ambiguous.
  auto shorthand = [&](const std::string& key, const std::string& option, bool given, const std::string& value) {
    if (!given) return;
    if (overrides.count(key)) throw ParameterError(option + " and --set " + key + " both given; use one");
    overrides[key] = value;
  };
  shorthand("steps", "--steps", o.steps != 0, std::to_string(o.steps));
  shorthand("step_length", "--step-length", o.step_length_m >= 0, number(o.step_length_m));
  shorthand("step_time", "--step-time", o.step_time_s >= 0, number(o.step_time_s));
  return overrides;
}

void writeCsv(const gaits::Gait& gait, double dt_s, const std::string& path) {
  AtomicFile file(path, std::ios::out);
  std::ostream& out = file.stream();
  out << "t,step,stance";
  const int n = static_cast<int>(gait.sample(0, 0.0).q_d.size());
  for (const char* prefix : {"qd", "dqd", "ddqd"})
    for (int j = 0; j < n; ++j) out << ',' << prefix << j;
  out << ",hip_x,hip_y,swing_tip_x,swing_tip_y\n";
  const long rows = gaits::gaitTableRows(gait, dt_s);
  for (long i = 0; i < rows; ++i) {
    const double t = gaits::gaitTableTime(gait, dt_s, i);
    const int k = gait.stepAt(t);
    const double s = t - gait.stepStartTime(k);
    const gaits::GaitSample g = gait.sample(k, s);
    const gaits::CartesianSample c = gait.cartesian(k, s);
    out << number(t) << ',' << g.step << ',' << toString(g.stance);
    for (const VectorN* v : {&g.q_d, &g.qdot_d, &g.qddot_d})
      for (int j = 0; j < n; ++j) out << ',' << number((*v)[j]);
    out << ',' << number(c.hip.x()) << ',' << number(c.hip.y()) << ',' << number(c.swing_toe_tip.x()) << ','
        << number(c.swing_toe_tip.y()) << '\n';
  }
  file.commit();
}

void writeSvg(const gaits::Gait& gait, const RobotDescription& robot, double interval_s, const std::string& title,
              const std::string& path) {
  const ChainModel right = buildChainModel(robot, Stance::Right);
  const ChainModel left = buildChainModel(robot, Stance::Left);
  double x_max = 0.0;
  for (int k = 0; k <= gait.stepCount(); ++k) x_max = std::max(x_max, gait.pivot(k).x());
  // At least 2.5 m wide so the title line fits.
  SvgCanvas canvas(-0.45, std::max(x_max + 0.35, 2.05), -0.08, 2.0, 300.0);
  canvas.ground(0.0);
  // Paths of the hip and the swing toe tip, fine-grained, under the figures.
  Point2 last_hip = Point2::Zero(), last_tip = Point2::Zero();
  const double path_dt = 0.01;
  const long path_samples = std::lround(gait.duration() / path_dt);
  for (long i = 0; i <= path_samples; ++i) {
    const double t = std::min(i * path_dt, gait.duration());
    const int k = gait.stepAt(t);
    const gaits::CartesianSample c = gait.cartesian(k, t - gait.stepStartTime(k));
    if (i > 0) {
      canvas.line(last_hip, c.hip, "#888888", 1.0);
      canvas.line(last_tip, c.swing_toe_tip, k % 2 == 0 ? "#d9822b" : "#1f4e79", 1.0);
    }
    last_hip = c.hip;
    last_tip = c.swing_toe_tip;
  }
  const long figures = std::lround(gait.duration() / interval_s);
  for (long i = 0; i <= figures; ++i) {
    const double t = std::min(i * interval_s, gait.duration());
    const gaits::GaitSample g = gait.at(t);
    const ChainModel& chain = g.stance == Stance::Right ? right : left;
    const double opacity = 0.35 + 0.65 * (figures == 0 ? 1.0 : static_cast<double>(i) / figures);
    canvas.stickFigure(forwardKinematics(chain, g.q_d), gait.pivot(g.step), opacity, false, false);
  }
  for (int k = 0; k <= gait.stepCount(); ++k) canvas.circle(gait.pivot(k), 4, "#c00000");
  canvas.text({-0.4, 1.95}, title, 12);
  canvas.save(path);
}

void runGait(const GaitOptions& o) {
  const RobotDescription robot = loadRobotDescription(o.robot_path.empty() ? defaultRobotPath() : o.robot_path);
  gaits::GaitRegistry registry("gait");
  gaits::registerBuiltinGaits(registry, robot);
  const std::map<std::string, std::string> overrides = collectOverrides(o);
  const std::unique_ptr<gaits::Gait> gait = registry.create(o.pattern, overrides);
  gaits::checkGaitTableSize(*gait, o.dt_s, o.max_output_bytes, "--dt", "--max-output-bytes");
  writeCsv(*gait, o.dt_s, o.csv_path);
  if (!o.svg_path.empty()) {
    // Title: the pattern and the parameters that shape the picture, short numbers.
    const ParameterSet resolved = registry.resolve(o.pattern, overrides);
    std::string title = o.pattern + ":";
    // The keys a pattern declares among these (the hzd gait has steps, file and start only).
    for (const char* key : {"steps", "step_length", "step_time", "hip_height", "swing_clearance", "torso_pitch"}) {
      if (!resolved.asText().count(key)) continue;
      char buffer[64];
      std::snprintf(buffer, sizeof buffer, " %s=%g", key, resolved.real(key));
      title += buffer;
    }
    for (const char* key : {"file", "start"})
      if (resolved.asText().count(key)) title += std::string(" ") + key + "=" + resolved.text(key);
    writeSvg(*gait, robot, o.figure_interval_s, title, o.svg_path);
  }
}

// Built when the help is printed: the defaults are the shipped nine-link robot's (--robot changes
// only the hold gait's posture and the hzd gait's file).
std::string parameterHelp() {
  gaits::GaitRegistry registry("gait");
  gaits::registerBuiltinGaits(registry);
  std::string text = "\nPatterns (--pattern) and their parameters (--set key=value):\n";
  for (const auto& entry : registry.entries())
    text += "  " + entry.name + ": " + entry.summary + "\n" + describeParameters(entry.parameters, "    ");
  return text;
}

}  // namespace

void addGaitCommand(CLI::App& app) {
  auto options = std::make_shared<GaitOptions>();
  CLI::App* cmd = app.add_subcommand("gait", "Plan a walking pattern; write its joint reference (CSV) and stick figures (SVG)");
  cmd->add_option("--pattern", options->pattern, "walking pattern: steady, gather or hold (required without a subcommand)");
  cmd->add_option("--steps", options->steps, "number of steps (shorthand for --set steps=N)")->check(integerIn(1, 1e6));
  cmd->add_option("--step-length", options->step_length_m, "m, distance between successive pivots (--set step_length=S)")
      ->check(numberIn(0.0, 100.0));
  cmd->add_option("--step-time", options->step_time_s, "s, duration of each step (--set step_time=T)")
      ->check(numberIn(0.0, 1e4, LowerBound::Exclusive));
  cmd->add_option("--dt", options->dt_s, "s, CSV sample interval")->capture_default_str()->check(numberIn(1e-6, 1.0));
  cmd->add_option("--figure-interval", options->figure_interval_s, "s, time between stick figures in the SVG")->capture_default_str()
      ->check(numberIn(0.01, 10.0));
  cmd->add_option("--set", options->assignments, "gait parameter key=value (repeatable)");
  cmd->add_option("--out", options->csv_path, "CSV file to write (required without a subcommand)");
  cmd->add_option("--svg", options->svg_path, "SVG file of stick figures to write");
  cmd->add_option("--robot", options->robot_path, "robot file (TOML) or shipped robot name (default: nine_link)")
      ->transform(dataFile(DataFileKind::Robot));
  cmd->add_option("--max-output-bytes", options->max_output_bytes,
                  "refuse a CSV larger than this many bytes, before writing it (0: no limit)")
      ->check(numberIn(0.0, 1e15))
      ->capture_default_str();
  cmd->footer(parameterHelp);
  addGaitOptimizeCommand(*cmd);
  addGaitCheckCommand(*cmd);
  cmd->require_subcommand(0, 1);
  cmd->callback([options, cmd] {
    if (cmd->got_subcommand("optimize") || cmd->got_subcommand("check")) return;
    if (options->pattern.empty()) throw CLI::RequiredError("--pattern");
    if (options->csv_path.empty()) throw CLI::RequiredError("--out");
    try {
      runGait(*options);
    } catch (const CLI::Error&) {
      throw;
    } catch (const std::exception& e) {
      throw CLI::ValidationError("gait", e.what());
    }
  });
}

}  // namespace biped

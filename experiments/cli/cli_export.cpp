#include "experiments/cli/cli_export.hpp"

#include "biped/model/robot_export.hpp"
#include "experiments/cli/cli_common.hpp"

#include <iostream>
#include <memory>
#include <string>

namespace biped {

namespace {

struct ExportOptions {
  std::string robot = defaultRobotPath();
  std::string stance = "right";
  std::string format;
  std::string out;
};

void runExport(const ExportOptions& o) {
  // Checked here rather than by CLI11 so that the messages name the option and its valid values
  // the same way for every bad input.
  ExportFormat format;
  try {
    format = exportFormatFromString(o.format);
  } catch (const std::invalid_argument&) {
    throw CLI::ValidationError("--format", "unknown format '" + o.format + "'; valid: urdf, mjcf");
  }
  if (o.stance != "right" && o.stance != "left")
    throw CLI::ValidationError("--stance", "unknown stance '" + o.stance + "'; valid: right, left");
  const RobotDescription robot = loadRobotDescription(o.robot);
  const std::string text = exportRobot(robot, stanceFromString(o.stance), format);
  writeOutputFile(o.out, text);
  std::cout << "biped export: wrote " << o.out << " (" << (format == ExportFormat::Urdf ? "URDF" : "MJCF") << ", robot '"
            << robot.name << "', " << robot.dof() << " joints, " << o.stance << " leg in stance)\n";
}

}  // namespace

void addExportCommand(CLI::App& app) {
  auto o = std::make_shared<ExportOptions>();
  CLI::App* cmd = app.add_subcommand(
      "export", "Write the robot's nominal single-support tree as a URDF or MJCF (MuJoCo) model; its joint angles are "
                "the robot file's coordinates q (docs/robot-file.md, \"Exporting a robot\")");
  cmd->add_option("--robot", o->robot, "robot file (TOML) or shipped robot name")->transform(dataFile(DataFileKind::Robot))->capture_default_str();
  cmd->add_option("--stance", o->stance, "stance leg: right or left")->capture_default_str();
  cmd->add_option("--format", o->format, "output format: urdf or mjcf")->required();
  cmd->add_option("--out", o->out, "file to write")->required();
  cmd->callback([o] { runExport(*o); });
}

}  // namespace biped

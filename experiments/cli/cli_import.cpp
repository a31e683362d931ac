#include "experiments/cli/cli_import.hpp"

#include "biped/model/robot_import.hpp"
#include "biped/support/writable_path.hpp"
#include "experiments/cli/cli_common.hpp"

#include <iostream>
#include <memory>
#include <string>

namespace biped {

namespace {

struct ImportCommandOptions {
  std::string file, out, contact, contact_point, mirror, name;
};

// "a:b,c:d" as pairs.
std::vector<std::pair<std::string, std::string>> mirrorPairs(const std::string& text) {
  std::vector<std::pair<std::string, std::string>> pairs;
  std::size_t start = 0;
  while (start < text.size()) {
    const std::size_t end = std::min(text.find(',', start), text.size());
    const std::string pair = text.substr(start, end - start);
    const std::size_t colon = pair.find(':');
    if (colon == std::string::npos || colon == 0 || colon + 1 == pair.size())
      throw CLI::ValidationError("--mirror", "'" + pair + "' is not STANCE_LINK:SWING_LINK (pairs separated by commas)");
    pairs.emplace_back(pair.substr(0, colon), pair.substr(colon + 1));
    start = end + 1;
  }
  return pairs;
}

void runImport(const ImportCommandOptions& o) {
  if (!isForeignModelFile(o.file))
    throw CLI::ValidationError("FILE", "'" + o.file + "' is neither .urdf nor .xml (MJCF)");
  ImportOptions options{o.contact, o.contact_point, mirrorPairs(o.mirror), o.name};
  const std::string text = importRobotFile(o.file, options);
  writeOutputFile(o.out, text);
  const RobotDescription robot = parseRobotDescription(text, o.out);
  std::cout << "biped import: wrote " << o.out << " (robot '" << robot.name << "', " << robot.dof() << " joints, from "
            << o.file << "); check it with: biped model --robot " << o.out << "\n";
}

}  // namespace

void addImportCommand(CLI::App& app) {
  auto o = std::make_shared<ImportCommandOptions>();
  CLI::App* cmd = app.add_subcommand(
      "import", "Read a planar robot from URDF or MJCF (MuJoCo) and write it as a robot file; its coordinates are the "
                "file's joint coordinates (docs/robot-file.md, \"Importing a robot\")");
  cmd->add_option("FILE", o->file, "the model: FILE.urdf or FILE.xml (MJCF)")->required();
  cmd->add_option("--out", o->out, "robot file (TOML) to write")->required();
  cmd->add_option("--contact", o->contact,
                  "the stance foot's link (body), for a model with a floating base: its joints are replaced by a pin there");
  cmd->add_option("--contact-point", o->contact_point,
                  "the stance contact: a site of the model, or X,Y,Z in the --contact body's frame (default: where the "
                  "model is pinned to the world)");
  cmd->add_option("--mirror", o->mirror,
                  "the legs' mirror pairs STANCE_LINK:SWING_LINK,... (default: inferred, links of equal mass and inertia)");
  cmd->add_option("--name", o->name, "the robot's name (default: the model's); selects its gains files");
  cmd->callback([o] { runImport(*o); });
}

}  // namespace biped

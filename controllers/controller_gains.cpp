#include "controllers/controller_gains.hpp"

#include "biped/support/data_directory.hpp"
#include "biped/support/toml_reader.hpp"

#include <string>
#include <utility>
#include <vector>

namespace biped {

std::string defaultControllerGainsPath(const RobotDescription& robot) {
  return dataPath("controllers/gains/" + robot.name + ".toml");
}
std::string defaultStanceToeGainsPath(const RobotDescription& robot) {
  return dataPath("controllers/gains/" + robot.name + "_stance_toe.toml");
}

namespace {

constexpr double kMaxGain = 1e9;  // every gain finite and within +-kMaxGain

double gain(const TomlValue& v) { return v.number(-kMaxGain, kMaxGain); }

// A gain per actuated joint of the robot, keyed by joint name: { stance_knee = 100, ... }.
ActuatedVector perJoint(const TomlTable& t, const std::string& key, const RobotDescription& robot) {
  std::vector<std::string> names;
  for (int j = 1; j < robot.dof(); ++j) names.push_back(robot.joints[j].name);
  const TomlValue v = t.value(key);
  if (v.kind() != TomlValue::Kind::Table) {
    std::string list;
    for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
    v.fail("must be a table of one number per actuated joint of robot '" + robot.name + "': { " + list + " }");
  }
  const TomlTable keyed = v.table();
  keyed.allowOnly(names);
  ActuatedVector gains(robot.dof() - 1);
  for (int j = 1; j < robot.dof(); ++j) {
    if (!keyed.has(names[j - 1])) keyed.failAt(names[j - 1], "missing; every actuated joint needs a gain");
    gains[j - 1] = gain(keyed.value(names[j - 1]));
  }
  return gains;
}

void checkRobot(const TomlTable& root, const RobotDescription& robot) {
  if (!root.has("robot"))
    root.failAt("robot", "missing: the name of the robot these gains are for (robot = \"" + robot.name + "\")");
  const std::string name = root.string("robot");
  if (name != robot.name)
    root.failAt("robot", "these gains are for robot '" + name + "', not for '" + robot.name + "' (" + robot.source + ")");
}

TomlTable gainsFile(const std::string& path) {
  const std::optional<TomlTable> root = readTomlFile(path);
  if (!root)
    throw TomlInputError(path + ": cannot open gains file; each robot needs controllers/gains/<robot>.toml and "
                                "<robot>_stance_toe.toml (docs/robot-file.md, \"Adding a robot\")");
  return *root;
}

void readGains(const TomlTable& root, const RobotDescription& robot, ControllerGainDefaults& g) {
  root.allowOnly({"robot", "ctc", "iabc", "srwnn_init"});
  checkRobot(root, robot);

  const TomlTable ctc = root.table("ctc");
  ctc.allowOnly({"Kp", "Kd"});
  g.Kp = perJoint(ctc, "Kp", robot);
  g.Kd = perJoint(ctc, "Kd", robot);

  const TomlTable iabc = root.table("iabc");
  iabc.allowOnly({"K1", "K2", "lambda", "sigma"});
  g.K1 = perJoint(iabc, "K1", robot);
  g.K2 = perJoint(iabc, "K2", robot);
  g.lambda = perJoint(iabc, "lambda", robot);
  g.sigma = gain(iabc.value("sigma"));

  const TomlTable init = root.table("srwnn_init");
  init.allowOnly({"weight_range", "d_max", "theta"});
  const std::vector<double> range = init.numbers("weight_range", 2, -kMaxGain, kMaxGain);
  if (!(range[0] <= range[1])) init.failAt("weight_range", "must be [min, max] with min <= max");
  g.initialization.weight_min = range[0];
  g.initialization.weight_max = range[1];
  g.initialization.d_max = init.number("d_max", 0.0, kMaxGain, LowerBound::Exclusive);
  g.initialization.theta = gain(init.value("theta"));
}

void readStanceToeGains(const TomlTable& root, const RobotDescription& robot, ControllerGainDefaults& g) {
  root.allowOnly({"robot", "ctc", "iabc"});
  checkRobot(root, robot);
  for (const auto& [name, gains] : {std::pair<std::string, StanceToeGains*>{"ctc", &g.toe_ctc}, {"iabc", &g.toe_iabc}}) {
    const TomlTable t = root.table(name);
    t.allowOnly({"kp", "kd"});
    gains->kp = t.number("kp", 0.0, kMaxGain);
    gains->kd = t.number("kd", 0.0, kMaxGain);
  }
}

}  // namespace

ControllerGainDefaults loadControllerGains(const RobotDescription& robot, const std::string& path,
                                           const std::string& stance_toe_path) {
  return withTomlErrorsAs<GainsFileError>([&] {
    ControllerGainDefaults g;
    readGains(gainsFile(path), robot, g);
    readStanceToeGains(gainsFile(stance_toe_path), robot, g);
    return g;
  });
}

}  // namespace biped

#include "controllers/controller_gains.hpp"

#include "biped/support/data_directory.hpp"
#include "biped/support/numeric_check.hpp"
#include "biped/support/text_file.hpp"
#include "biped/support/toml_keys.hpp"

#include <toml++/toml.h>

#include <filesystem>
#include <set>

namespace biped {

std::string defaultControllerGainsPath(const RobotDescription& robot) {
  return dataPath("controllers/gains/" + robot.name + ".toml");
}
std::string defaultStanceToeGainsPath(const RobotDescription& robot) {
  return dataPath("controllers/gains/" + robot.name + "_stance_toe.toml");
}

namespace {

class GainsReader {
 public:
  GainsReader(const toml::table& root, std::string source) : root_(root), source_(std::move(source)) {}

  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw GainsFileError(source_ + ": key '" + key + "': " + what);
  }

  void onlyKeys(const toml::table& t, const std::string& prefix, const std::set<std::string>& allowed) const {
    if (const auto unknown = findUnknownKey(t, allowed)) fail(prefix + unknown->key, unknown->message);
  }

  // Every gain finite and within +-kMaxGain (biped/support/numeric_check.hpp).
  double checked(double v, const std::string& key) const {
    try {
      return requireFinite(v, source_, "key '" + key + "'", -kMaxGain, kMaxGain);
    } catch (const NumericInputError& e) {
      throw GainsFileError(e.what());
    }
  }
  static constexpr double kMaxGain = 1e9;

  const toml::table& table(const std::string& name) const {
    const toml::node* n = root_.get(name);
    if (!n) fail(name, "missing table");
    if (!n->is_table()) fail(name, "must be a table");
    return *n->as_table();
  }

  double number(const toml::table& t, const std::string& prefix, const std::string& key) const {
    const toml::node* n = t.get(key);
    if (!n) fail(prefix + key, "missing");
    if (!n->is_number()) fail(prefix + key, "must be a number");
    return checked(n->value<double>().value(), prefix + key);
  }

  // A gain per actuated joint of the robot, keyed by joint name: { stance_knee = 100, ... }.
  ActuatedVector perJoint(const toml::table& t, const std::string& prefix, const std::string& key,
                          const RobotDescription& robot) const {
    const toml::node* n = t.get(key);
    if (!n) fail(prefix + key, "missing");
    const toml::table* keyed = n->as_table();
    std::string names;
    for (int j = 1; j < robot.dof(); ++j) names += (j > 1 ? ", " : "") + robot.joints[j].name;
    if (!keyed)
      fail(prefix + key, "must be a table of one number per actuated joint of robot '" + robot.name + "': { " + names +
                             " }");
    for (const auto& [k, v] : *keyed) {
      const int j = robot.jointIndex(std::string(k.str()));
      if (j < 1)
        fail(prefix + key + "." + std::string(k.str()),
             "not an actuated joint of robot '" + robot.name + "' (" + robot.source + "); valid: " + names);
    }
    ActuatedVector v(robot.dof() - 1);
    for (int j = 1; j < robot.dof(); ++j) {
      const toml::node* g = keyed->get(robot.joints[j].name);
      if (!g) fail(prefix + key + "." + robot.joints[j].name, "missing; every actuated joint needs a gain: " + names);
      if (!g->is_number()) fail(prefix + key + "." + robot.joints[j].name, "must be a number");
      v[j - 1] = checked(g->value<double>().value(), prefix + key + "." + robot.joints[j].name);
    }
    return v;
  }

  void forRobot(const RobotDescription& robot) const {
    const toml::node* n = root_.get("robot");
    const auto name = n ? n->value<std::string>() : std::nullopt;
    if (!name) fail("robot", "missing: the name of the robot these gains are for (robot = \"" + robot.name + "\")");
    if (*name != robot.name)
      fail("robot", "these gains are for robot '" + *name + "', not for '" + robot.name + "' (" + robot.source + ")");
  }

  Eigen::VectorXd list(const toml::table& t, const std::string& prefix, const std::string& key, int size) const {
    const toml::node* n = t.get(key);
    if (!n) fail(prefix + key, "missing");
    const toml::array* a = n->as_array();
    if (!a || static_cast<int>(a->size()) != size)
      fail(prefix + key, "must be a list of " + std::to_string(size) + " numbers");
    Eigen::VectorXd v(size);
    for (int i = 0; i < size; ++i) {
      if (!(*a)[i].is_number()) fail(prefix + key, "entry " + std::to_string(i + 1) + " is not a number");
      v[i] = checked((*a)[i].value<double>().value(), prefix + key + "[" + std::to_string(i) + "]");
    }
    return v;
  }

 private:
  const toml::table& root_;
  std::string source_;
};

toml::table parseGainsFile(const std::string& path) {
  if (!std::filesystem::is_regular_file(path))
    throw GainsFileError(path + ": cannot open gains file; each robot needs controllers/gains/<robot>.toml and "
                                "<robot>_stance_toe.toml (docs/robot-file.md, \"Adding a robot\")");
  try {
    const std::optional<std::string> text = readConfigurationFile(path);
    if (!text) throw GainsFileError(path + ": cannot open gains file");
    return toml::parse(*text, path);
  } catch (const TextFileError& e) {
    throw GainsFileError(e.what());
  } catch (const toml::parse_error& e) {
    throw GainsFileError(path + ": " + std::string(e.description()));
  }
}

}  // namespace

ControllerGainDefaults loadControllerGains(const RobotDescription& robot, const std::string& path,
                                           const std::string& stance_toe_path) {
  const toml::table root = parseGainsFile(path);
  const GainsReader r(root, path);
  r.onlyKeys(root, "", {"robot", "ctc", "iabc", "srwnn_init"});
  r.forRobot(robot);
  ControllerGainDefaults g;

  const toml::table& ctc = r.table("ctc");
  r.onlyKeys(ctc, "ctc.", {"Kp", "Kd"});
  g.Kp = r.perJoint(ctc, "ctc.", "Kp", robot);
  g.Kd = r.perJoint(ctc, "ctc.", "Kd", robot);

  const toml::table& iabc = r.table("iabc");
  r.onlyKeys(iabc, "iabc.", {"K1", "K2", "lambda", "sigma"});
  g.K1 = r.perJoint(iabc, "iabc.", "K1", robot);
  g.K2 = r.perJoint(iabc, "iabc.", "K2", robot);
  g.lambda = r.perJoint(iabc, "iabc.", "lambda", robot);
  g.sigma = r.number(iabc, "iabc.", "sigma");

  const toml::table& init = r.table("srwnn_init");
  r.onlyKeys(init, "srwnn_init.", {"weight_range", "d_max", "theta"});
  const Eigen::VectorXd range = r.list(init, "srwnn_init.", "weight_range", 2);
  g.initialization.weight_min = range[0];
  g.initialization.weight_max = range[1];
  if (!(range[0] <= range[1])) r.fail("srwnn_init.weight_range", "must be [min, max] with min <= max");
  g.initialization.d_max = r.number(init, "srwnn_init.", "d_max");
  if (!(g.initialization.d_max > 0.0)) r.fail("srwnn_init.d_max", "must be > 0");
  g.initialization.theta = r.number(init, "srwnn_init.", "theta");

  const toml::table toe_root = parseGainsFile(stance_toe_path);
  const GainsReader toe(toe_root, stance_toe_path);
  toe.onlyKeys(toe_root, "", {"robot", "ctc", "iabc"});
  toe.forRobot(robot);
  for (const auto& [name, gains] : {std::pair<std::string, StanceToeGains*>{"ctc", &g.toe_ctc}, {"iabc", &g.toe_iabc}}) {
    const toml::table& t = toe.table(name);
    toe.onlyKeys(t, name + ".", {"kp", "kd"});
    gains->kp = toe.number(t, name + ".", "kp");
    gains->kd = toe.number(t, name + ".", "kd");
    if (!(gains->kp >= 0.0)) toe.fail(name + ".kp", "must be >= 0");
    if (!(gains->kd >= 0.0)) toe.fail(name + ".kd", "must be >= 0");
  }
  return g;
}

}  // namespace biped

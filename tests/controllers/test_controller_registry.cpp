// Controllers by name: the built-ins exist, unknown names and bad parameters are refused with
// the valid choices, and the defaults are the robot's gains files' (for the nine-link robot the
// paper's Section 4 values, for RABBIT the project's). A gains file is per robot, its per-joint
// gains keyed by joint name; a defective one is refused naming the file and the key.
#include "controller_test_support.hpp"
#include "controllers/controller_registry.hpp"
#include "biped/support/text_file.hpp"

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include <unistd.h>

using namespace biped;

namespace {

std::string readFile(const std::string& path) { return readTextFile(path).value_or(""); }

const RobotDescription& nineLink() { return test::nineLinkRobot(); }
const RobotDescription& rabbit() { return test::rabbitRobot(); }

// A copy of a shipped gains file with one substitution, in a fresh temporary directory.
std::string editedGainsFile(const std::string& pattern, const std::string& replacement,
                            const std::string& source = defaultControllerGainsPath(nineLink())) {
  const std::string text = readFile(source);
  REQUIRE_FALSE(text.empty());
  const std::string edited = std::regex_replace(text, std::regex(pattern), replacement);
  REQUIRE(edited != text);
  const auto dir = std::filesystem::temp_directory_path() / ("biped_gains_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "gains.toml").string();
  std::ofstream(path) << edited;
  return path;
}

void removeEdited(const std::string& path) { std::filesystem::remove_all(std::filesystem::path(path).parent_path()); }

std::string defaultOf(const ControllerRegistry& registry, const std::string& controller, const std::string& key) {
  return registry.resolve(controller, {}).asText().at(key);
}

const ParameterSpec& specOf(const ControllerRegistry& registry, const std::string& controller, const std::string& key) {
  for (const ParameterSpec& spec : registry.find(controller).parameters)
    if (spec.name == key) return spec;
  FAIL("controller '" << controller << "' has no parameter '" << key << "'");
  throw std::logic_error("unreachable");
}

}  // namespace

TEST_CASE("The built-in controllers are registered, an unknown name lists the valid ones") {
  for (const RobotDescription* robot : test::shippedRobots()) {
    INFO(robot->name);
    const ControllerRegistry registry = test::builtinRegistry(*robot);
    CHECK(registry.contains("ctc"));
    CHECK(registry.contains("iabc"));
    CHECK(registry.contains("backstepping"));
    CHECK_THROWS_WITH(registry.create("iabcc", {}),
                      Catch::Contains("unknown controller 'iabcc'") && Catch::Contains("valid: ctc, iabc, backstepping, ctc_matched"));
    for (const auto& e : registry.entries()) {
      CHECK_FALSE(e.summary.empty());
      for (const auto& p : e.parameters) CHECK_FALSE(p.doc.empty());
    }
  }
}

TEST_CASE("The gains files are per robot: controllers/gains/<robot>.toml and <robot>_stance_toe.toml") {
  const std::string dir = std::string(BIPED_SOURCE_DIR) + "/controllers/gains/";
  CHECK(defaultControllerGainsPath(nineLink()) == dir + "nine_link.toml");
  CHECK(defaultStanceToeGainsPath(nineLink()) == dir + "nine_link_stance_toe.toml");
  CHECK(defaultControllerGainsPath(rabbit()) == dir + "rabbit.toml");
  CHECK(defaultStanceToeGainsPath(rabbit()) == dir + "rabbit_stance_toe.toml");
  // The overload without a robot is the nine-link robot's, with its files.
  ControllerRegistry implicit("controller");
  registerBuiltinControllers(implicit);
  const ControllerRegistry explicit_robot = test::builtinRegistry(nineLink());
  for (const auto& e : explicit_robot.entries())
    CHECK(implicit.resolve(e.name, {}).asText() == explicit_robot.resolve(e.name, {}).asText());
}

TEST_CASE("Defaults are the paper's gains (Section 4)") {
  const ControllerRegistry registry = test::builtinRegistry(nineLink());
  CHECK(defaultOf(registry, "ctc", "Kp") == "10000,10000,10000,10000,10000,10000,10000,10000");
  CHECK(defaultOf(registry, "ctc", "Kd") == "500,500,500,500,500,500,500,500");
  for (const std::string name : {"iabc", "backstepping"}) {
    CHECK(defaultOf(registry, name, "K1") == "700,300,300,500,900,900,900,900");
    CHECK(defaultOf(registry, name, "K2") == "200,100,100,100,100,100,200,200");
  }
  CHECK(defaultOf(registry, "iabc", "lambda") == "0.01,0.01,0.01,0.01,0.01,0.01,0.01,0.01");
  CHECK(defaultOf(registry, "iabc", "sigma") == "0.001");
  CHECK(defaultOf(registry, "iabc", "init_weight_range") == "-1,1");
  CHECK(defaultOf(registry, "iabc", "init_d_max") == "1");
  CHECK(defaultOf(registry, "iabc", "init_theta") == "0");
  CHECK(defaultOf(registry, "iabc", "derivative") == "truncated");
  CHECK(defaultOf(registry, "iabc", "robust_modification") == "sigma");
  // The lists are in joint order, and their documentation says which entry is which joint.
  CHECK(specOf(registry, "ctc", "Kp").list_size == 8);
  CHECK_THAT(specOf(registry, "iabc", "K1").doc,
             Catch::Contains("joints q1..q8 (stance_ball, stance_ankle, stance_knee, stance_hip, swing_hip, swing_knee, "
                             "swing_ankle, swing_ball)"));
}

TEST_CASE("RABBIT's controllers have 4-entry gain lists with rabbit.toml's defaults") {
  const ControllerRegistry registry = test::builtinRegistry(rabbit());
  REQUIRE(rabbit().dof() == 5);
  for (const auto& [controller, key] : std::vector<std::pair<std::string, std::string>>{
           {"ctc", "Kp"}, {"ctc", "Kd"}, {"iabc", "K1"}, {"iabc", "K2"}, {"iabc", "lambda"}, {"backstepping", "K1"},
           {"backstepping", "K2"}}) {
    INFO(controller << "." << key);
    CHECK(specOf(registry, controller, key).list_size == (key == "lambda" ? -1 : 4));  // lambda: also one value
    CHECK(registry.resolve(controller, {}).realList(key).size() == 4u);
    CHECK_THAT(specOf(registry, controller, key).doc,
               Catch::Contains("joints q1..q4 (stance_knee, stance_hip, swing_hip, swing_knee)"));
  }
  CHECK(defaultOf(registry, "ctc", "Kp") == "10000,10000,10000,10000");
  CHECK(defaultOf(registry, "ctc", "Kd") == "200,200,200,200");
  for (const std::string name : {"iabc", "backstepping"}) {
    CHECK(defaultOf(registry, name, "K1") == "100,100,100,100");
    CHECK(defaultOf(registry, name, "K2") == "100,100,100,100");
  }
  CHECK(defaultOf(registry, "iabc", "lambda") == "0.01,0.01,0.01,0.01");
  CHECK(defaultOf(registry, "iabc", "sigma") == "0.001");
  CHECK(defaultOf(registry, "iabc", "init_weight_range") == "-1,1");
  CHECK(defaultOf(registry, "iabc", "init_d_max") == "1");
  CHECK(defaultOf(registry, "iabc", "init_theta") == "0");
  // rabbit_stance_toe.toml.
  CHECK(defaultOf(registry, "ctc", "toe_kp") == "10000");
  CHECK(defaultOf(registry, "ctc", "toe_kd") == "200");
  for (const std::string name : {"iabc", "backstepping"}) {
    CHECK(defaultOf(registry, name, "toe_kp") == "10001");
    CHECK(defaultOf(registry, name, "toe_kd") == "200");
  }
  // A list of the nine-link robot's length is refused for RABBIT.
  CHECK_THROWS_WITH(registry.create("ctc", {{"Kp", "1,2,3,4,5,6,7,8"}}),
                    Catch::Contains("'Kp'") && Catch::Contains("list of 4"));
  CHECK(registry.create("ctc", {{"Kp", "1,2,3,4"}}) != nullptr);
}

TEST_CASE("The actuated-toe gains toe_kp, toe_kd come from <robot>_stance_toe.toml, per law") {
  const ControllerRegistry registry = test::builtinRegistry(nineLink());
  CHECK(defaultOf(registry, "ctc", "toe_kp") == "10000");
  CHECK(defaultOf(registry, "ctc", "toe_kd") == "500");
  for (const std::string name : {"iabc", "backstepping"}) {
    CHECK(defaultOf(registry, name, "toe_kp") == "140001");
    CHECK(defaultOf(registry, name, "toe_kd") == "900");
  }
  const std::string path = editedGainsFile("kp = 10000 ", "kp = 123 ", defaultStanceToeGainsPath(nineLink()));
  ControllerRegistry edited("controller");
  registerBuiltinControllers(edited, nineLink(), "", path);  // empty: the robot's own gains file
  CHECK(defaultOf(edited, "ctc", "toe_kp") == "123");
  CHECK(defaultOf(edited, "ctc", "Kp") == "10000,10000,10000,10000,10000,10000,10000,10000");
  removeEdited(path);
  CHECK_THROWS_WITH(registry.create("ctc", {{"toe_kp", "-1"}}), Catch::Contains("'toe_kp'"));
}

TEST_CASE("A defective stance-toe gains file is refused, naming the file and the key") {
  const auto refused = [](const std::string& pattern, const std::string& replacement, const std::string& why) {
    const std::string path = editedGainsFile(pattern, replacement, defaultStanceToeGainsPath(nineLink()));
    ControllerRegistry registry("controller");
    INFO(why);
    CHECK_THROWS_AS(registerBuiltinControllers(registry, nineLink(), "", path), GainsFileError);
    CHECK_THROWS_WITH(registerBuiltinControllers(registry, nineLink(), "", path),
                      Catch::Contains(path) && Catch::Contains(why));
    CHECK(registry.entries().empty());
    removeEdited(path);
  };
  refused("kd = 900 ", "kd = -900 ", ":21: iabc.kd = -900 is out of range; valid: [0, 1e+09]");
  refused("kd = 500 ", "kdd = 500 ", ":15: ctc.kdd: unknown key; valid keys here: kp, kd; did you mean 'kd'?");
  refused("kp = 140001 ", "kp = \"stiff\" ", ":20: iabc.kp: must be a number, not a string");
  refused("\\[iabc\\]", "[iabcc]", ":19: iabcc: unknown key");
  refused("robot = \"nine_link\"", "robot = \"rabbit\"", ": robot: these gains are for robot 'rabbit', not for 'nine_link'");
  refused("robot = \"nine_link\"\n", "", ":1: robot: missing");
  // RABBIT's own stance-toe file, for the nine-link robot.
  ControllerRegistry registry("controller");
  CHECK_THROWS_WITH(registerBuiltinControllers(registry, nineLink(), "", defaultStanceToeGainsPath(rabbit())),
                    Catch::Contains(defaultStanceToeGainsPath(rabbit()) + ":4: robot: ") &&
                        Catch::Contains("for robot 'rabbit', not for 'nine_link'"));
  CHECK(registry.entries().empty());
}

TEST_CASE("Defaults come from the gains file, not from the code") {
  const std::string path = editedGainsFile("sigma = 0\\.001", "sigma = 0.25");
  ControllerRegistry registry("controller");
  registerBuiltinControllers(registry, nineLink(), path);
  CHECK(defaultOf(registry, "iabc", "sigma") == "0.25");
  removeEdited(path);
  // A per-joint gain is read by its joint's name, wherever it stands in the table.
  const std::string moved = editedGainsFile("K1 = \\{ stance_ball = 700, stance_ankle = 300,",
                                            "K1 = { stance_ankle = 333, stance_ball = 777,");
  ControllerRegistry reordered("controller");
  registerBuiltinControllers(reordered, nineLink(), moved);
  CHECK(defaultOf(reordered, "iabc", "K1") == "777,333,300,500,900,900,900,900");
  removeEdited(moved);
  // RABBIT's file, edited, for RABBIT.
  const std::string rabbit_path =
      editedGainsFile("swing_knee = 200 \\}", "swing_knee = 250 }", defaultControllerGainsPath(rabbit()));
  ControllerRegistry rabbit_registry("controller");
  registerBuiltinControllers(rabbit_registry, rabbit(), rabbit_path);
  CHECK(defaultOf(rabbit_registry, "ctc", "Kd") == "200,200,200,250");
  removeEdited(rabbit_path);
}

TEST_CASE("A defective gains file is refused, naming the file and the key") {
  const auto refused = [](const std::string& pattern, const std::string& replacement, const std::string& why,
                          const RobotDescription& robot = nineLink()) {
    const std::string path = editedGainsFile(pattern, replacement, defaultControllerGainsPath(robot));
    ControllerRegistry registry("controller");
    INFO(why);
    CHECK_THROWS_AS(registerBuiltinControllers(registry, robot, path), GainsFileError);
    CHECK_THROWS_WITH(registerBuiltinControllers(registry, robot, path), Catch::Contains(path) && Catch::Contains(why));
    CHECK(registry.entries().empty());
    removeEdited(path);
  };
  // A joint missing from a per-joint table: the key names the table and the joint.
  refused("stance_ankle = 500, ", "", ":12: ctc.Kd.stance_ankle: missing; every actuated joint needs a gain");
  refused(", swing_knee = 200 \\}", " }", ": ctc.Kd.swing_knee: missing", rabbit());
  // A joint name the robot does not have, or its unactuated contact joint: the valid names listed.
  refused("stance_hip = 10000,", "stance_hipp = 10000,",
          ":11: ctc.Kp.stance_hipp: unknown key; valid keys here: stance_ball, stance_ankle, stance_knee, stance_hip, "
          "swing_hip, swing_knee, swing_ankle, swing_ball; did you mean 'stance_hip'?");
  refused("lambda = \\{ ", "lambda = { contact = 0.01, ", ": iabc.lambda.contact: unknown key; valid keys here: stance_ball,");
  // The nine-link robot's joint names in RABBIT's file.
  refused("Kp = \\{ stance_knee", "Kp = { stance_ankle = 10000, stance_knee",
          ": ctc.Kp.stance_ankle: unknown key; valid keys here: stance_knee, stance_hip, swing_hip, swing_knee", rabbit());
  // The old format, a list in joint order, is no longer a gains file.
  refused("Kd = \\{[^}]*\\}", "Kd = [500, 500, 500, 500, 500, 500, 500, 500]",
          ": ctc.Kd: must be a table of one number per actuated joint of robot 'nine_link': { stance_ball, ");
  refused("stance_knee = 300,", "stance_knee = \"soft\",", ": iabc.K1.stance_knee: must be a number, not a string");
  // A file for another robot, or for no robot.
  refused("robot = \"nine_link\"", "robot = \"rabbit\"",
          ": robot: these gains are for robot 'rabbit', not for 'nine_link' (" + nineLink().source + ")");
  refused("robot = \"rabbit\"", "robot = \"nine_link\"", "these gains are for robot 'nine_link', not for 'rabbit'", rabbit());
  refused("robot = \"nine_link\"\n", "", ":1: robot: missing");
  // The other checks of the format.
  refused("sigma = 0\\.001", "sigma = 0.001\nsigmaa = 1",
          ": iabc.sigmaa: unknown key; valid keys here: K1, K2, lambda, sigma; did you mean 'sigma'?");
  refused("K2 = \\{ stance_ball = 200", "K2 = { stance_ball = -200", "parameter 'K2'");
  refused("theta = 0\\.0", "", ": srwnn_init.theta: missing");
  refused("d_max = [^\n]*", "d_max = 0", ": srwnn_init.d_max = 0 is out of range; valid: (0, 1e+09]");
  refused("weight_range = [^\n]*", "weight_range = 0.5",
          ": srwnn_init.weight_range: must be a list of 2 numbers, not a floating-point number");

  // Another robot's file (RABBIT's gains for the nine-link robot, and the other way round).
  for (const auto& [robot, other] : {std::pair{&nineLink(), &rabbit()}, std::pair{&rabbit(), &nineLink()}}) {
    ControllerRegistry registry("controller");
    const std::string path = defaultControllerGainsPath(*other);
    CHECK_THROWS_WITH(registerBuiltinControllers(registry, *robot, path),
                      Catch::Contains(path + ":") && Catch::Contains(": robot: ") &&
                          Catch::Contains("for robot '" + other->name + "', not for '" + robot->name + "'"));
    CHECK(registry.entries().empty());
  }

  // A missing file, given or the robot's default.
  ControllerRegistry registry("controller");
  CHECK_THROWS_AS(registerBuiltinControllers(registry, nineLink(), "/nonexistent/gains.toml"), GainsFileError);
  CHECK_THROWS_WITH(registerBuiltinControllers(registry, nineLink(), "/nonexistent/gains.toml"),
                    Catch::Contains("/nonexistent/gains.toml") && Catch::Contains("cannot open gains file"));
  CHECK_THROWS_WITH(registerBuiltinControllers(registry, nineLink(), "", "/nonexistent/stance_toe.toml"),
                    Catch::Contains("/nonexistent/stance_toe.toml") && Catch::Contains("cannot open gains file"));
  CHECK(registry.entries().empty());

  // A robot without either default file (a new or imported one): the built-ins are listed as
  // unavailable, and making one names the files it needs.
  RobotDescription unknown = rabbit();
  unknown.name = "no_such_robot";
  registerBuiltinControllers(registry, unknown);
  REQUIRE(registry.entries().size() == 4);
  for (const auto& e : registry.entries()) {
    INFO(e.name);
    CHECK(e.summary == "unavailable: robot 'no_such_robot' has no gains files");
    CHECK_THROWS_AS(registry.create(e.name, {}), GainsFileError);
    CHECK_THROWS_WITH(registry.create(e.name, {}), Catch::Contains("controller '" + e.name + "' needs the gains files") &&
                                                       Catch::Contains("controllers/gains/no_such_robot.toml") &&
                                                       Catch::Contains("no_such_robot_stance_toe.toml"));
  }
}

TEST_CASE("A bad parameter says which and why") {
  const ControllerRegistry registry = test::builtinRegistry(nineLink());
  CHECK_THROWS_WITH(registry.create("ctc", {{"Kp", "1,2,3"}}),
                    Catch::Contains("controller 'ctc'") && Catch::Contains("'Kp'") && Catch::Contains("list of 8"));
  CHECK_THROWS_WITH(registry.create("iabc", {{"K1", "700,300,300,-500,900,900,900,900"}}),
                    Catch::Contains("'K1'") && Catch::Contains("-500 is out of range") && Catch::Contains(">= 0"));
  CHECK_THROWS_WITH(registry.create("iabc", {{"gamma", "1"}}),
                    Catch::Contains("unknown parameter 'gamma'") && Catch::Contains("valid: K1, K2, lambda"));
  CHECK_THROWS_WITH(registry.create("backstepping", {{"lambda", "0.01,0.01,0.01,0.01,0.01,0.01,0.01,0.01"}}),
                    Catch::Contains("unknown parameter 'lambda'") && Catch::Contains("valid: K1, K2"));
  CHECK_THROWS_WITH(registry.create("iabc", {{"derivative", "exact"}}),
                    Catch::Contains("'derivative'") && Catch::Contains("valid: truncated, recursive"));
  CHECK_THROWS_WITH(registry.create("iabc", {{"robust_modification", "leakage"}}),
                    Catch::Contains("valid: sigma, e-modification, projection"));
  CHECK_THROWS_WITH(registry.create("iabc", {{"d_floor", "0"}}), Catch::Contains("'d_floor'") && Catch::Contains("must be > 0"));
  CHECK_THROWS_WITH(registry.create("iabc", {{"d_floor", "-1"}}), Catch::Contains("'d_floor'") && Catch::Contains("out of range"));
  CHECK_THROWS_WITH(registry.create("iabc", {{"sigma", "-0.001"}}), Catch::Contains("'sigma'") && Catch::Contains("out of range"));
  CHECK_THROWS_WITH(registry.create("iabc", {{"seed", "1.5"}}), Catch::Contains("'seed'") && Catch::Contains("whole number"));
  CHECK_THROWS_WITH(registry.create("iabc", {{"init_weight_range", "1,-1"}}),
                    Catch::Contains("'init_weight_range'") && Catch::Contains("min <= max"));
}

TEST_CASE("Each law declares what it reports besides the torque, further diagnostics are named") {
  for (const RobotDescription* robot : test::shippedRobots()) {
    INFO(robot->name);
    const ControllerRegistry registry = test::builtinRegistry(*robot);
    for (const std::string name : {"ctc", "ctc_matched"}) {
      const auto c = registry.create(name, {});
      CHECK(c->diagnosticNames() == std::vector<std::string>{"U0"});
      CHECK(c->outputs().toe_moment);
      CHECK_FALSE(c->outputs().uncertainty_estimate);
      CHECK_FALSE(c->outputs().weight_norms);
    }
    const auto iabc = registry.create("iabc", {});
    CHECK(iabc->diagnosticNames() == std::vector<std::string>{"U0"});
    CHECK((iabc->outputs().toe_moment && iabc->outputs().uncertainty_estimate && iabc->outputs().weight_norms));
    // The ablation's estimate is its law's Gamma_hat = 0; it has no networks.
    const auto ablation = registry.create("backstepping", {});
    CHECK((ablation->outputs().toe_moment && ablation->outputs().uncertainty_estimate));
    CHECK_FALSE(ablation->outputs().weight_norms);
  }
}

TEST_CASE("The observer study's options: named iabc parameters, the paper's behaviour by default, bad values refused") {
  for (const RobotDescription* robot : test::shippedRobots()) {
    INFO(robot->name);
    const ControllerRegistry registry = test::builtinRegistry(*robot);
    CHECK(defaultOf(registry, "iabc", "adaptation_normalization") == "none");
    CHECK(defaultOf(registry, "iabc", "input_scaling") == "none");
    CHECK(defaultOf(registry, "iabc", "output_scale") == "1");
    CHECK(specOf(registry, "iabc", "adaptation_normalization").choices == std::vector<std::string>{"none", "normalized"});
    CHECK(specOf(registry, "iabc", "input_scaling").choices == std::vector<std::string>{"none", "joint_range"});
    for (const ParameterSpec& spec : registry.find("backstepping").parameters) {
      CHECK(spec.name != "adaptation_normalization");
      CHECK(spec.name != "input_scaling");
      CHECK(spec.name != "output_scale");
    }
    const int actuated = robot->dof() - 1;
    std::string per_joint;
    for (int l = 1; l <= actuated; ++l) per_joint += (l > 1 ? "," : "") + std::to_string(l);
    CHECK_NOTHROW(registry.create("iabc", {{"output_scale", per_joint}}));
    CHECK_NOTHROW(registry.create("iabc", {{"output_scale", "0.5"}}));
    CHECK_THROWS_WITH(registry.create("iabc", {{"output_scale", "1,2"}}),
                      Catch::Contains("'output_scale'") && Catch::Contains("has 2 entries") &&
                          Catch::Contains("one factor or " + std::to_string(actuated)));
    CHECK_THROWS_WITH(registry.create("iabc", {{"output_scale", "0"}}),
                      Catch::Contains("'output_scale'") && Catch::Contains("must be > 0"));
    CHECK_THROWS_WITH(registry.create("iabc", {{"output_scale", "-1"}}),
                      Catch::Contains("'output_scale'") && Catch::Contains("out of range"));
    CHECK_THROWS_WITH(registry.create("iabc", {{"adaptation_normalization", "unit"}}),
                      Catch::Contains("'adaptation_normalization'") && Catch::Contains("valid: none, normalized"));
    CHECK_THROWS_WITH(registry.create("iabc", {{"input_scaling", "range"}}),
                      Catch::Contains("'input_scaling'") && Catch::Contains("valid: none, joint_range"));
    // lambda: one value for every network (the study's sweep axes), or one per actuated joint.
    CHECK_NOTHROW(registry.create("iabc", {{"lambda", "1000"}}));
    CHECK_THROWS_WITH(registry.create("iabc", {{"lambda", "1,2"}}),
                      Catch::Contains("'lambda'") && Catch::Contains("has 2 entries") &&
                          Catch::Contains("list of " + std::to_string(actuated)));
  }
}

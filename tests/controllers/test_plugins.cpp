// Controller plugins: the example builds (by this build), loads, registers and runs; every way a
// load can fail is refused with a message naming the file and the reason, and adds nothing.
#include "controller_test_support.hpp"
#include "biped/support/text_file.hpp"
#include "controllers/plugin_api.hpp"
#include "controllers/plugin_loader.hpp"

#include <catch2/catch.hpp>

#include <fstream>
#include <sstream>

using namespace biped;

namespace {

ControllerRegistry builtins() {
  ControllerRegistry registry("controller");
  registerBuiltinControllers(registry);
  return registry;
}

std::string readFile(const std::string& path) { return readTextFile(path).value_or(""); }

void refused(const std::string& path, const std::string& why) {
  ControllerRegistry registry = builtins();
  const std::size_t before = registry.entries().size();
  INFO(path << ": " << why);
  CHECK_THROWS_AS(loadControllerPlugin(path, registry), PluginError);
  CHECK_THROWS_WITH(loadControllerPlugin(path, registry), Catch::Contains(path) && Catch::Contains(why));
  CHECK(registry.entries().size() == before);
}

}  // namespace

TEST_CASE("The example plugin loads, registers pd_gravity and runs it") {
  ControllerRegistry registry = builtins();
  const std::vector<std::string> added = loadControllerPlugin(EXAMPLE_PD_PLUGIN_PATH, registry);
  REQUIRE(added == std::vector<std::string>{"pd_gravity"});
  REQUIRE(registry.contains("pd_gravity"));
  CHECK(registry.find("pd_gravity").parameters.size() == 4);  // Kp, Kd, toe_kp, toe_kd

  auto controller = registry.create("pd_gravity", {{"Kp", "100,200,300,400,500,600,700,800"}});
  const BipedDynamics dynamics = test::nominalDynamics(Stance::Left);
  controller->reset(NominalModel(dynamics), true);
  std::mt19937 rng(12);
  const ControlInput in = test::randomInput(rng, 0.0, 1e-4);
  const VectorN tau = controller->computeTorque(in);
  DynamicsTerms t(9);
  dynamics.nominal(in.q, in.qdot, t);
  REQUIRE(tau.size() == 9);
  CHECK(tau[0] == 0.0);
  for (int l = 1; l <= 8; ++l) {
    const double expected = t.G[l] + 100.0 * l * (in.reference.q[l] - in.q[l]) + 100.0 * (in.reference.qdot[l] - in.qdot[l]);
    CHECK(tau[l] == Approx(expected).epsilon(1e-12));
  }
  // Its parameters are checked like a built-in's; the length of its lists, one per actuated joint
  // of a robot it does not know when it registers, at reset.
  CHECK_THROWS_WITH(registry.create("pd_gravity", {{"Kd", "-1,1,1,1,1,1,1,1"}}),
                    Catch::Contains("'Kd'") && Catch::Contains("out of range"));
  auto short_kd = registry.create("pd_gravity", {{"Kd", "1"}});
  CHECK_THROWS_WITH(short_kd->reset(NominalModel(dynamics), true),
                    Catch::Contains("'pd_gravity'") && Catch::Contains("one gain per actuated joint (8 for robot 'nine_link')"));
  // More gains than any robot has joints: refused when made.
  CHECK_THROWS_WITH(registry.create("pd_gravity", {{"Kp", test::constantList(kMaxDof, "1")}}),
                    Catch::Contains("'pd_gravity'") && Catch::Contains("'Kp' has 16 gains") &&
                        Catch::Contains("at most 15 actuated joints"));
  // Loading it again would register the name twice.
  CHECK_THROWS_WITH(loadControllerPlugin(EXAMPLE_PD_PLUGIN_PATH, registry),
                    Catch::Contains("'pd_gravity', which is already registered"));
}

TEST_CASE("The example plugin runs on RABBIT with one gain per actuated joint") {
  const RobotDescription& rabbit = test::rabbitRobot();
  ControllerRegistry registry = test::builtinRegistry(rabbit);
  loadControllerPlugin(EXAMPLE_PD_PLUGIN_PATH, registry);
  auto controller = registry.create("pd_gravity", {{"Kp", "100,200,300,400"}, {"Kd", "10,20,30,40"}});
  std::mt19937 rng(14);
  for (const Stance stance : {Stance::Right, Stance::Left}) {
    const BipedDynamics dynamics = test::nominalDynamics(stance, rabbit);
    controller->reset(NominalModel(dynamics), true);
    const ControlInput in = test::randomInput(rng, 0.0, 1e-4, rabbit);
    const VectorN tau = controller->computeTorque(in);
    DynamicsTerms t(5);
    dynamics.nominal(in.q, in.qdot, t);
    REQUIRE(tau.size() == 5);
    CHECK(tau[0] == 0.0);
    for (int l = 1; l <= 4; ++l) {
      const double expected =
          t.G[l] + 100.0 * l * (in.reference.q[l] - in.q[l]) + 10.0 * l * (in.reference.qdot[l] - in.qdot[l]);
      CHECK(tau[l] == Approx(expected).epsilon(1e-12));
    }
  }
}

TEST_CASE("Plugin load errors say why, naming the file") {
  refused("/nonexistent/plugin.so", "no such file");
  refused(NOT_A_LIBRARY_PATH, "cannot be loaded as a shared library");
  refused(PLUGIN_MISSING_ABI_PATH, std::string("does not export '") + kControllerPluginAbiSymbol + "'");
  refused(PLUGIN_MISSING_REGISTER_PATH, std::string("does not export '") + kControllerPluginRegisterSymbol + "'");
  refused(PLUGIN_WRONG_ABI_PATH, "built for controller plugin ABI version " +
                                     std::to_string(kControllerPluginAbiVersion + 1) + ", this program has version " +
                                     std::to_string(kControllerPluginAbiVersion));
  refused(PLUGIN_THROWS_PATH, "registration failed: gains table not found");
  refused(PLUGIN_DUPLICATE_PATH, "registers controller 'ctc', which is already registered");
  refused(PLUGIN_REGISTERS_TWICE_PATH, "registration failed: controller 'twin' is registered twice");
  refused(PLUGIN_REGISTERS_NOTHING_PATH, "registered no controller");
}

TEST_CASE("A plugin's names are checked against the registry it loads into, all or nothing") {
  ControllerRegistry empty("controller");
  // In a registry without the built-ins, the duplicate plugin's own names are fine...
  CHECK(loadControllerPlugin(PLUGIN_DUPLICATE_PATH, empty) == std::vector<std::string>{"fresh_name", "ctc"});
  // ...and a second load of the same names is refused as a whole.
  CHECK_THROWS_WITH(loadControllerPlugin(PLUGIN_DUPLICATE_PATH, empty),
                    Catch::Contains("'fresh_name', which is already registered"));
  CHECK(empty.entries().size() == 2);
}

TEST_CASE("docs/controllers.md shows the example plugin's source as it is") {
  const std::string source = readFile(std::string(BIPED_SOURCE_DIR) + "/controllers/plugins/example_pd/example_pd.cpp");
  const std::string docs = readFile(std::string(BIPED_SOURCE_DIR) + "/docs/controllers.md");
  const auto code = source.find("#include");  // the source without its opening comment
  REQUIRE(code != std::string::npos);
  CHECK(docs.find(source.substr(code)) != std::string::npos);
}

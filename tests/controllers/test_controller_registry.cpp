// Controllers by name: the built-ins exist, unknown names and bad parameters are refused with
// the valid choices, and the defaults are the gains file's (the paper's Section 4 values).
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

// A copy of a shipped gains file with one substitution, in a fresh temporary directory.
std::string editedGainsFile(const std::string& pattern, const std::string& replacement,
                            const std::string& source = defaultControllerGainsPath()) {
  const std::string text = readFile(source);
  const std::string edited = std::regex_replace(text, std::regex(pattern), replacement);
  REQUIRE(edited != text);
  const auto dir = std::filesystem::temp_directory_path() / ("biped_gains_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "gains.toml").string();
  std::ofstream(path) << edited;
  return path;
}

std::string defaultOf(const ControllerRegistry& registry, const std::string& controller, const std::string& key) {
  return registry.resolve(controller, {}).asText().at(key);
}

}  // namespace

TEST_CASE("The built-in controllers are registered; an unknown name lists the valid ones") {
  ControllerRegistry registry("controller");
  registerBuiltinControllers(registry);
  CHECK(registry.contains("ctc"));
  CHECK(registry.contains("iabc"));
  CHECK(registry.contains("backstepping"));
  CHECK_THROWS_WITH(registry.create("iabcc", {}),
                    Catch::Contains("unknown controller 'iabcc'") && Catch::Contains("valid: ctc, iabc, backstepping"));
  for (const auto& e : registry.entries()) {
    CHECK_FALSE(e.summary.empty());
    for (const auto& p : e.parameters) CHECK_FALSE(p.doc.empty());
  }
}

TEST_CASE("Defaults are the paper's gains (Section 4)") {
  ControllerRegistry registry("controller");
  registerBuiltinControllers(registry);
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
}

TEST_CASE("The actuated-toe gains toe_kp, toe_kd come from stance_toe.toml, per law") {
  ControllerRegistry registry("controller");
  registerBuiltinControllers(registry);
  CHECK(defaultOf(registry, "ctc", "toe_kp") == "10000");
  CHECK(defaultOf(registry, "ctc", "toe_kd") == "500");
  for (const std::string name : {"iabc", "backstepping"}) {
    CHECK(defaultOf(registry, name, "toe_kp") == "140001");
    CHECK(defaultOf(registry, name, "toe_kd") == "900");
  }
  const std::string path = editedGainsFile("kp = 10000 ", "kp = 123 ", defaultStanceToeGainsPath());
  ControllerRegistry edited("controller");
  registerBuiltinControllers(edited, defaultControllerGainsPath(), path);
  CHECK(defaultOf(edited, "ctc", "toe_kp") == "123");
  std::filesystem::remove_all(std::filesystem::path(path).parent_path());
  CHECK_THROWS_WITH(registry.create("ctc", {{"toe_kp", "-1"}}), Catch::Contains("'toe_kp'"));
}

TEST_CASE("A defective stance-toe gains file is refused, naming the file and the key") {
  const auto refused = [](const std::string& pattern, const std::string& replacement, const std::string& why) {
    const std::string path = editedGainsFile(pattern, replacement, defaultStanceToeGainsPath());
    ControllerRegistry registry("controller");
    INFO(why);
    CHECK_THROWS_WITH(registerBuiltinControllers(registry, defaultControllerGainsPath(), path),
                      Catch::Contains(path) && Catch::Contains(why));
    CHECK(registry.entries().empty());
    std::filesystem::remove_all(std::filesystem::path(path).parent_path());
  };
  refused("kd = 900 ", "kd = -900 ", "iabc.kd': must be >= 0");
  refused("kd = 500 ", "kdd = 500 ", "ctc.kdd': unknown key");
  refused("kp = 140001 ", "kp = \"stiff\" ", "iabc.kp': must be a number");
  refused("\\[iabc\\]", "[iabcc]", "iabcc': unknown key");
}

TEST_CASE("Defaults come from the gains file, not from the code") {
  const std::string path = editedGainsFile("sigma = 0\\.001", "sigma = 0.25");
  ControllerRegistry registry("controller");
  registerBuiltinControllers(registry, path);
  CHECK(defaultOf(registry, "iabc", "sigma") == "0.25");
  std::filesystem::remove_all(std::filesystem::path(path).parent_path());
}

TEST_CASE("A defective gains file is refused, naming the file and the key") {
  const auto refused = [](const std::string& pattern, const std::string& replacement, const std::string& why) {
    const std::string path = editedGainsFile(pattern, replacement);
    ControllerRegistry registry("controller");
    INFO(why);
    CHECK_THROWS_WITH(registerBuiltinControllers(registry, path), Catch::Contains(path) && Catch::Contains(why));
    CHECK(registry.entries().empty());
    std::filesystem::remove_all(std::filesystem::path(path).parent_path());
  };
  refused("Kd = \\[500, ", "Kd = [", "ctc.Kd': must be a list of 8 numbers");
  refused("sigma = 0\\.001", "sigma = 0.001\nsigmaa = 1", "iabc.sigmaa': unknown key");
  refused("K2 = \\[200", "K2 = [-200", "parameter 'K2'");
  refused("theta = 0\\.0", "", "srwnn_init.theta': missing");
  ControllerRegistry registry("controller");
  CHECK_THROWS_WITH(registerBuiltinControllers(registry, "/nonexistent/gains.toml"),
                    Catch::Contains("/nonexistent/gains.toml"));
}

TEST_CASE("A bad parameter says which and why") {
  ControllerRegistry registry("controller");
  registerBuiltinControllers(registry);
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

TEST_CASE("Diagnostics are named per law") {
  ControllerRegistry registry("controller");
  registerBuiltinControllers(registry);
  const std::vector<std::string> ctc = registry.create("ctc", {})->diagnosticNames();
  CHECK(ctc == std::vector<std::string>{"U0", "toe_moment_required"});
  const std::vector<std::string> iabc = registry.create("iabc", {})->diagnosticNames();
  REQUIRE(iabc.size() == 18);
  CHECK(iabc.front() == "Gamma_hat1");
  CHECK(iabc[7] == "Gamma_hat8");
  CHECK(iabc[8] == "W_norm1");
  CHECK(iabc[15] == "W_norm8");
  CHECK(iabc[16] == "U0");
  CHECK(iabc.back() == "toe_moment_required");
  const std::vector<std::string> ablation = registry.create("backstepping", {})->diagnosticNames();
  CHECK(ablation.size() == 10);
  CHECK(ablation.front() == "Gamma_hat1");
  CHECK(ablation.back() == "toe_moment_required");
}

// The command line where a new user trips (issue 11, item 7): `biped --version`; an unknown
// subcommand named with the valid ones; help texts and `biped list` print numbers in their
// shortest form; a copied sweep file finds the shipped scenario it names, and one whose base
// path resolves nowhere says where it looked; the example plugin walks whole steps of both
// robots' passive-toe gaits at the default sample period; `biped model` shows RABBIT's drives as
// gear_ratio^2 rotor_inertia on M's actuated diagonal and nowhere else.
#include "cli_test_support.hpp"
#include "sweep_test_support.hpp"
#include "biped/support/text_file.hpp"
#include "support/text_lines.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

using biped::test::runBiped;
using biped::test::ScratchDir;
namespace fs = std::filesystem;

namespace {

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

const std::string kSource = BIPED_SOURCE_DIR;

}  // namespace

TEST_CASE("cli: --version, and an unknown subcommand named with the valid ones") {
  const auto version = runBiped("--version");
  CHECK(version.status == 0);
  // The build tree's program reads the source tree's data, through <build>/share/biped.
  CHECK(version.output == "biped " BIPED_VERSION "\ndata: " + std::filesystem::canonical(kSource).string() +
                              "\nlicence: " BIPED_LICENSE "\n");
  CHECK(std::string(BIPED_LICENSE) == "Apache-2.0");
  const auto unknown = runBiped("frobnicate --out x");
  CHECK(unknown.status != 0);
  CHECK(contains(unknown.output, "unknown subcommand 'frobnicate'"));
  CHECK(contains(unknown.output, "valid: model, gait, simulate, list, reproduce, sweep, animate"));
}

TEST_CASE("cli: every refusal is one line 'biped: error: ...' with exit status 2 and a did-you-mean for a near miss") {
  const auto subcommand = runBiped("simulat --out x");
  CHECK(subcommand.status == 2);
  CHECK(subcommand.output == "biped: error: unknown subcommand 'simulat'; valid: model, gait, simulate, list, reproduce, "
                             "sweep, animate, export, import; did you mean 'simulate'? (biped --help)\n");
  // The parser's own errors: the subcommand, the message, the option meant, where the valid ones are.
  const auto option = runBiped("simulate --robto x --out run");
  CHECK(option.status == 2);
  CHECK(contains(option.output, "biped: error: biped simulate: The following arguments were not expected:"));
  CHECK(contains(option.output, "did you mean '--robot' for '--robto'? (biped simulate --help)"));
  const auto nested = runBiped("gait optimize --robot " + kSource + "/biped/robots/rabbit.toml --out g.toml --stpe-length 0.3");
  CHECK(nested.status == 2);
  CHECK(contains(nested.output, "did you mean '--step-length' for '--stpe-length'? (biped gait optimize --help)"));
  const auto required = runBiped("simulate");
  CHECK(required.status == 2);
  CHECK(required.output == "biped: error: biped simulate: --out is required (biped simulate --help)\n");
  const auto missing = runBiped("simulate --robot no_such_robot.toml --out run");
  CHECK(missing.status == 2);
  CHECK(contains(missing.output, "biped: error: --robot: no robot 'no_such_robot.toml' (looked for "));
  // Names the program resolves: controllers, gaits, parameters, scenario keys.
  const auto controller = runBiped("simulate --controller iabd --out run");
  CHECK(controller.status == 2);
  CHECK(contains(controller.output, "biped: error: unknown controller 'iabd'; valid: ctc, iabc, backstepping, ctc_matched; "
                                    "did you mean 'iabc'?"));
  CHECK(contains(runBiped("simulate --set gait=stedy --out run").output, "did you mean 'steady'?"));
  CHECK(contains(runBiped("simulate --set controller.kpp=1 --controller ctc --out run").output,
                 "unknown parameter 'kpp'; valid: Kp, Kd, toe_kp, toe_kd; did you mean 'Kp'?"));
  CHECK(contains(runBiped("simulate --set aplha=1 --out run").output, "did you mean 'alpha'?"));
  CHECK(runBiped("simulate --help").status == 0);
}

TEST_CASE("cli: robots, scenarios, sweeps and gait files by name or data path, from outside the source tree") {
  // ctest runs this in the build tree: the source tree (the data folder) is elsewhere.
  REQUIRE_FALSE(std::filesystem::exists("biped/robots/rabbit.toml"));
  const ScratchDir dir("names");
  const auto by_name = runBiped("simulate --config rabbit_walk --robot rabbit --set gait.steps=1 --set plant=closed-form "
                                "--out " + (dir / "a"));
  CHECK(by_name.status == 0);
  const auto by_path = runBiped("simulate --config experiments/scenarios/rabbit_walk.toml --robot biped/robots/rabbit.toml "
                                "--set gait.steps=1 --set plant=closed-form --out " + (dir / "b"));
  CHECK(by_path.status == 0);
  // The same run, echoed the same way.
  const auto summary = [](const std::string& d) {
    return nlohmann::json::parse(biped::readTextFile(d + "/summary.json").value()).at("configuration");
  };
  CHECK(summary(dir / "a") == summary(dir / "b"));
  CHECK(summary(dir / "a").at("robot") == "biped/robots/rabbit.toml");
  CHECK(runBiped("model --robot rabbit --q 1.6,0,0,0.3,-0.6").status == 0);
  CHECK(runBiped("list --robot rabbit").status == 0);
  CHECK(contains(runBiped("simulate --config rabbit_walk --set robot=rabbit --set gait.steps=1 --set plant=closed-form --out " +
                          (dir / "c")).output, "status ok"));
  const auto wrong = runBiped("simulate --robot rabit --out " + (dir / "d"));
  CHECK(wrong.status == 2);
  CHECK(contains(wrong.output, "biped: error: --robot: no robot 'rabit'"));
  CHECK(contains(wrong.output, "the name of a shipped robot: nine_link, rabbit; did you mean 'rabbit'?"));
}

TEST_CASE("cli: help texts and the controller list print numbers in their shortest form") {
  // 17 significant digits ("0.29999999999999999") or a printed 1e300 ("1000000...") are the defects
  // (an integer bound such as the seed's 2^53 = 9007199254740992 is not).
  const std::regex long_number(R"([0-9]\.[0-9]{12,}|[0-9]{18,})");
  for (const std::string& args : std::vector<std::string>{"--help", "list", "list --robot " + kSource + "/biped/robots/rabbit.toml", "model --help",
                                 "gait --help", "gait optimize --help", "simulate --help", "sweep --help", "reproduce --help",
                                 "animate --help"}) {
    INFO(args);
    const auto o = runBiped(args);
    CHECK(o.status == 0);
    std::smatch m;
    if (std::regex_search(o.output, m, long_number)) FAIL("long number '" << m.str() << "' in: biped " << args);
  }
  CHECK(contains(runBiped("gait --help").output, "step_length = 0.3 [m]"));
}

TEST_CASE("cli: a copied sweep file finds the shipped scenario, one whose base path resolves nowhere says where it looked") {
  const ScratchDir dir("copied-sweep");
  std::string text = biped::readTextFile(kSource + "/experiments/sweeps/gains.toml").value();
  const std::string copy = dir.write("gains.toml", text);
  const auto found = runBiped("sweep " + copy + " --out " + (dir / "out") + " --jobs 2");
  CHECK(found.status == 0);
  CHECK(fs::exists(dir / "out/results.jsonl"));

  const std::string moved = std::regex_replace(text, std::regex(R"(\.\./scenarios/paper\.toml)"), "../nothere/paper.toml");
  const std::string moved_path = dir.write("moved.toml", moved);
  const auto missing = runBiped("sweep " + moved_path + " --out " + (dir / "out2"));
  CHECK(missing.status == 2);
  CHECK(contains(missing.output, moved_path + ":" + biped::test::lineOf(moved, "../nothere") +
                                     ": base.scenario: '../nothere/paper.toml': no such file"));
  CHECK(contains(missing.output, "beside the sweep file (" + (fs::path(copy).parent_path().parent_path() / "nothere" / "paper.toml").string() + ")"));
  CHECK(contains(missing.output, "beside the shipped sweep files (" + kSource + "/experiments/nothere/paper.toml)"));
  CHECK_FALSE(fs::exists(dir / "out2/results.jsonl"));
}

TEST_CASE("cli: the example plugin walks whole steps of both robots' passive-toe gaits at the default period") {
  // pd_limited with its defaults (omega 50 rad/s, zeta 1), the shipped walk scenarios on the
  // closed-form plant, contact limits enforced: every planned step touches down.
  const ScratchDir dir("example-plugin-walk");
  for (const std::string robot : {"rabbit", "nine_link"}) {
    INFO(robot);
    const fs::path out = dir / robot;
    const auto o = runBiped("simulate --config " + kSource + "/experiments/scenarios/" + robot + "_walk.toml --plugin " +
                            EXAMPLE_PD_PLUGIN_PATH + " --set controller=pd_limited --set plant=closed-form --set gait.steps=3 "
                            "--out " + out.string());
    INFO(o.output);
    REQUIRE(o.status == 0);
    const nlohmann::json summary = nlohmann::json::parse(biped::readTextFile((out / "summary.json").string()).value());
    CHECK(summary.at("status") == "ok");
    CHECK(summary.at("steps_completed") == 3);
    CHECK(summary.at("configuration").at("contact_limits") == "stop");
    for (const auto& e : summary.at("rms_error")) CHECK(e.get<double>() < 0.05);
  }
}

TEST_CASE("cli: biped model on RABBIT with and without its rotors differs by gear_ratio^2 rotor_inertia on M's diagonal") {
  const ScratchDir dir("model-rotors");
  const std::string text = biped::readTextFile(kSource + "/biped/robots/rabbit.toml").value();
  const std::string bare = dir.write("rabbit_bare.toml", std::regex_replace(text, std::regex("\nrotor_inertia = [^\n]*"), ""));
  const std::string state = " --q 1.4,0.35,-0.2,0.45,-0.5 --qdot 0.3,-1.2,0.8,2.1,-0.6 --t 0.5";
  const auto with = runBiped("model --robot " + kSource + "/biped/robots/rabbit.toml" + state);
  const auto without = runBiped("model --robot " + bare + state);
  REQUIRE(with.status == 0);
  REQUIRE(without.status == 0);
  const nlohmann::json a = nlohmann::json::parse(with.output), b = nlohmann::json::parse(without.output);
  for (int i = 0; i < 5; ++i) {
    const double reflected = i == 0 ? 0.0 : 50.0 * 50.0 * 3.32e-4;  // rabbit.toml's drives: 0.83 kg m^2
    CHECK(a.at("reflected_rotor_inertia").at(i).get<double>() == Approx(reflected).epsilon(1e-15));
    CHECK(b.at("reflected_rotor_inertia").at(i).get<double>() == 0.0);
    for (const char* term : {"M", "M_actual"})
      for (int j = 0; j < 5; ++j) {
        INFO(term << "(" << i << ", " << j << ")");
        const double difference = a.at(term).at(i).at(j).get<double>() - b.at(term).at(i).at(j).get<double>();
        CHECK(std::abs(difference - (i == j ? reflected : 0.0)) < 1e-12);
      }
    for (const char* term : {"C", "G", "C_actual", "G_actual"}) CHECK(a.at(term).at(i) == b.at(term).at(i));
  }
}

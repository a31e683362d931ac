// Bad inputs (issue 13): every numeric input is a plain decimal number, finite and in a
// physically sensible range, refused with the file, key or option, the value and the valid range
// (biped/support/numeric_check.hpp, the one helper); only regular files of bounded size are read
// as configuration; an oversized gait CSV is refused before writing; `--out` is checked before a
// run; a sweep's integer range holds integers; a run has a wall-time limit. Each case is counted
// and the total printed at the end of a run of the whole binary (BadInputCount below).
// Before any Catch include (the support headers include it): the listener interface below.
#define CATCH_CONFIG_EXTERNAL_INTERFACES
#include "cli_test_support.hpp"
#include "sweep_test_support.hpp"
#include "support/elf_patching.hpp"
#include "support/text_lines.hpp"

#include "biped/dynamics/biped_dynamics.hpp"
#include "biped/model/robot_description.hpp"
#include "biped/support/numeric_check.hpp"
#include "biped/support/parameters.hpp"
#include "biped/support/text_file.hpp"
#include "controllers/controller_gains.hpp"
#include "experiments/engine/scenario.hpp"
#include "experiment_test_support.hpp"
#include "experiments/engine/run_outputs.hpp"

#include <catch2/catch.hpp>

#include <iostream>

#include <sys/stat.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

using namespace biped;
using biped::test::runBiped;
using biped::test::ScratchDir;
using biped::test::runsOf;
namespace fs = std::filesystem;

namespace {

int bad_inputs = 0;  // every bad input tried, over the test cases

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

const std::string kQ = "1.92,1.92,1.57,0,0,0,0,1.57,1.92";

std::string shippedRobot() { return readTextFile(defaultRobotPath()).value(); }

std::string edited(const std::string& text, const std::string& pattern, const std::string& replacement) {
  const std::string out = std::regex_replace(text, std::regex(pattern), replacement, std::regex_constants::format_first_only);
  REQUIRE(out != text);
  return out;
}

// A bad CLI input: a non-zero exit and every part in the message.
void refused(const std::string& arguments, const std::vector<std::string>& parts) {
  ++bad_inputs;
  INFO("biped " << arguments);
  const auto o = runBiped(arguments);
  INFO(o.output);
  CHECK(o.status != 0);
  CHECK(o.status < 128);  // refused, never killed by a signal (the shell reports one as 128 + N)
  for (const auto& p : parts) CHECK(contains(o.output, p));
  CHECK_FALSE(contains(o.output, "179769313486231570"));  // never a 300-digit DBL_MAX
  CHECK_FALSE(contains(o.output, ": null"));  // no JSON printed with a NaN in it
}

template <class F>
std::string messageOf(F f) {
  ++bad_inputs;
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  FAIL("no exception");
  return "";
}

}  // namespace

TEST_CASE("numeric check: decimal text only, finite, in range, with a readable range") {
  double v = -1;
  CHECK(parseDecimal("1.5", v).empty());
  CHECK(v == 1.5);
  CHECK(parseDecimal("-2e3", v).empty());
  CHECK(v == -2000);
  CHECK(parseDecimal(".5", v).empty());
  CHECK(parseDecimal("+3.", v).empty());
  CHECK(v == 3);
  // An underflow is a number: the nearest double (0 here, a subnormal for 4e-320).
  CHECK(parseDecimal("1e-400", v).empty());
  CHECK(v == 0.0);
  CHECK(parseDecimal("4e-320", v).empty());
  CHECK(v > 0.0);
  for (const char* text : {"0x10", "nan", "NaN", "inf", "-inf", "infinity", "", " 1", "1 ", "1e", "e5", "1.2.3", "--1", "1,5", "0x1p3"}) {
    ++bad_inputs;
    INFO(text);
    CHECK(parseDecimal(text, v) == "is not a number");
  }
  ++bad_inputs;
  CHECK(contains(parseDecimal("1e400", v), "is too large"));
  CHECK(contains(parseDecimal("1e400", v), "1.7976931348623157e+308"));

  CHECK(rangeText(0, 1e3) == "[0, 1000]");
  CHECK(rangeText(0, 1e5, LowerBound::Exclusive) == "(0, 1e+05]");
  CHECK(rangeText(1e-6, 1e300) == ">= 1e-06");
  CHECK(rangeText(-1e300, 1e300) == "any finite number");
  CHECK(requireFinite(2.0, "f.toml", "key 'a'", 0, 3) == 2.0);
  CHECK(messageOf([] { requireFinite(NAN, "f.toml", "key 'a'", 0, 3); }) == "f.toml: key 'a' = nan is not finite; valid: [0, 3]");
  CHECK(messageOf([] { requireFinite(INFINITY, "", "--x", 0, 3); }) == "--x = inf is not finite; valid: [0, 3]");
  CHECK(messageOf([] { requireFinite(1e308, "f.toml", "key 'a'", 0, 3); }) ==
        "f.toml: key 'a' = 1e+308 is out of range; valid: [0, 3]");
  CHECK(messageOf([] { requireFinite(0.0, "w", "k", 0, 3, LowerBound::Exclusive); }) == "w: k = 0 is out of range; valid: (0, 3]");
  CHECK(messageOf([] { requireNumber("0x10", "w", "k", 0, 100); }) == "w: k = '0x10' is not a number; valid: [0, 100]");
  CHECK(messageOf([] { requireInteger("1.5", "w", "k", 0, 100); }) == "w: k = 1.5 is not an integer; valid: integer in [0, 100]");
  CHECK(requireNumber("1e-400", "w", "k", 0, 1) == 0.0);
}

TEST_CASE("bad inputs: typed parameters (--set) refuse hex, nan, inf and too large, an underflow is a number") {
  const std::vector<ParameterSpec> specs = {realParameter("alpha", 1.0, "", "a", 0.0, 1e3),
                                            realListParameter("K", "1,2", "", "k", 2, 0.0, 1e6)};
  for (const char* text : {"0x10", "nan", "inf", "-inf"}) {
    const std::string m = messageOf([&] { resolveParameters(specs, {{"alpha", text}}, "gait 'g'"); });
    CHECK(contains(m, "gait 'g': parameter 'alpha' = '" + std::string(text) + "' is not a number; valid: [0, 1000]"));
  }
  CHECK(contains(messageOf([&] { resolveParameters(specs, {{"alpha", "1e400"}}, "g"); }), "is too large"));
  CHECK(contains(messageOf([&] { resolveParameters(specs, {{"K", "1,nan"}}, "g"); }), "'nan' is not a number; valid: [0, 1e+06]"));
  CHECK(resolveParameters(specs, {{"alpha", "1e-400"}}, "g").real("alpha") == 0.0);
  CHECK(contains(describeParameters(specs, ""), "(valid: [0, 1000])"));
}

TEST_CASE("bad inputs: scenario keys (--set and the scenario file) name the key, value and range") {
  Scenario s;
  CHECK(messageOf([&] { applyScenarioSetting(s, "alpha", "0x10"); }) ==
        "scenario key 'alpha' = '0x10' is not a number; valid: [0, 1000]");
  CHECK(contains(messageOf([&] { applyScenarioSetting(s, "alpha", "nan"); }), "'nan' is not a number"));
  CHECK(contains(messageOf([&] { applyScenarioSetting(s, "beta", "inf"); }), "'inf' is not a number"));
  CHECK(contains(messageOf([&] { applyScenarioSetting(s, "alpha", "1e308"); }), "= 1e308 is out of range; valid: [0, 1000]"));
  CHECK(contains(messageOf([&] { applyScenarioSetting(s, "duration", "-1e308"); }), "'duration' = -1e308 is out of range"));
  CHECK(contains(messageOf([&] { applyScenarioSetting(s, "max_wall_time", "-1"); }), "'max_wall_time' = -1 is out of range; valid: [0, 1e+07]"));
  CHECK(contains(messageOf([&] { applyScenarioSetting(s, "seed", "0x10"); }), "'seed' = '0x10' is not a number"));
  CHECK(contains(messageOf([&] { applyScenarioSetting(s, "torque_filter", "qp"); }), "none, contact"));
  CHECK(contains(messageOf([&] { applyScenarioSetting(s, "torque_filter_friction_ratio", "0"); }),
                 "'torque_filter_friction_ratio' = 0 is out of range; valid: (0, 1e+06]"));
  applyScenarioSetting(s, "alpha", "1e-400");  // an underflow: 0
  CHECK(s.levels.alpha == 0.0);
  CHECK(s.simulation.max_wall_time_s == 3600.0);

  ScratchDir dir("bad_scenario");
  const std::string file = dir.write("s.toml", "[scenario]\nalpha = nan\n");
  const std::string m = messageOf([&] { loadScenario(file); });
  CHECK(contains(m, file));
  CHECK(contains(m, file + ":2: scenario.alpha = nan is not finite; valid: [0, 1000]"));
  const std::string inf_file = dir.write("i.toml", "[scenario]\nfriction_coefficient = inf\n");
  CHECK(contains(messageOf([&] { loadScenario(inf_file); }), "scenario.friction_coefficient = inf is not finite"));
  // A value of the wrong type is refused, not read as text (an array where a number is expected).
  const std::string array_file = dir.write("a.toml", "[scenario]\nalpha = [0.5]\n");
  CHECK(contains(messageOf([&] { loadScenario(array_file); }), array_file + ":2: scenario.alpha"));
  const std::string name_file = dir.write("n.toml", "[controller]\nname = [\"ctc\"]\n");
  CHECK(contains(messageOf([&] { loadScenario(name_file); }), name_file + ":2: controller.name"));
}

TEST_CASE("bad inputs: robot-file numbers are finite and in a sensible range, named by file and key") {
  const std::string text = shippedRobot();
  struct Case {
    std::string pattern, replacement, key, value, range;
  };
  const std::vector<Case> cases = {
      {"inertia = \"1/6000\"", "inertia = \"1/0\"", "links.right_toe.inertia", "inf", "(0, 1e+05]"},
      {"mass_nominal = 49", "mass_nominal = 1e308", "links.torso.mass_nominal", "1e+308", "(0, 1e+05]"},
      {"length = 0.827", "length = 1e300", "links.torso.length", "1e+300", "(0, 100]"},
      {"gravity = 9.81", "gravity = 1e300", "gravity", "1e+300", "(0, 1000]"},
      {"gravity = 9.81", "gravity = inf", "gravity", "inf", "(0, 1000]"},
      {"gravity = 9.81", "gravity = nan", "gravity", "nan", "(0, 1000]"},
      {"inertia = 2.350", "inertia = -inf", "links.torso.inertia", "-inf", "(0, 1e+05]"},
      {"com = \\[0.280, 0\\]", "com = [1e300, 0]", "links.torso.com[0]", "1e+300", "[-100, 100]"},
      {"limits = \\[1.2, 3.1\\]", "limits = [nan, 3.1]", "joints[1].limits[0]", "nan", "[-100, 100]"},
      {"name = \"stance_knee\"", "name = \"stance_knee\"\nviscous_actual = nan", "joints[3].viscous_actual", "nan", "[0, 1e+06]"},
      {"name = \"stance_knee\"", "name = \"stance_knee\"\ncoulomb_nominal = 1e300", "joints[3].coulomb_nominal", "1e+300", "[0, 1e+06]"},
      {"torque_limit = 250", "torque_limit = inf", "joints[3].torque_limit", "inf", "(0, 1e+09]"},
      {"name = \"stance_knee\"", "name = \"stance_knee\"\nrotor_inertia = nan", "joints[3].rotor_inertia", "nan", "[0, 1e+05]"},
      {"name = \"stance_knee\"", "name = \"stance_knee\"\ngear_ratio = inf", "joints[3].gear_ratio", "inf", "(0, 10000]"},
      {"standing_posture = \\[1.92,", "standing_posture = [nan,", "standing_posture[0]", "nan", "[-100, 100]"},
  };
  for (const Case& c : cases) {
    const std::string m = messageOf([&] { parseRobotDescription(edited(text, c.pattern, c.replacement), "edited.toml"); });
    INFO(m);
    CHECK(std::regex_search(m, std::regex("^edited\\.toml:[0-9]+: ")));  // the line of the value
    CHECK(contains(m, ": " + c.key + " = " + c.value));
    CHECK(contains(m, "valid: " + c.range));
  }
  // Time expressions must be finite at t = 0 (a constant 1/0 would only show as a state that is not finite).
  const std::string m = messageOf([&] {
    parseRobotDescription(edited(text, "mass_actual = 55", "mass_actual = \"1/0\""), "edited.toml");
  });
  CHECK(contains(m, ": links.torso.mass_actual: '1/0' is inf at t = 0; it must be finite"));
  const std::string d = messageOf([&] {
    parseRobotDescription(edited(text, "disturbance = \"0.2\\*sin\\(t\\)\"", "disturbance = \"0/0\""), "edited.toml");
  });
  CHECK(contains(d, "joints[0].disturbance"));
  // Negative: the numeric check's own message, at the value's line.
  const std::string negative = edited(text, "mass_nominal = 49", "mass_nominal = -1");
  CHECK(messageOf([&] { parseRobotDescription(negative, "e.toml"); }) ==
        "e.toml:" + test::lineOf(negative, "mass_nominal = -1") + ": links.torso.mass_nominal = -1 is out of range; "
        "valid: (0, 1e+05]");
}

TEST_CASE("bad inputs: a mass that is not finite is not a negative mass, and clamp does not apply to it") {
  RobotDescription robot = parseRobotDescription(edited(shippedRobot(), "mass_actual = 55", "mass_actual = \"sqrt(1-t)\""), "e.toml");
  for (const MassPolicy policy : {MassPolicy::Clamp, MassPolicy::Error, MassPolicy::Allow}) {
    robot.mass_policy = policy;
    const BipedDynamics dyn(robot, Stance::Right, {1.0, 1.0});
    CHECK_NOTHROW(dyn.actualMasses(0.5));
    const std::string m = messageOf([&] { dyn.actualMasses(1.2); });  // sqrt(-0.2); every other mass positive
    CHECK(contains(m, "actual mass of link torso"));
    CHECK(contains(m, "not a finite number"));
    CHECK_FALSE(contains(m, "a negative mass"));
    CHECK_FALSE(contains(m, "set actual_model.mass_policy"));
  }
}

TEST_CASE("bad inputs: gains-file numbers are finite and bounded") {
  ScratchDir dir("bad_gains");
  const RobotDescription robot = loadRobotDescription(defaultRobotPath());
  const std::string gains = readTextFile(defaultControllerGainsPath(robot)).value();
  const std::string toe = defaultStanceToeGainsPath(robot);
  const std::string bad = dir.write("g.toml", edited(gains, "sigma = 0.001", "sigma = nan"));
  CHECK(contains(messageOf([&] { loadControllerGains(robot, bad, toe); }), bad + ":19: iabc.sigma = nan is not finite"));
  const std::string big = dir.write("b.toml", edited(gains, "stance_ball = 10000", "stance_ball = 1e300"));
  const std::string m = messageOf([&] { loadControllerGains(robot, big, toe); });
  CHECK(contains(m, big + ":11: ctc.Kp.stance_ball = 1e+300 is out of range; valid: [-1e+09, 1e+09]"));
}

TEST_CASE("bad inputs: the command line refuses non-finite and absurd numbers with option, value and range") {
  refused("model --q nan,1.92,1.57,0,0,0,0,1.57,1.92", {"--q", "'nan' is not a number", "valid: [-100, 100]"});
  refused("model --q inf,1.92,1.57,0,0,0,0,1.57,1.92", {"--q", "'inf' is not a number"});
  refused("model --q 1e308,1.92,1.57,0,0,0,0,1.57,1.92", {"--q", "1e308 is out of range", "valid: [-100, 100]"});
  refused("model --q 0x10,1.92,1.57,0,0,0,0,1.57,1.92", {"--q", "'0x10' is not a number"});
  refused("model --q " + kQ + " --qdot nan,0,0,0,0,0,0,0,0", {"--qdot", "'nan' is not a number", "valid: [-10000, 10000]"});
  refused("model --q " + kQ + " --beta nan", {"--beta", "'nan' is not a number", "valid: [0, 1000]"});
  refused("model --q " + kQ + " --alpha inf", {"--alpha", "'inf' is not a number"});
  refused("model --q " + kQ + " --t -1e308", {"--t", "-1e308 is out of range", "valid: [0, 1e+06]"});
  refused("model --q " + kQ + " --t 1e400", {"--t", "is too large"});
  refused("model --q " + kQ + " --mass-floor -1", {"--mass-floor", "valid: (0, 1e+05]"});
  refused("gait --pattern steady --step-time nan --out /tmp/biped_bad_unused.csv", {"--step-time", "'nan' is not a number", "(0, 10000]"});
  refused("gait --pattern steady --step-length nan --out /tmp/biped_bad_unused.csv", {"--step-length", "'nan' is not a number", "[0, 100]"});
  refused("gait --pattern steady --dt nan --out /tmp/biped_bad_unused.csv", {"--dt", "'nan' is not a number", "[1e-06, 1]"});
  refused("gait --pattern steady --set step_time=nan --out /tmp/biped_bad_unused.csv", {"step_time", "'nan' is not a number", "[0.2, 10]"});
  refused("gait --pattern steady --steps 0x10 --out /tmp/biped_bad_unused.csv", {"--steps", "'0x10' is not a number"});
  refused("simulate --set alpha=0x10 --out /tmp/biped_bad_unused", {"scenario key 'alpha' = '0x10' is not a number", "valid: [0, 1000]"});
  refused("simulate --set alpha=nan --out /tmp/biped_bad_unused", {"scenario key 'alpha' = 'nan' is not a number"});
  refused("simulate --seed 0x10 --out /tmp/biped_bad_unused", {"--seed", "'0x10' is not a number"});
  refused("sweep " BIPED_SOURCE_DIR "/experiments/sweeps/gains.toml --check --jobs 0x2", {"--jobs", "'0x2' is not a number"});
  CHECK_FALSE(fs::exists("/tmp/biped_bad_unused.csv"));
  // Help texts: ranges in shortest form.
  const auto help = runBiped("gait --help");
  CHECK(contains(help.output, "NUMBER in (0, 10000]"));
  CHECK_FALSE(contains(help.output, "179769313486231570"));
  // A NaN mass at t through the CLI: its own message even with clamp.
  ScratchDir dir("bad_cli_mass");
  const std::string robot = dir.write("r.toml", edited(shippedRobot(), "mass_actual = 55", "mass_actual = \"sqrt(1-t)\""));
  refused("model --robot " + robot + " --q " + kQ + " --t 1.2 --mass-policy clamp", {"actual mass of link torso", "not a finite number"});
  const auto clamped = runBiped("model --robot " + robot + " --q " + kQ + " --t 1.2 --mass-policy clamp");
  CHECK_FALSE(contains(clamped.output, "set actual_model.mass_policy"));
}

TEST_CASE("bad inputs: robot files through the CLI name the file and key") {
  ScratchDir dir("bad_cli_robot");
  const std::string text = shippedRobot();
  const std::vector<std::pair<std::string, std::pair<std::string, std::string>>> cases = {
      {"inertia", {"inertia = \"1/6000\"", "inertia = \"1/0\""}},
      {"mass_nominal", {"mass_nominal = 49", "mass_nominal = 1e308"}},
      {"length", {"length = 0.827", "length = 1e300"}},
      {"gravity", {"gravity = 9.81", "gravity = 1e300"}},
      {"gravity", {"gravity = 9.81", "gravity = inf"}},
      {"viscous_actual", {"name = \"stance_knee\"", "name = \"stance_knee\"\nviscous_actual = nan"}},
      {"rotor_inertia", {"name = \"stance_knee\"", "name = \"stance_knee\"\nrotor_inertia = -1"}},
      {"gear_ratio", {"name = \"stance_knee\"", "name = \"stance_knee\"\ngear_ratio = 0"}},
  };
  int i = 0;
  for (const auto& [key, edit] : cases) {
    const std::string file = dir.write("r" + std::to_string(i++) + ".toml", edited(text, edit.first, edit.second));
    refused("model --robot " + file + " --q " + kQ, {file, key, "valid: "});
    refused("simulate --robot " + file + " --set mode=single-support --set duration=0.001 --out " + (dir / "out"), {file, key});
  }
}

TEST_CASE("bad inputs: special and oversized files are not read as configuration") {
  ScratchDir dir("bad_files");
  const std::string fifo = dir / "fifo.toml";
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  const auto start = std::chrono::steady_clock::now();
  refused("simulate --config " + fifo + " --out " + (dir / "o"), {fifo, "FIFO", "only regular files"});
  CHECK(std::chrono::steady_clock::now() - start < std::chrono::seconds(30));  // did not block
  refused("model --robot /dev/urandom --q " + kQ, {"/dev/urandom", "character device", "only regular files"});
  refused("simulate --config /dev/zero --out " + (dir / "o"), {"/dev/zero", "character device"});
  refused("sweep /dev/zero --check", {"/dev/zero", "character device"});
  const std::string big = dir / "big.toml";
  { std::ofstream(big) << "[scenario]\n"; }
  fs::resize_file(big, kMaxConfigurationFileBytes + 1);  // sparse: cheap
  refused("simulate --config " + big + " --out " + (dir / "o"), {big, "above the limit of 16 MiB"});
  CHECK(messageOf([&] { readConfigurationFile(fifo); }) == fifo + ": is a FIFO (named pipe); only regular files are read");
  CHECK_FALSE(readTextFile(dir / "missing.toml"));
  CHECK_FALSE(fs::exists(dir / "o"));
}

TEST_CASE("bad inputs: --out is checked before the run, an oversized gait CSV is refused before writing") {
  ScratchDir dir("bad_out");
  const auto start = std::chrono::steady_clock::now();
  // The paper's scenario takes minutes: refused at once.
  refused("simulate --out /dev/null/x", {"--out", "/dev/null/x", "not a directory"});
  refused("reproduce --controllers ctc --out /dev/null/x", {"--out", "/dev/null/x"});
  refused("sweep " BIPED_SOURCE_DIR "/experiments/sweeps/gains.toml --out /dev/null/x", {"--out", "/dev/null/x"});
  const std::string file = dir.write("file", "x");
  refused("simulate --set mode=single-support --set duration=0.001 --out " + file + "/sub", {"--out", "not a directory"});
  // An empty --out is refused before the run (it used to run the paper's scenario, then fail to write).
  refused("simulate --out ''", {"--out", "the path is empty"});
  refused("sweep " BIPED_SOURCE_DIR "/experiments/sweeps/gains.toml --out ''", {"--out DIR is required"});
  CHECK(std::chrono::steady_clock::now() - start < std::chrono::seconds(60));

  const std::string csv = dir / "x.csv";
  refused("gait --pattern steady --dt 1e-6 --set steps=200 --set step_time=10 --out " + csv,
          {"the table would have 2000000001 rows (duration 2000 s / --dt 1e-06 s)", "--max-output-bytes = 2e+09", "raise --dt"});
  CHECK_FALSE(fs::exists(csv));
  refused("gait --pattern steady --steps 2 --max-output-bytes 1000 --out " + csv, {"--max-output-bytes = 1000"});
  CHECK_FALSE(fs::exists(csv));
  refused("gait --pattern steady --max-output-bytes nan --out " + csv, {"--max-output-bytes", "'nan' is not a number"});
  // The limit raised: written.
  const auto ok = runBiped("gait --pattern steady --steps 2 --max-output-bytes 0 --out " + csv);
  CHECK(ok.status == 0);
  CHECK(fs::exists(csv));
}

TEST_CASE("bad inputs: a run whose time series could exceed max_timeseries_bytes is refused before it starts") {
  ScratchDir dir("bad_timeseries");
  // 1e10 samples of the paper's robot: some 14 TB of CSV and as much memory, refused at once.
  const auto start = std::chrono::steady_clock::now();
  refused("simulate --set duration=10000 --set sample_period=1e-6 --out " + (dir / "huge"),
          {"rows of 88 columns (the run's end 10000 s / sample_period 1e-06 s / record_every 1)",
           "above scenario key 'max_timeseries_bytes' = 2e+09", "raise record_every"});
  CHECK(std::chrono::steady_clock::now() - start < std::chrono::seconds(60));
  CHECK_FALSE(fs::exists(fs::path(dir / "huge") / "timeseries.csv"));
  refused("simulate --set max_timeseries_bytes=nan --out " + (dir / "nan"), {"max_timeseries_bytes", "'nan' is not a number"});
  refused("simulate --set max_timeseries_bytes=-1 --out " + (dir / "neg"), {"max_timeseries_bytes", "valid: [0, 1e+15]"});

  // The bound is an upper bound of the file that is written, and not a loose one: a run whose CSV
  // has S bytes is refused at S - 1 and runs at 3 S.
  Scenario s = loadScenario(paperScenarioPath());
  for (const auto& [k, v] : std::vector<std::pair<std::string, std::string>>{
           {"mode", "single-support"}, {"plant", "closed-form"}, {"duration", "0.05"}, {"record_every", "3"},
           {"max_timeseries_bytes", "0"}})
    applyScenarioSetting(s, k, v);
  const ScenarioRun unlimited = experiment_test::session().run(s);
  REQUIRE(unlimited.result.status == RunStatus::Ok);
  writeRunOutputs(unlimited, dir / "unlimited");
  const auto written = static_cast<double>(fs::file_size(fs::path(dir / "unlimited") / "timeseries.csv"));
  applyScenarioSetting(s, "max_timeseries_bytes", shortestText(written - 1));
  CHECK(contains(messageOf([&] { experiment_test::session().run(s); }), "above scenario key 'max_timeseries_bytes'"));
  applyScenarioSetting(s, "max_timeseries_bytes", shortestText(3 * written));
  CHECK(experiment_test::session().run(s).result.status == RunStatus::Ok);
  // Sweeps keep no samples, so the limit does not apply to them.
  applyScenarioSetting(s, "max_timeseries_bytes", "1");
  s.simulation.keep_samples = false;
  CHECK(experiment_test::session().run(s).result.status == RunStatus::Ok);

  // A run that reaches its rows anyway (a gait that follows the state, past its plan) ends with its
  // own status and the rows so far: the loop's limit, set directly.
  ++bad_inputs;
  s.simulation.keep_samples = true;
  applyScenarioSetting(s, "max_timeseries_bytes", "0");  // prepare() would refuse the run with 1
  const PreparedRun p = experiment_test::session().prepare(s);
  SimulationSettings limited = p.simulation;
  limited.max_records = 10;
  const SimulationResult r = simulateClosedLoop(p.robot, p.levels, *p.gait, *p.controller, limited);
  CHECK(r.status == RunStatus::TimeseriesLimit);
  CHECK(stoppedShortOfResult(r));
  CHECK(contains(r.error, "the time series reached its limit of 10 rows (max_timeseries_bytes) at t = "));
  CHECK(r.records.size() == 10);
  CHECK(r.end_time > 0.0);
  CHECK(r.end_time < 0.05);
}

TEST_CASE("bad inputs: a sweep's integer range holds integers") {
  ScratchDir dir("bad_sweep");
  const std::string none = dir.write("none.toml", "[[axis]]\nkey = \"seed\"\nrange = { min = 0.5, max = 0.7, count = 3, seed = 1, integer = true }\n");
  CHECK(contains(messageOf([&] { loadSweep(none, biped::test::sweepSession()); }),
                 "range.integer: true but [min, max] = [0.5, 0.7] contains no integer"));
  const std::string one = dir.write("one.toml", "[[axis]]\nkey = \"seed\"\nrange = { min = 0.5, max = 1.7, count = 3, seed = 1, integer = true }\n");
  CHECK(contains(messageOf([&] { loadSweep(one, biped::test::sweepSession()); }),
                 "contains the one integer 1: all 3 runs would be identical"));
  refused("sweep " + none + " --check", {none, "contains no integer"});
  const std::string nan_values = dir.write("nan.toml", "[[axis]]\nkey = \"alpha\"\nvalues = [nan]\n");
  CHECK(contains(messageOf([&] { loadSweep(nan_values, biped::test::sweepSession()); }), "values[0] = nan is not finite"));
  // Draws rounded near the bounds stay inside them.
  const std::string edge = dir.write("edge.toml", "[base]\nset = { mode = \"single-support\", duration = 0.001 }\n"
                                                  "[[axis]]\nkey = \"seed\"\nrange = { min = 0.6, max = 2.4, count = 40, seed = 3, integer = true }\n");
  const Sweep s = loadSweep(edge, biped::test::sweepSession());
  for (const auto& run : runsOf(s)) {
    CHECK(run.parameters["seed"].get<long long>() >= 1);
    CHECK(run.parameters["seed"].get<long long>() <= 2);
  }
}

TEST_CASE("bad inputs: max_wall_time ends a run with its own status and partial results") {
  ++bad_inputs;
  // A run of seconds (50 steps of the nine-link passive-toe walk, about 50 s simulated) against a
  // limit that ends it mid-run. The limit counts from the start of the closed loop, so one below the
  // loop's set-up (0.2 s is, under ASan) ends the run before its first sample: the limit doubles
  // from 0.2 s until a run gets past the set-up, which proves the partial results on any machine.
  Scenario s = loadScenario(std::string(BIPED_SOURCE_DIR) + "/experiments/scenarios/nine_link_walk.toml");
  applyScenarioSetting(s, "plant", "closed-form");
  applyScenarioSetting(s, "gait.steps", "50");
  double limit = 0.2;
  ScenarioRun run;
  for (int attempt = 0; attempt < 8; ++attempt, limit *= 2) {
    applyScenarioSetting(s, "max_wall_time", shortestText(limit));
    const auto start = std::chrono::steady_clock::now();
    run = experiment_test::session().run(s);
    CHECK(std::chrono::steady_clock::now() - start < std::chrono::duration<double>(limit + 20.0));
    REQUIRE(run.result.status == RunStatus::WallTimeLimit);  // never the whole walk
    if (run.result.samples > 0) break;
  }
  INFO("limit " << limit << " s");
  CHECK(run.result.status == RunStatus::WallTimeLimit);
  CHECK(contains(run.result.error, "max_wall_time = " + shortestText(limit) + " s"));
  CHECK(run.result.samples > 0);
  CHECK(!run.result.records.empty());
  CHECK(run.result.end_time > 0.0);
  CHECK(run.result.end_time < 40.0);  // mid-walk: 50 steps take about 50 s
  CHECK(summaryJson(run)["configuration"]["max_wall_time"] == limit);

  // Inside one Simbody sample: CTC at a 10 ms sample diverges, nothing else stops it (speed limit
  // 1e6, fall tolerance 1 m, joint limits not looked at), and from t = 0.07 s Simbody's error
  // control shrinks its steps to 1e-7 s: without the limit one sample takes minutes. Measured: status wall-time-limit after 1 s.
  ++bad_inputs;
  Scenario d = loadScenario(paperScenarioPath());
  for (const auto& [k, v] : std::vector<std::pair<std::string, std::string>>{
           {"mode", "single-support"}, {"controller", "ctc"}, {"sample_period", "0.01"}, {"max_joint_speed", "1e6"},
           {"fall_tolerance", "1"}, {"joint_limits", "none"}, {"max_wall_time", "1"}})
    applyScenarioSetting(d, k, v);
  const auto d_start = std::chrono::steady_clock::now();
  const ScenarioRun diverging = experiment_test::session().run(d);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - d_start).count();
  INFO(diverging.result.status << ": " << diverging.result.error);
  CHECK(diverging.result.status == RunStatus::WallTimeLimit);
  CHECK(diverging.result.samples > 0);
  CHECK(wall < 15.0);
}

// How many bad inputs the cases tried, printed when the binary runs them in one process
// (`build/tests/experiments/test_bad_inputs`); a listener, not a test case, since ctest runs each
// case alone.
struct BadInputCount : Catch::TestEventListenerBase {
  using TestEventListenerBase::TestEventListenerBase;
  void testRunEnded(const Catch::TestRunStats& stats) override {
    if (stats.totals.testCases.total() > 1) std::cout << "bad inputs tried: " << bad_inputs << "\n";
  }
};
CATCH_REGISTER_LISTENER(BadInputCount)

TEST_CASE("bad inputs: a write that fails is an error naming the file, and the previous results stay whole") {
  ScratchDir dir("write_fails");
  const std::string out = dir / "run";
  const std::string run = std::string("simulate --config rabbit_walk --controller ctc --set gait.steps=2 --out ") + out;
  REQUIRE(runBiped(run).status == 0);
  const std::string csv_before = readTextFile(out + "/timeseries.csv").value();
  const std::string summary_before = readTextFile(out + "/summary.json").value();
  // A file-size limit of 32 kB (SIGXFSZ ignored, so the write fails with EFBIG rather than killing
  // the process), as a full disk would: the 2.6 MB time series cannot be written.
  for (const std::string format : {"csv", "hdf5"}) {
    INFO(format);
    const std::string command = "sh -c \"trap '' XFSZ; ulimit -f 64; '" + std::string(BIPED_EXECUTABLE) + "' " + run +
                                " --set alpha=0.5 --set record_format=" + format + "\" 2>&1";
    FILE* pipe = popen(command.c_str(), "r");
    REQUIRE(pipe != nullptr);
    std::string output;
    char buffer[4096];
    while (std::fgets(buffer, sizeof buffer, pipe)) output += buffer;
    const int status = pclose(pipe);
    INFO(output);
    CHECK(WEXITSTATUS(status) != 0);
    CHECK_THAT(output, Catch::Contains("biped: error: " + out + "/timeseries." + (format == "csv" ? "csv" : "h5")) &&
                           Catch::Contains("writing failed") && !Catch::Contains("wrote"));
    // The previous run's files, complete and unchanged; no temporary file left beside them.
    CHECK(readTextFile(out + "/timeseries.csv").value_or("") == csv_before);
    CHECK(readTextFile(out + "/summary.json").value_or("") == summary_before);
    for (const auto& entry : fs::directory_iterator(out))
      CHECK(entry.path().filename().string().find(".tmp.") == std::string::npos);
  }
}

// Plugins that killed the program (issue 23): load-time code that crashes, aborts or exits, and
// copies with a dynamic-section address patched outside the file or a cut code segment. Each is
// refused by the command line with exit 2, naming the file and the cause.
TEST_CASE("bad inputs: plugins that crash, abort or exit while loading, or are damaged, are refused by name") {
  refused(std::string("list --plugin ") + PLUGIN_CRASHES_ON_LOAD_PATH,
          {PLUGIN_CRASHES_ON_LOAD_PATH, "crashed with signal 11 (SIGSEGV", "it was not loaded into this one"});
  refused(std::string("list --plugin ") + PLUGIN_ABORTS_PATH, {PLUGIN_ABORTS_PATH, "crashed with signal 6 (SIGABRT"});
  refused(std::string("simulate --plugin ") + PLUGIN_EXITS_ON_LOAD_PATH + " --out /tmp/never",
          {PLUGIN_EXITS_ON_LOAD_PATH, "exit status 3"});
  ScratchDir dir("damaged_plugins");
  const std::string library = test::fileBytes(EXAMPLE_PD_PLUGIN_PATH);
  for (const test::DynamicAddressTag& entry : test::kDynamicAddressTags) {
    const std::string name = entry.name;
    const std::string path = dir / (name + ".so");
    std::ofstream(path, std::ios::binary) << test::withDynamicEntry(library, entry.tag, std::uint64_t(1) << 40);
    refused("list --plugin " + path, {path, "a damaged dynamic section: " + name + " points to address"});
  }
}

// `biped gait optimize` as a user runs it (a child process): it writes a gait file that the `hzd`
// gait walks, and refuses bad options and design files naming what is wrong.
#include "cli_test_support.hpp"
#include "sweep_test_support.hpp"
#include "biped/support/text_file.hpp"

#include <catch2/catch.hpp>

#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

using biped::test::ScratchDir;
using biped::test::Outcome;
using biped::test::runBiped;

namespace {

const std::string kRabbit = std::string(BIPED_SOURCE_DIR) + "/biped/robots/rabbit.toml";

// Three steps of RABBIT's walking scenario with the gait file `gait` under CTC.
void checkWalksThreeSteps(const ScratchDir& dir, const std::string& gait) {
  const Outcome walk = runBiped("simulate --config " + std::string(BIPED_SOURCE_DIR) +
                                "/experiments/scenarios/rabbit_walk.toml --set gait.file=" + gait +
                                " --set gait.steps=3 --set controller=ctc --out " + (dir / "run"));
  INFO(walk.output);
  CHECK(walk.status == 0);
  CHECK(walk.output.find("status ok, 3 steps") != std::string::npos);
}

}  // namespace

TEST_CASE("biped gait optimize writes a gait file that the hzd gait walks") {
  ScratchDir dir("gait_optimize_cli");
  const std::string gait = dir / "gait.toml";
  const Outcome o = runBiped("gait optimize --robot " + kRabbit + " --step-length 0.45 --speed 0.6 --quiet --out " + gait);
  INFO(o.output);
  REQUIRE(o.status == 0);
  CHECK(o.output.find("max violation") != std::string::npos);
  const std::string text = biped::readTextFile(gait).value_or("");
  CHECK(text.find("name = \"NLopt") != std::string::npos);
  CHECK(text.find("step_length = 0.45") != std::string::npos);
  checkWalksThreeSteps(dir, gait);
}

TEST_CASE("biped gait optimize --method collocation writes a gait file that the hzd gait walks") {
  ScratchDir dir("gait_optimize_cli_collocation");
  const std::string gait = dir / "gait.toml";
  const std::string periodic = std::string(BIPED_SOURCE_DIR) + "/gaits/periodic/";
  const Outcome o = runBiped("gait optimize --method collocation --robot " + kRabbit + " --config " + periodic +
                             "rabbit.design.toml --warm-start " + periodic + "rabbit.toml --out " + gait);
  INFO(o.output);
  REQUIRE(o.status == 0);
  // The summary and the progress line (IPOPT's iterations) on the terminal, the solver in the file.
  for (const char* said : {"success after", "gait optimize: iteration"}) CHECK(o.output.find(said) != std::string::npos);
  const std::string text = biped::readTextFile(gait).value_or("");
  for (const char* recorded : {"name = \"Ipopt 3.11.9", "status = \"success\""})
    CHECK(text.find(recorded) != std::string::npos);
  checkWalksThreeSteps(dir, gait);
}

TEST_CASE("biped gait optimize refuses an unknown method or objective, an objective slsqp lacks and a warm start of another robot, by name") {
  ScratchDir dir("gait_optimize_cli_method");
  const std::string out = " --out " + (dir / "g.toml");
  Outcome o = runBiped("gait optimize --method simplex --robot " + kRabbit + out);
  INFO(o.output);
  CHECK(o.status != 0);
  CHECK(o.output.find("--method") != std::string::npos);
  CHECK(o.output.find("simplex") != std::string::npos);
  CHECK(o.output.find("slsqp") != std::string::npos);
  CHECK(o.output.find("collocation") != std::string::npos);
  o = runBiped("gait optimize --method collocation --warm-start nine_link --robot " + kRabbit + out);
  INFO(o.output);
  CHECK(o.status != 0);
  CHECK(o.output.find("nine_link.toml:4: robot: the gait is for robot 'nine_link', not 'rabbit'") != std::string::npos);
  // The objectives: an unknown one lists the valid; SLSQP knows torque-squared only.
  o = runBiped("gait optimize --method collocation --objective work --robot " + kRabbit + out);
  INFO(o.output);
  CHECK(o.status != 0);
  for (const char* said : {"--objective", "work", "torque-squared", "cost-of-transport", "peak-torque"})
    CHECK(o.output.find(said) != std::string::npos);
  o = runBiped("gait optimize --objective peak-torque --robot " + kRabbit + out);
  INFO(o.output);
  CHECK(o.status != 0);
  CHECK(o.output.find("objective peak-torque is for --method collocation; slsqp minimises torque-squared only") !=
        std::string::npos);
}

TEST_CASE("biped gait optimize refuses bad options and design files by name") {
  ScratchDir dir("gait_optimize_cli_bad");
  const std::string out = " --out " + (dir / "g.toml");
  Outcome o = runBiped("gait optimize --robot " + kRabbit + " --degree 2" + out);
  CHECK(o.status != 0);
  CHECK(o.output.find("--degree") != std::string::npos);
  o = runBiped("gait optimize --robot /nonexistent.toml" + out);
  CHECK(o.status != 0);
  CHECK(o.output.find("/nonexistent.toml") != std::string::npos);
  o = runBiped("gait optimize --robot " + kRabbit);
  CHECK(o.status != 0);
  CHECK(o.output.find("--out") != std::string::npos);
  // Each design file is refused with FILE:LINE: KEY and what is valid (the line is where the key
  // stands); the old single friction key says what it became.
  struct Refused {
    std::string text, expected;  // expected: after "FILE:" unless it starts with '!'
  };
  const std::vector<Refused> refused = {
      {"[design]\nmax_fricton_ratio = 0.5\n", "2: design.max_fricton_ratio: unknown key; valid keys here: "},
      {"[design]\nmax_fricton_ratio = 0.5\n", "!did you mean 'max_friction_ratio'?"},
      {"[design]\nfriction_coefficient = 0.5\n", "2: design.friction_coefficient: is two keys now"},
      {"[design]\nmax_friction_ratio = 0.7\n[ground]\nfriction_coefficient = 0.5\n",
       "!max_friction_ratio 0.7 exceeds the ground's friction_coefficient 0.5"},
      {"[design]\ngrid_intervals = 25\n", "2: design.grid_intervals: must be even (Simpson's rule), not 25"},
      {"[design]\ndegree = 4.5\n", "2: design.degree = 4.5 is not an integer; valid: integer in [3, 12]"},
      {"[design]\nspeed = [0.5]\n", "2: design.speed: must be a number, not an array"},
      {"\n[design]\nspeed = 11\n", "3: design.speed = 11 is out of range; valid: [0, 10]"},
  };
  for (const Refused& r : refused) {
    const std::string config = dir.write("design.toml", r.text);
    o = runBiped("gait optimize --robot " + kRabbit + " --config " + config + out);
    INFO(r.text << "\n" << o.output);
    CHECK(o.status != 0);
    const std::string expected = r.expected[0] == '!' ? r.expected.substr(1) : config + ":" + r.expected;
    CHECK(o.output.find(expected) != std::string::npos);
  }
  // A robot whose contact joint is actuated has no zero dynamics to plan for (the robot loader
  // refuses it, naming the key).
  std::string robot = biped::readTextFile(kRabbit).value_or("");
  robot.replace(robot.find("actuated = false"), 16, "actuated = true ");
  const std::string actuated = dir.write("actuated.toml", robot);
  o = runBiped("gait optimize --robot " + actuated + out);
  CHECK(o.status != 0);
  CHECK(o.output.find("joints[0].actuated") != std::string::npos);
}

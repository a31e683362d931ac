// The robot file: Table 1 verbatim, and a clear error for each kind of bad file.
#include "biped/model/robot_description.hpp"
#include "biped/support/text_file.hpp"

#include <catch2/catch.hpp>

#include <fstream>
#include <regex>
#include <sstream>

using namespace biped;

namespace {

std::string shippedText() { return readTextFile(defaultRobotPath()).value(); }

// The shipped file with one line replaced (first match of `pattern`).
std::string edited(const std::string& pattern, const std::string& replacement) {
  const std::string text = shippedText();
  const std::string out = std::regex_replace(text, std::regex(pattern), replacement, std::regex_constants::format_first_only);
  REQUIRE(out != text);
  return out;
}

}  // namespace

TEST_CASE("the shipped robot is Table 1 verbatim") {
  const RobotDescription r = loadRobotDescription(defaultRobotPath());
  const double m_nom[9] = {0.6, 0.6, 4.550, 7.630, 49, 7.630, 4.550, 0.6, 0.6};
  const double l[9] = {0.1077, 0.05, 0.502, 0.431, 0.827, 0.431, 0.502, 0.05, 0.1077};
  const double d[9] = {0.0828, 0.05, 0.267, 0.247, 0.280, 0.247, 0.267, 0.05, 0.0828};
  const double inertia[9] = {1.0 / 6000, 1.0 / 6000, 0.105, 0.089, 2.350, 0.089, 0.105, 1.0 / 6000, 1.0 / 6000};
  for (int i = 0; i < kLinks; ++i) {
    INFO(kLinkNames[i]);
    CHECK(r.links[i].mass_nominal_kg == m_nom[i]);
    CHECK(r.links[i].length_m == l[i]);
    CHECK(r.links[i].com_distance_m == d[i]);
    CHECK(r.links[i].inertia_kgm2 == Approx(inertia[i]).epsilon(1e-15));
  }
  const double t = 0.8;
  const double m_act[9] = {1.6 * std::cos(t), 2.4, 4.550 * std::sin(t), 9.630, 55, 9.630, 9.10, 1.2, 0.8};
  for (int i = 0; i < kLinks; ++i) CHECK(r.links[i].mass_actual_kg(t) == Approx(m_act[i]).epsilon(1e-15));
  const double dist[9] = {0.2 * std::sin(t),     0.5 * std::cos(2 * t), 0.7 * std::sin(3 * t),
                          0.6 * std::sin(2 * t), 0.3 * std::cos(t),     0.4 * std::sin(2 * t),
                          0.4 * std::sin(t),     0.2 * std::cos(t),     0.1 * std::sin(t)};
  for (int j = 0; j < kDof; ++j) CHECK(r.disturbance_Nm[j](t) == Approx(dist[j]).epsilon(1e-15));
  CHECK(r.gravity_mps2 == 9.81);
  CHECK(r.mass_policy == MassPolicy::Error);
  CHECK_FALSE(r.mass_rate_term);  // the paper's algebraic form
  for (int j = 0; j < kDof; ++j) {
    CHECK(r.friction_nominal.viscous_Nms[j] == 0.0);
    CHECK(r.friction_actual.coulomb_Nm[j] == 0.0);
  }
}

TEST_CASE("bad robot files get an error naming the file, the key and what is valid") {
  const std::string src = "bad.toml";
  auto parse = [&](const std::string& text) { return parseRobotDescription(text, src); };

  SECTION("unknown key") {
    CHECK_THROWS_WITH(parse(edited("length = 0.431", "lenght = 0.431")),
                      Catch::Contains("bad.toml") && Catch::Contains("links.right_thigh.lenght") &&
                          Catch::Contains("unknown key") && Catch::Contains("length"));
    CHECK_THROWS_WITH(parse("foo = 1\n" + shippedText()), Catch::Contains("'foo'") && Catch::Contains("gravity"));
  }
  SECTION("missing link") {
    const std::string text = edited("\\[links\\.left_foot\\][^\\[]*", "");
    CHECK_THROWS_WITH(parse(text), Catch::Contains("links.left_foot") && Catch::Contains("missing link") &&
                                       Catch::Contains("left_toe"));
  }
  SECTION("non-numeric value") {
    CHECK_THROWS_WITH(parse(edited("mass_nominal = 49", "mass_nominal = true")),
                      Catch::Contains("links.torso.mass_nominal") && Catch::Contains("must be a number"));
    CHECK_THROWS_WITH(parse(edited("mass_nominal = 49", "mass_nominal = \"forty\"")),
                      Catch::Contains("links.torso.mass_nominal") && Catch::Contains("does not parse"));
  }
  SECTION("length or inertia not positive") {
    CHECK_THROWS_WITH(parse(edited("length = 0.827", "length = -0.827")),
                      Catch::Contains("links.torso.length") && Catch::Contains("must be positive"));
    CHECK_THROWS_WITH(parse(edited("inertia = 2.350", "inertia = 0")),
                      Catch::Contains("links.torso.inertia") && Catch::Contains("must be positive"));
  }
  SECTION("expression that does not parse") {
    CHECK_THROWS_WITH(parse(edited("mass_actual = \"1\\.6\\*cos\\(t\\)\"", "mass_actual = \"1.6*cos(t\"")),
                      Catch::Contains("links.right_toe.mass_actual") && Catch::Contains("does not parse"));
    CHECK_THROWS_WITH(parse(edited("0\\.2\\*sin\\(t\\)", "0.2*sin(x)")),
                      Catch::Contains("disturbance.torques[0]") && Catch::Contains("does not parse"));
    CHECK_THROWS_WITH(parse(edited("inertia = 0.105", "inertia = \"0.1*t\"")),
                      Catch::Contains("links.right_leg.inertia") && Catch::Contains("must be a constant"));
  }
  SECTION("not TOML at all") {
    CHECK_THROWS_WITH(parse("name = \n"), Catch::Contains("bad.toml:1") && Catch::Contains("not valid TOML"));
  }
  SECTION("wrong shapes and choices") {
    CHECK_THROWS_WITH(parse(edited("torques = \\[\"0\\.2\\*sin\\(t\\)\", ", "torques = [")),
                      Catch::Contains("disturbance.torques") && Catch::Contains("9"));
    CHECK_THROWS_WITH(parse(edited("mass_policy = \"error\"", "mass_policy = \"ignore\"")),
                      Catch::Contains("actual_model.mass_policy") && Catch::Contains("clamp"));
    CHECK_THROWS_WITH(parse(edited("mass_rate_term = false", "mass_rate_term = \"yes\"")),
                      Catch::Contains("actual_model.mass_rate_term") && Catch::Contains("true or false"));
    CHECK(parse(edited("mass_rate_term = false", "mass_rate_term = true")).mass_rate_term);
  }
  SECTION("a missing file") {
    CHECK_THROWS_WITH(loadRobotDescription("/nonexistent/robot.toml"), Catch::Contains("/nonexistent/robot.toml"));
  }
}

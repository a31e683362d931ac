// The robot files: Table 1 and RABBIT verbatim, and a clear error for each kind of bad file
// (strict keys, the tree, the contacts, the mirror map and the legs as mirror images, the size).
#include "biped/model/chain_geometry.hpp"
#include "biped/model/robot_description.hpp"
#include "biped/support/text_file.hpp"
#include "robot_test_support.hpp"
#include "support/text_lines.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <regex>
#include <sstream>

using namespace biped;

namespace {

constexpr double kPi = 3.14159265358979323846;

std::string shippedText() { return readTextFile(defaultRobotPath()).value(); }
std::string rabbitText() { return readTextFile(rabbitRobotPath()).value(); }

// `text` with the first match of `pattern` replaced (the pattern must match).
std::string edited(const std::string& text, const std::string& pattern, const std::string& replacement) {
  const std::string out = std::regex_replace(text, std::regex(pattern), replacement, std::regex_constants::format_first_only);
  REQUIRE(out != text);
  return out;
}
std::string edited(const std::string& pattern, const std::string& replacement) {
  return edited(shippedText(), pattern, replacement);
}

// The block of lines from the first line starting with `header` up to the next line that starts
// with '[' (the next table), with `pattern` replaced in it; an empty pattern removes the block.
std::string editBlock(const std::string& text, const std::string& header, const std::string& pattern = "",
                      const std::string& replacement = "") {
  const std::size_t begin = text.find("\n" + header);
  REQUIRE(begin != std::string::npos);
  std::size_t end = text.find("\n[", begin + 1);
  if (end == std::string::npos) end = text.size();
  const std::string block = text.substr(begin, end - begin);
  const std::string changed = pattern.empty() ? std::string() : edited(block, pattern, replacement);
  return text.substr(0, begin) + changed + text.substr(end);
}

// Every occurrence of `from` replaced by `to`.
std::string replaceAll(std::string text, const std::string& from, const std::string& to) {
  for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size()))
    text.replace(at, from.size(), to);
  return text;
}

}  // namespace

TEST_CASE("the shipped nine-link robot is Table 1 verbatim") {
  const RobotDescription r = loadRobotDescription(defaultRobotPath());
  REQUIRE(r.dof() == 9);
  REQUIRE(r.links.size() == 9);
  CHECK(r.name == "nine_link");
  CHECK(r.source == defaultRobotPath());
  // Tree order: the right leg from the toe tip up, the torso, the left leg from the hip down.
  const char* names[9] = {"right_toe", "right_foot", "right_leg", "right_thigh", "torso",
                          "left_thigh", "left_leg", "left_foot", "left_toe"};
  const double m_nom[9] = {0.6, 0.6, 4.550, 7.630, 49, 7.630, 4.550, 0.6, 0.6};
  const double l[9] = {0.1077, 0.05, 0.502, 0.431, 0.827, 0.431, 0.502, 0.05, 0.1077};
  const double d[9] = {0.0828, 0.05, 0.267, 0.247, 0.280, 0.247, 0.267, 0.05, 0.0828};
  const double inertia[9] = {1.0 / 6000, 1.0 / 6000, 0.105, 0.089, 2.350, 0.089, 0.105, 1.0 / 6000, 1.0 / 6000};
  for (int i = 0; i < 9; ++i) {
    INFO(names[i]);
    CHECK(r.links[i].name == names[i]);
    CHECK(r.linkIndex(names[i]) == i);
    CHECK(r.links[i].mass_nominal_kg == m_nom[i]);
    CHECK(r.links[i].length_m == l[i]);
    // d from the end nearer the stance toe: from the proximal joint on the stance side and the
    // torso, from the distal end on the swing side (whose frames run the other way).
    CHECK(r.links[i].com_m.x() == Approx(i <= 4 ? d[i] : l[i] - d[i]).epsilon(1e-15));
    CHECK(r.links[i].com_m.y() == 0.0);
    CHECK(r.links[i].inertia_kgm2 == Approx(inertia[i]).epsilon(1e-15));
  }
  const double t = 0.8;
  const double m_act[9] = {1.6 * std::cos(t), 2.4, 4.550 * std::sin(t), 9.630, 55, 9.630, 9.10, 1.2, 0.8};
  for (int i = 0; i < 9; ++i) CHECK(r.links[i].mass_actual_kg(t) == Approx(m_act[i]).epsilon(1e-15));
  const double dist[9] = {0.2 * std::sin(t),     0.5 * std::cos(2 * t), 0.7 * std::sin(3 * t),
                          0.6 * std::sin(2 * t), 0.3 * std::cos(t),     0.4 * std::sin(2 * t),
                          0.4 * std::sin(t),     0.2 * std::cos(t),     0.1 * std::sin(t)};
  for (int j = 0; j < 9; ++j) CHECK(r.joints[j].disturbance_Nm(t) == Approx(dist[j]).epsilon(1e-15));

  // The tree and the angle conventions of docs/model.md.
  const char* joint_names[9] = {"contact",   "stance_ball", "stance_ankle", "stance_knee", "stance_hip",
                                "swing_hip", "swing_knee",  "swing_ankle",  "swing_ball"};
  const int parent[9] = {-1, 0, 1, 2, 3, 4, 5, 6, 7};
  const double attach_x[9] = {0, 0.1077, 0.05, 0.502, 0.431, 0, 0.431, 0.502, 0.05};
  const double sign[9] = {1, -1, -1, 1, 1, 1, 1, 1, 1};
  const double offset[9] = {0, kPi, 0, 0, 0, -kPi, 0, 0, -kPi};
  for (int j = 0; j < 9; ++j) {
    INFO(joint_names[j]);
    CHECK(r.joints[j].name == joint_names[j]);
    CHECK(r.jointIndex(joint_names[j]) == j);
    CHECK(r.joints[j].parent == parent[j]);
    CHECK(r.joints[j].attach_m == Point2(attach_x[j], 0.0));
    CHECK(r.joints[j].sign == sign[j]);
    CHECK(r.joints[j].offset_rad == offset[j]);  // "_pi" is the double nearest pi
    CHECK(r.joints[j].actuated == (j != 0));
    CHECK(r.joints[j].viscous_nominal_Nms == 0.0);  // the paper gives no friction
    CHECK(r.joints[j].coulomb_nominal_Nm == 0.0);
    CHECK(r.joints[j].viscous_actual_Nms == 0.0);
    CHECK(r.joints[j].coulomb_actual_Nm == 0.0);
    CHECK(r.joints[j].rotor_inertia_kgm2 == 0.0);  // nor drives
    CHECK(r.joints[j].gear_ratio == 1.0);
    CHECK(r.joints[j].reflectedInertia_kgm2() == 0.0);
  }
  // Torque limits: the file's stated assumption too (the paper gives none), at most 300 N m.
  const double torque_limit[9] = {std::numeric_limits<double>::infinity(), 100, 200, 250, 250, 250, 250, 200, 100};
  for (int j = 0; j < 9; ++j) {
    INFO(joint_names[j]);
    CHECK(r.joints[j].torque_limit_Nm == torque_limit[j]);
  }
  // Joint limits: the file's stated assumption (the paper gives none), for the gait optimiser.
  const std::vector<std::pair<double, double>> limits = {
      {-INFINITY, INFINITY}, {1.2, 3.1}, {1.2, 2.45}, {0.0, 2.2}, {-2.0, 0.5}, {-0.5, 2.0}, {-2.2, 0.0}, {1.2, 2.45}, {1.2, 3.1}};
  for (int j = 0; j < 9; ++j) {
    INFO(r.joints[j].name);
    CHECK(r.joints[j].lower_rad == limits[j].first);
    CHECK(r.joints[j].upper_rad == limits[j].second);
  }
  CHECK(r.jointIndex("no_such_joint") == -1);
  CHECK(r.linkIndex("no_such_link") == -1);
  CHECK(r.contact(Stance::Right).link == 0);
  CHECK(r.contact(Stance::Right).at_m == Point2::Zero());
  CHECK(r.contact(Stance::Left).link == 8);
  CHECK(r.contact(Stance::Left).at_m == Point2(0.1077, 0.0));
  CHECK(r.contact(Stance::Right).point == "toe tip");
  CHECK(r.contact(Stance::Left).point == "toe tip");
  CHECK(r.reference_stance == Stance::Right);
  CHECK(r.mirror == std::vector<int>{8, 7, 6, 5, 4, 3, 2, 1, 0});
  CHECK(r.standing_posture_rad == std::vector<double>{1.92, 1.92, 1.57, 0, 0, 0, 0, 1.57, 1.92});  // Section 4
  CHECK(r.gravity_mps2 == 9.81);
  CHECK(r.coulomb_velocity_radps == 0.01);
  CHECK(r.mass_policy == MassPolicy::Error);
  CHECK(r.mass_floor_kg == 0.01);
  CHECK_FALSE(r.mass_rate_term);  // the paper's algebraic form
}

TEST_CASE("the shipped RABBIT is Westervelt, Grizzle and Koditschek 2003, Table I, with its published drives") {
  const RobotDescription r = loadRobotDescription(rabbitRobotPath());
  REQUIRE(r.dof() == 5);
  CHECK(r.name == "rabbit");
  const char* names[5] = {"right_tibia", "right_femur", "torso", "left_femur", "left_tibia"};
  const double m[5] = {3.2, 6.8, 12, 6.8, 3.2};
  const double m_act[5] = {3.2, 6.8, 14, 6.8, 3.2};
  const double l[5] = {0.4, 0.4, 0.63, 0.4, 0.4};
  const double inertia[5] = {0.20, 0.47, 1.33, 0.47, 0.20};
  // Tibia 0.24 m from the knee, femur 0.11 m from the hip, torso 0.24 m from the hip.
  const double com[5] = {0.4 - 0.24, 0.4 - 0.11, 0.24, 0.11, 0.24};
  for (int i = 0; i < 5; ++i) {
    INFO(names[i]);
    CHECK(r.links[i].name == names[i]);
    CHECK(r.links[i].mass_nominal_kg == m[i]);
    CHECK(r.links[i].mass_actual_kg(0.7) == m_act[i]);
    CHECK(r.links[i].mass_actual_kg.isConstant());
    CHECK(r.links[i].length_m == l[i]);
    CHECK(r.links[i].inertia_kgm2 == inertia[i]);
    CHECK(r.links[i].com_m.x() == Approx(com[i]).epsilon(1e-15));
    CHECK(r.links[i].com_m.y() == 0.0);
  }
  const char* joint_names[5] = {"contact", "stance_knee", "stance_hip", "swing_hip", "swing_knee"};
  const int parent[5] = {-1, 0, 1, 2, 3};
  const double attach_x[5] = {0, 0.4, 0.4, 0, 0.4};
  const double offset[5] = {0, 0, 0, -kPi, 0};
  for (int j = 0; j < 5; ++j) {
    INFO(joint_names[j]);
    CHECK(r.joints[j].name == joint_names[j]);
    CHECK(r.joints[j].parent == parent[j]);
    CHECK(r.joints[j].attach_m == Point2(attach_x[j], 0.0));
    CHECK(r.joints[j].sign == 1.0);
    CHECK(r.joints[j].offset_rad == offset[j]);
    CHECK(r.joints[j].actuated == (j != 0));
    CHECK(r.joints[j].disturbance_Nm(0.7) == 0.0);
    CHECK(r.joints[j].viscous_nominal_Nms == 0.0);
    // Gear ratio 50 and rotor inertia 3.32e-4 kg m^2 on the actuated joints (rabbit.toml's source).
    CHECK(r.joints[j].rotor_inertia_kgm2 == (j == 0 ? 0.0 : 3.32e-4));
    CHECK(r.joints[j].gear_ratio == (j == 0 ? 1.0 : 50.0));
    CHECK(r.joints[j].reflectedInertia_kgm2() == Approx(j == 0 ? 0.0 : 0.83).epsilon(1e-15));
  }
  CHECK(r.contact(Stance::Right).link == 0);
  CHECK(r.contact(Stance::Right).at_m == Point2::Zero());
  CHECK(r.contact(Stance::Left).link == 4);
  CHECK(r.contact(Stance::Left).at_m == Point2(0.4, 0.0));
  CHECK(r.contact(Stance::Left).point == "foot");
  CHECK(r.reference_stance == Stance::Right);
  CHECK(r.mirror == std::vector<int>{4, 3, 2, 1, 0});
  CHECK(r.standing_posture_rad.size() == 5);
  CHECK(r.mass_policy == MassPolicy::Error);
  CHECK_FALSE(r.mass_rate_term);
}

TEST_CASE("every shipped robot stands on the ground in its standing posture") {
  for (const std::string& path : test::shippedRobotPaths()) {
    const RobotDescription r = loadRobotDescription(path);
    INFO(r.name);
    if (r.standing_posture_rad.empty()) continue;
    REQUIRE(static_cast<int>(r.standing_posture_rad.size()) == r.dof());
    VectorN q(r.dof());
    for (int i = 0; i < r.dof(); ++i) q[i] = r.standing_posture_rad[i];
    for (Stance stance : {Stance::Right, Stance::Left}) {
      const Posture p = forwardKinematics(buildChainModel(r, stance), q);
      CHECK(p.swing_contact.y() > -1e-3);  // the other foot not below the ground
      for (int i = 0; i < r.dof(); ++i) CHECK(p.com[i].y() > 0.0);  // nothing under the ground
    }
  }
}

TEST_CASE("bad robot files get an error naming the file, the key and what is valid") {
  const std::string src = "bad.toml";
  auto parse = [&](const std::string& text) { return parseRobotDescription(text, src); };
  REQUIRE_NOTHROW(parse(shippedText()));
  REQUIRE_NOTHROW(parse(rabbitText()));

  SECTION("a name, not a path") {
    // The name picks controllers/gains/<name>.toml: "../" would read a file outside the data folder.
    for (const char* bad : {"../../etc/x", "a/b", ".hidden", "two words"}) {
      INFO(bad);
      CHECK_THROWS_WITH(parse(edited("name = \"nine_link\"", std::string("name = \"") + bad + "\"")),
                        Catch::Contains("bad.toml:") && Catch::Contains("name: '" + std::string(bad) + "' is not a robot name"));
    }
    CHECK_NOTHROW(parse(edited("name = \"nine_link\"", "name = \"nine-link_2.v1\"")));
  }

  SECTION("unknown key") {
    // The line of the offending key, its full path, the valid keys and the near one.
    const std::string typo = edited("length = 0.431", "lenght = 0.431");
    CHECK_THROWS_WITH(parse(typo), "bad.toml:" + test::lineOf(typo, "lenght") +
                                       ": links.right_thigh.lenght: unknown key; valid keys here: mass_nominal, "
                                       "mass_actual, length, com, inertia; did you mean 'length'?");
    CHECK_THROWS_WITH(parse(edited("length = 0.431", "lenght = 0.431")),
                      Catch::Contains("bad.toml") && Catch::Contains("links.right_thigh.lenght") &&
                          Catch::Contains("unknown key") && Catch::Contains("length"));
    CHECK_THROWS_WITH(parse("foo = 1\n" + shippedText()),
                      Catch::StartsWith("bad.toml:1: foo: unknown key; valid keys here: name, gravity,"));
    CHECK_THROWS_WITH(parse(edited("disturbance = \"0\\.2\\*sin\\(t\\)\"", "disturbence = \"0.2*sin(t)\"")),
                      Catch::Contains("bad.toml") && Catch::Contains("joints[0].disturbence") &&
                          Catch::Contains("unknown key") && Catch::Contains("disturbance"));
    CHECK_THROWS_WITH(parse(edited("\\[contacts\\.left\\]\n", "[contacts.left]\nplace = [0, 0]\n")),
                      Catch::Contains("contacts.left.place") && Catch::Contains("unknown key") &&
                          Catch::Contains("link"));
    CHECK_THROWS_WITH(parse(edited("\\[contacts\\.left\\]", "[contacts.middle]\nlink = \"torso\"\n[contacts.left]")),
                      Catch::Contains("contacts.middle") && Catch::Contains("unknown key") && Catch::Contains("right"));
    CHECK_THROWS_WITH(parse(edited("\\[mirror\\]\n", "[mirror]\npairs = []\n")),
                      Catch::Contains("mirror.pairs") && Catch::Contains("unknown key"));
  }
  SECTION("missing link") {
    // A joint whose child is not a link of [links] (here: the link's table misspelt).
    CHECK_THROWS_WITH(parse(edited("\\[links\\.left_foot\\]", "[links.left_fot]")),
                      Catch::Contains("bad.toml") && Catch::Contains("joints[7].child") &&
                          Catch::Contains("'left_foot' is not a link"));
    // A link's table removed altogether: one joint too many for the links.
    CHECK_THROWS_WITH(parse(editBlock(shippedText(), "[links.left_foot]")),
                      Catch::Contains("bad.toml:") && Catch::Contains(": joints: has 9 joints for 8 links"));
    // A link without a joint carrying it.
    CHECK_THROWS_WITH(parse(edited("\\[links\\.torso\\]", "[links.arm]\nmass_nominal = 1\nmass_actual = 1\n"
                                                          "length = 0.3\ncom = [0.1, 0]\ninertia = 0.01\n[links.torso]")),
                      Catch::Contains(": joints: has 9 joints for 10 links"));
    CHECK_THROWS_WITH(parse(edited("link = \"left_toe\"", "link = \"left_heel\"")),
                      Catch::Contains("contacts.left.link") && Catch::Contains("'left_heel' is not a link"));
    CHECK_THROWS_WITH(parse(edited("\\[\"right_foot\", \"left_foot\"\\]", "[\"right_foot\", \"left_fot\"]")),
                      Catch::Contains("mirror.links[1]") && Catch::Contains("'left_fot' is not a link"));
    CHECK_THROWS_WITH(parse(editBlock(shippedText(), "[links.right_toe]", "length", "mass_actual = 1\nlength")),
                      Catch::Contains("bad.toml"));  // a key given twice is not valid TOML
    CHECK_THROWS_WITH(parse(editBlock(shippedText(), "[links.torso]", "com = \\[0\\.280, 0\\]\n", "")),
                      Catch::Contains("links.torso.com") && Catch::Contains("missing"));
    CHECK_THROWS_WITH(parse(edited("mass_nominal = 49\n", "")),
                      Catch::Contains("links.torso.mass_nominal") && Catch::Contains("missing"));
  }
  SECTION("non-numeric value") {
    CHECK_THROWS_WITH(parse(edited("mass_nominal = 49", "mass_nominal = true")),
                      Catch::Contains("links.torso.mass_nominal") && Catch::Contains("must be a number"));
    CHECK_THROWS_WITH(parse(edited("mass_nominal = 49", "mass_nominal = \"forty\"")),
                      Catch::Contains("links.torso.mass_nominal") && Catch::Contains("does not parse"));
    CHECK_THROWS_WITH(parse(edited("offset = \"_pi\"", "offset = \"pi\"")),
                      Catch::Contains("joints[1].offset") && Catch::Contains("does not parse"));
  }
  SECTION("length or inertia not positive") {
    CHECK_THROWS_WITH(parse(edited("length = 0.827", "length = -0.827")),
                      Catch::Contains("links.torso.length = -0.827 is out of range; valid: (0, 100]"));
    CHECK_THROWS_WITH(parse(edited("inertia = 2.350", "inertia = 0")),
                      Catch::Contains("links.torso.inertia = 0 is out of range; valid: (0, 1e+05]"));
    CHECK_THROWS_WITH(parse(edited("mass_nominal = 49", "mass_nominal = 0")),
                      Catch::Contains("links.torso.mass_nominal = 0 is out of range"));
  }
  SECTION("expression that does not parse") {
    CHECK_THROWS_WITH(parse(edited("mass_actual = \"1\\.6\\*cos\\(t\\)\"", "mass_actual = \"1.6*cos(t\"")),
                      Catch::Contains("links.right_toe.mass_actual") && Catch::Contains("does not parse"));
    CHECK_THROWS_WITH(parse(edited("0\\.2\\*sin\\(t\\)", "0.2*sin(x)")),
                      Catch::Contains("joints[0].disturbance") && Catch::Contains("does not parse"));
    CHECK_THROWS_WITH(parse(edited("inertia = 0.105", "inertia = \"0.1*t\"")),
                      Catch::Contains("links.right_leg.inertia") && Catch::Contains("must be a constant"));
    CHECK_THROWS_WITH(parse(edited("com = \\[0\\.267, 0\\]", "com = [\"0.267*t\", 0]")),
                      Catch::Contains("links.right_leg.com[0]") && Catch::Contains("must be a constant"));
  }
  SECTION("not TOML at all") {
    CHECK_THROWS_WITH(parse("name = \n"), Catch::StartsWith("bad.toml:1:8: not valid TOML: "));
  }
  SECTION("wrong shapes and choices") {
    CHECK_THROWS_WITH(parse(edited("com = \\[0\\.0828, 0\\]", "com = [0.0828]")),
                      Catch::Contains("links.right_toe.com") && Catch::Contains("[x, y]"));
    CHECK_THROWS_WITH(parse(edited("at = \\[0\\.1077, 0\\]", "at = 0.1077")),
                      Catch::Contains("joints[1].at") && Catch::Contains("[x, y]"));
    CHECK_THROWS_WITH(parse(edited("\\[links\\.torso\\]", "links.torso = 3\n[links.tor]")), Catch::Contains("bad.toml"));
    CHECK_THROWS_WITH(parse(edited("\\[\\[joints\\]\\]\nname = \"contact\"", "[[joints]]\nname = 3")),
                      Catch::Contains("joints[0].name: must be a string, not an integer"));
    CHECK_THROWS_WITH(parse(edited("name = \"contact\"", "name = \"\"")),
                      Catch::Contains("joints[0].name: must be a non-empty string"));
    CHECK_THROWS_WITH(parse(edited("actuated = false", "actuated = 0")),
                      Catch::Contains("joints[0].actuated") && Catch::Contains("true or false"));
    CHECK_THROWS_WITH(parse(edited("limits = \\[0, 2\\.2\\]", "limits = [1]")),
                      Catch::Contains("joints[3].limits") && Catch::Contains("[lower, upper]"));
    CHECK_THROWS_WITH(parse(edited("limits = \\[0, 2\\.2\\]", "limits = [1, -1]")),
                      Catch::Contains("joints[3].limits") && Catch::Contains("lower must be below upper"));
    CHECK_THROWS_WITH(parse(edited("torque_limit = 250", "torque_limit = -5")),
                      Catch::Contains("joints[3].torque_limit = -5 is out of range; valid: (0, 1e+09]"));
    CHECK_THROWS_WITH(parse(edited("name = \"stance_knee\"", "name = \"stance_knee\"\nviscous_actual = -0.1")),
                      Catch::Contains("joints[3].viscous_actual = -0.1 is out of range; valid: [0, 1e+06]"));
    CHECK_THROWS_WITH(parse(edited("mass_policy = \"error\"", "mass_policy = \"ignore\"")),
                      Catch::Contains("actual_model.mass_policy") && Catch::Contains("clamp"));
    CHECK_THROWS_WITH(parse(edited("mass_rate_term = false", "mass_rate_term = \"yes\"")),
                      Catch::Contains("actual_model.mass_rate_term") && Catch::Contains("true or false"));
    CHECK(parse(edited("mass_rate_term = false", "mass_rate_term = true")).mass_rate_term);
    CHECK_THROWS_WITH(parse(edited("coulomb_velocity = 0.01", "coulomb_velocity = 0")),
                      Catch::Contains("friction.coulomb_velocity = 0 is out of range"));
    // Limits, torque limits and friction, when given, are read.
    const RobotDescription r = parse(edited("limits = \\[0, 2\\.2\\]\ntorque_limit = 250", "limits = [-0.1, 2.5]\n"
                                                                      "torque_limit = 150\nviscous_nominal = 0.3\n"
                                                                      "coulomb_actual = \"1/4\""));
    CHECK(r.joints[3].lower_rad == -0.1);
    CHECK(r.joints[3].upper_rad == 2.5);
    CHECK(r.joints[3].torque_limit_Nm == 150.0);
    CHECK(r.joints[3].viscous_nominal_Nms == 0.3);
    CHECK(r.joints[3].coulomb_actual_Nm == 0.25);
  }
  SECTION("joints out of order: a parent must be the child of an earlier joint") {
    // swing_ankle hung on its own child, swing_ball on itself, swing_knee on a later link.
    CHECK_THROWS_WITH(parse(edited("parent = \"left_leg\"", "parent = \"left_foot\"")),
                      Catch::Contains("bad.toml") && Catch::Contains("joints[7].parent") &&
                          Catch::Contains("'left_foot' must be the child of an earlier joint"));
    CHECK_THROWS_WITH(parse(edited("parent = \"left_foot\"", "parent = \"left_toe\"")),
                      Catch::Contains("joints[8].parent") && Catch::Contains("earlier joint"));
    CHECK_THROWS_WITH(parse(edited("parent = \"left_thigh\"", "parent = \"left_toe\"")),
                      Catch::Contains("joints[6].parent") && Catch::Contains("earlier joint"));
    CHECK_THROWS_WITH(parse(edited("parent = \"right_toe\"", "parent = \"ground\"")),
                      Catch::Contains("joints[1].parent") && Catch::Contains("'ground'"));
    CHECK_THROWS_WITH(parse(edited("parent = \"right_toe\"", "parent = \"nowhere\"")),
                      Catch::Contains("joints[1].parent") && Catch::Contains("'nowhere'"));
    // The first joint is the stance contact: on the ground, at its origin.
    CHECK_THROWS_WITH(parse(edited("parent = \"ground\"", "parent = \"torso\"")),
                      Catch::Contains("joints[0].parent") && Catch::Contains("\"ground\""));
    CHECK_THROWS_WITH(parse(edited("child = \"right_toe\"", "child = \"right_toe\"\nat = [0.1, 0]")),
                      Catch::Contains("joints[0].at") && Catch::Contains("[0, 0]"));
    // The whole swing leg listed before the torso that carries it.
    std::string text = shippedText();
    const std::size_t hip = text.find("[[joints]]\nname = \"swing_hip\"");
    const std::size_t contacts = text.find("# The contact point of each leg");
    const std::size_t torso = text.find("[[joints]]\nname = \"stance_hip\"");
    REQUIRE(hip != std::string::npos);
    REQUIRE(contacts != std::string::npos);
    REQUIRE(torso != std::string::npos);
    const std::string swing_leg = text.substr(hip, contacts - hip);
    text.erase(hip, contacts - hip);
    text.insert(torso, swing_leg);
    CHECK_THROWS_WITH(parse(text), Catch::Contains("joints[4].parent") && Catch::Contains("'torso'") &&
                                       Catch::Contains("earlier joint"));
  }
  SECTION("each link is the child of exactly one joint; joint names are unique") {
    CHECK_THROWS_WITH(parse(edited("child = \"left_toe\"", "child = \"left_foot\"")),
                      Catch::Contains("joints[8].child") && Catch::Contains("already the child"));
    CHECK_THROWS_WITH(parse(edited("name = \"swing_knee\"", "name = \"stance_knee\"")),
                      Catch::Contains("joints[6].name") && Catch::Contains("'stance_knee' names two joints"));
    CHECK_THROWS_WITH(parse(editBlock(shippedText(), "[[joints]]\nname = \"swing_ball\"")),
                      Catch::Contains(": joints: has 8 joints for 9 links"));
    CHECK_THROWS_WITH(parse(edited("\\[\\[joints\\]\\]", "joints = 1\n[[joint]]")), Catch::Contains("bad.toml"));
  }
  SECTION("sign not +-1") {
    CHECK_THROWS_WITH(parse(edited("sign = -1", "sign = 2")),
                      Catch::Contains("bad.toml") && Catch::Contains("joints[1].sign") && Catch::Contains("1 or -1"));
    CHECK_THROWS_WITH(parse(edited("sign = -1", "sign = 0")),
                      Catch::Contains("joints[1].sign") && Catch::Contains("1 or -1"));
    CHECK_THROWS_WITH(parse(edited("sign = -1", "sign = -0.5")), Catch::Contains("joints[1].sign"));
    CHECK_THROWS_WITH(parse(edited("sign = -1", "sign = \"minus\"")), Catch::Contains("joints[1].sign"));
    CHECK(parse(edited("sign = -1", "sign = \"-1\"")).joints[1].sign == -1.0);  // a constant expression is fine
  }
  SECTION("which joints are actuated") {
    CHECK_THROWS_WITH(parse(edited("actuated = false", "actuated = true")),
                      Catch::Contains("joints[0].actuated") && Catch::Contains("passive"));
    CHECK_THROWS_WITH(parse(edited("name = \"swing_knee\"", "name = \"swing_knee\"\nactuated = false")),
                      Catch::Contains("joints[6].actuated") && Catch::Contains("only the stance contact"));
  }
  SECTION("drives: rotor inertia and gear ratio, on actuated joints only") {
    const std::string negative = edited("name = \"stance_knee\"", "name = \"stance_knee\"\nrotor_inertia = -1e-4");
    CHECK_THROWS_WITH(parse(negative), "bad.toml:" + test::lineOf(negative, "rotor_inertia") +
                                           ": joints[3].rotor_inertia = -1e-04 is out of range; valid: [0, 1e+05]");
    CHECK_THROWS_WITH(parse(edited("name = \"stance_knee\"", "name = \"stance_knee\"\nrotor_inertia = nan")),
                      Catch::Contains("joints[3].rotor_inertia = nan is not finite; valid: [0, 1e+05]"));
    CHECK_THROWS_WITH(parse(edited("name = \"stance_knee\"", "name = \"stance_knee\"\nrotor_inertia = \"1e-4*t\"")),
                      Catch::Contains("joints[3].rotor_inertia") && Catch::Contains("must be a constant"));
    const std::string zero = edited("name = \"stance_knee\"", "name = \"stance_knee\"\ngear_ratio = 0");
    CHECK_THROWS_WITH(parse(zero), "bad.toml:" + test::lineOf(zero, "gear_ratio") +
                                       ": joints[3].gear_ratio = 0 is out of range; valid: (0, 10000]");
    CHECK_THROWS_WITH(parse(edited("name = \"stance_knee\"", "name = \"stance_knee\"\ngear_ratio = -50")),
                      Catch::Contains("joints[3].gear_ratio = -50 is out of range; valid: (0, 10000]"));
    CHECK_THROWS_WITH(parse(edited("name = \"stance_knee\"", "name = \"stance_knee\"\ngear_ratio = inf")),
                      Catch::Contains("joints[3].gear_ratio = inf") && Catch::Contains("valid: (0, 10000]"));
    CHECK_THROWS_WITH(parse(edited("name = \"stance_knee\"", "name = \"stance_knee\"\ngear_ratio = \"1/0\"")),
                      Catch::Contains("joints[3].gear_ratio") && Catch::Contains("valid: (0, 10000]"));
    // The passive contact has no motor: either key there is refused, at its line.
    for (const std::string key : {"rotor_inertia = 3.32e-4", "gear_ratio = 50", "rotor_inertia = 0"}) {
      const std::string text = edited(rabbitText(), "name = \"contact\"", "name = \"contact\"\n" + key);
      CHECK_THROWS_WITH(parse(text), "bad.toml:" + test::lineOf(text, key) + ": joints[0]." + key.substr(0, key.find(' ')) +
                                         ": the stance contact is a passive pin without a motor; rotor_inertia and "
                                         "gear_ratio belong to actuated joints");
    }
    // Given, they are read; the reflected inertia is gear_ratio^2 rotor_inertia.
    const RobotDescription r = parse(edited("name = \"stance_knee\"", "name = \"stance_knee\"\n"
                                                                       "rotor_inertia = \"3.32e-4\"\ngear_ratio = 50"));
    CHECK(r.joints[3].rotor_inertia_kgm2 == 3.32e-4);
    CHECK(r.joints[3].gear_ratio == 50.0);
    CHECK(r.joints[3].reflectedInertia_kgm2() == 2500.0 * 3.32e-4);
    const RobotDescription ratio_only = parse(edited("name = \"stance_knee\"", "name = \"stance_knee\"\ngear_ratio = 50"));
    CHECK(ratio_only.joints[3].reflectedInertia_kgm2() == 0.0);  // a gear alone has no rotor to reflect
  }
  SECTION("one contact must be the root of the tree") {
    CHECK_THROWS_WITH(parse(edited("link = \"right_toe\"\nat = \\[0, 0\\]", "link = \"right_toe\"\nat = [0.01, 0]")),
                      Catch::Contains("bad.toml:") && Catch::Contains(": contacts: one leg's contact must be the root") &&
                          Catch::Contains("right_toe"));
    CHECK_THROWS_WITH(parse(edited("link = \"right_toe\"", "link = \"right_foot\"")),
                      Catch::Contains(": contacts: ") && Catch::Contains("root"));
    CHECK_THROWS_WITH(parse(editBlock(shippedText(), "[contacts.left]")),
                      Catch::Contains("contacts.left") && Catch::Contains("missing"));
    CHECK_THROWS_WITH(parse(edited("\\[contacts\\.right\\]", "[contacts.rite]")),
                      Catch::Contains("contacts.rite") && Catch::Contains("unknown key"));
  }
  SECTION("legs that are not mirror images are refused, naming the link") {
    // One left link's length, nominal mass or inertia changed.
    CHECK_THROWS_WITH(parse(editBlock(shippedText(), "[links.left_thigh]", "length = 0\\.431", "length = 0.43")),
                      Catch::Contains("bad.toml") && Catch::Contains("links.left_thigh.length") &&
                          Catch::Contains("mirror image") && Catch::Contains("right_thigh"));
    CHECK_THROWS_WITH(parse(editBlock(shippedText(), "[links.left_leg]", "mass_nominal = 4\\.550", "mass_nominal = 4.6")),
                      Catch::Contains("links.left_leg.mass_nominal") && Catch::Contains("mirror image"));
    CHECK_THROWS_WITH(parse(editBlock(shippedText(), "[links.left_toe]", "inertia = \"1/6000\"", "inertia = \"1/5000\"")),
                      Catch::Contains("links.left_toe.inertia") && Catch::Contains("mirror image"));
    // One left link's centre of mass moved, along its axis or off it.
    CHECK_THROWS_WITH(parse(edited("com = \\[\"0\\.502 - 0\\.267\", 0\\]", "com = [\"0.502 - 0.26\", 0]")),
                      Catch::Contains("bad.toml") && Catch::Contains("mirror.links") &&
                          Catch::Contains("centre of mass of link left_leg"));
    CHECK_THROWS_WITH(parse(edited("com = \\[\"0\\.431 - 0\\.247\", 0\\]", "com = [\"0.431 - 0.247\", 0.01]")),
                      Catch::Contains("mirror.links") && Catch::Contains("centre of mass of link left_thigh"));
    // A left joint attached elsewhere on its parent (the swing knee on the left thigh): that
    // thigh's centre of mass is then elsewhere relative to its two joints.
    CHECK_THROWS_WITH(parse(edited("(child = \"left_leg\"\n)at = \\[0\\.431, 0\\]", "$1at = [0.43, 0]")),
                      Catch::Contains("mirror.links") && Catch::Contains("left_thigh"));
    // The left contact point elsewhere on the toe.
    CHECK_THROWS_WITH(parse(edited("at = \\[0\\.1077, 0\\]\n\n", "at = [0.1, 0]\n\n")),
                      Catch::Contains("mirror.links") && Catch::Contains("moves by"));
    // RABBIT: a femur's centre of mass.
    CHECK_THROWS_WITH(parse(edited(rabbitText(), "com = \\[0\\.11, 0\\]", "com = [0.12, 0]")),
                      Catch::Contains("mirror.links") && Catch::Contains("left_femur"));
    CHECK_THROWS_WITH(parse(editBlock(rabbitText(), "[links.left_tibia]", "length = 0\\.4", "length = 0.41")),
                      Catch::Contains("links.left_tibia.length") && Catch::Contains("right_tibia"));
    // Actual masses and friction may differ between the legs.
    CHECK_NOTHROW(parse(edited("mass_actual = 9.10", "mass_actual = 3.0")));
    CHECK_NOTHROW(parse(edited("name = \"swing_knee\"", "name = \"swing_knee\"\nviscous_actual = 0.7")));
  }
  SECTION("a centre of mass off the axis mirrors to the opposite side of the reversed link") {
    const std::string right_off = edited("com = \\[0\\.267, 0\\]", "com = [0.267, 0.01]");
    CHECK_NOTHROW(parse(edited(right_off, "com = \\[\"0\\.502 - 0\\.267\", 0\\]", "com = [\"0.502 - 0.267\", -0.01]")));
    CHECK_THROWS_WITH(parse(edited(right_off, "com = \\[\"0\\.502 - 0\\.267\", 0\\]", "com = [\"0.502 - 0.267\", 0.01]")),
                      Catch::Contains("mirror.links") && Catch::Contains("left_leg"));
    CHECK_THROWS_WITH(parse(right_off), Catch::Contains("mirror.links") && Catch::Contains("left_leg"));
    // The torso maps to itself without turning round: its centre of mass may lie off its axis.
    CHECK_NOTHROW(parse(edited("com = \\[0\\.280, 0\\]", "com = [0.280, 0.02]")));
  }
  SECTION("a mirror map that does not pair the legs in order") {
    CHECK_THROWS_WITH(parse(edited("\\[\"right_toe\", \"left_toe\"\\], \\[\"right_foot\", \"left_foot\"\\]",
                                   "[\"right_toe\", \"left_foot\"], [\"right_foot\", \"left_toe\"]")),
                      Catch::Contains("bad.toml") && Catch::Contains("mirror"));
    CHECK_THROWS_WITH(parse(edited("\\[\"right_foot\", \"left_foot\"\\]", "[\"right_foot\", \"left_toe\"]")),
                      Catch::Contains("mirror.links[1]") && Catch::Contains("one pair only"));
    CHECK_THROWS_WITH(parse(edited("\\[\"right_foot\", \"left_foot\"\\]", "[\"right_foot\", \"right_foot\"]")),
                      Catch::Contains("mirror.links[1]") && Catch::Contains("one pair only"));
    CHECK_THROWS_WITH(parse(edited("\\[\"right_foot\", \"left_foot\"\\]", "[\"right_foot\"]")),
                      Catch::Contains("mirror.links[1]") && Catch::Contains("pair of link names"));
    CHECK_THROWS_WITH(parse(edited("links = \\[\\[\"right_toe\"", "links = 3\nx = [[\"right_toe\"")),
                      Catch::Contains("mirror"));
    // Without the thigh pair the thighs are their own mirror images: not a mirror-image robot.
    CHECK_THROWS_WITH(parse(edited(",\n         \\[\"right_thigh\", \"left_thigh\"\\]", "")), Catch::Contains("mirror"));
  }
  SECTION("at most kMaxDof links") {
    const std::string sixteen = test::generatedBipedText(7, true);
    const RobotDescription r = parse(sixteen);
    CHECK(r.dof() == kMaxDof);
    CHECK(r.links[8].name == "head");
    CHECK(r.mirror[8] == 8);
    CHECK_THROWS_WITH(parse(test::generatedBipedText(8, false)),
                      Catch::Contains("bad.toml:") && Catch::Contains(": links: has 17 links") &&
                          Catch::Contains("at most 16"));
    CHECK_THROWS_WITH(parse(test::generatedBipedText(8, true)), Catch::Contains("18 links"));
  }
  SECTION("a standing posture with one angle per joint") {
    CHECK_THROWS_WITH(parse(edited("standing_posture = \\[1\\.92, ", "standing_posture = [")),
                      Catch::Contains("bad.toml") && Catch::Contains("standing_posture") && Catch::Contains("9 angles"));
    CHECK_THROWS_WITH(parse(edited("standing_posture = \\[1\\.92, ", "standing_posture = [true, ")),
                      Catch::Contains("standing_posture[0]"));
    CHECK(parse(edited("standing_posture = \\[1\\.92, ", "standing_posture = [\"1.9 + 0.02\", ")).standing_posture_rad[0] ==
          Approx(1.92).epsilon(1e-15));
    CHECK(parse(editBlock(shippedText(), "standing_posture")).standing_posture_rad.empty());  // optional
  }
  SECTION("a missing file") {
    CHECK_THROWS_WITH(loadRobotDescription("/nonexistent/robot.toml"), Catch::Contains("/nonexistent/robot.toml"));
  }
}

TEST_CASE("a file may describe the tree from the left leg: the reference stance is then Left") {
  // The nine-link file with the legs' names exchanged: the tree is read from the left toe tip.
  std::string text = replaceAll(shippedText(), "right_", "RIGHT_");
  text = replaceAll(text, "left_", "right_");
  text = replaceAll(text, "RIGHT_", "left_");
  text = edited(text, "\\[contacts\\.right\\]", "[contacts.RIGHT]");
  text = edited(text, "\\[contacts\\.left\\]", "[contacts.right]");
  text = edited(text, "\\[contacts\\.RIGHT\\]", "[contacts.left]");
  const RobotDescription swapped = parseRobotDescription(text, "swapped.toml");
  const RobotDescription original = loadRobotDescription(defaultRobotPath());
  CHECK(swapped.reference_stance == Stance::Left);
  CHECK(swapped.links[0].name == "left_toe");
  const ChainModel left = buildChainModel(swapped, Stance::Left);
  const ChainModel right = buildChainModel(swapped, Stance::Right);
  const ChainModel reference = buildChainModel(original, Stance::Right);
  for (int p = 0; p < 9; ++p) {
    CHECK(left.physical_link[p] == p);   // the file's own tree
    CHECK(right.physical_link[p] == 8 - p);  // its mirror image
    CHECK(swapped.links[right.physical_link[p]].name == original.links[p].name);
  }
  // The same geometry as the original's reference stance, and the same exchange.
  CHECK(left.com_along == reference.com_along);
  CHECK(left.exchange_map == reference.exchange_map);
  CHECK(left.exchange_offset_rad == reference.exchange_offset_rad);
  CHECK(right.com_along == reference.com_along);
}

TEST_CASE("a generated sixteen-link biped loads, and its stances are mirror images") {
  const RobotDescription r = parseRobotDescription(test::generatedBipedText(7, true), "generated.toml");
  REQUIRE(r.dof() == 16);
  CHECK(r.reference_stance == Stance::Right);
  const ChainModel right = buildChainModel(r, Stance::Right);
  const ChainModel left = buildChainModel(r, Stance::Left);
  CHECK(right.has_across);
  CHECK(left.n == 16);
  // The head is its own mirror image; the legs swap.
  CHECK(left.physical_link[8] == 8);
  CHECK(r.links[left.physical_link[0]].name == "left_1");
  CHECK(r.links[left.physical_link[15]].name == "right_1");
}

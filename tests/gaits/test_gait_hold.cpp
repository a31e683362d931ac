// The `hold` gait, for any robot: one single-support step holding a constant posture (by default
// the robot file's standing_posture), with exact zero derivatives and one angle per joint of the
// robot; a posture of another size is refused naming the robot file. And the planned patterns
// `steady` and `gather`, written for the nine-link robot's legs, refuse another robot (RABBIT),
// naming its file.
#include "gait_test_support.hpp"

#include "biped/support/parameters.hpp"
#include "biped/support/text_file.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <regex>
#include <sstream>

using namespace biped;
using namespace biped::gaits;

namespace {

VectorN standingPosture(const RobotDescription& robot) {
  return Eigen::Map<const Eigen::VectorXd>(robot.standing_posture_rad.data(),
                                           static_cast<Eigen::Index>(robot.standing_posture_rad.size()));
}

// The message of the ParameterError that creating the gait throws ("" if none).
std::string errorOf(const GaitRegistry& reg, const std::string& name, const std::map<std::string, std::string>& overrides) {
  try {
    reg.create(name, overrides);
  } catch (const ParameterError& e) {
    return e.what();
  }
  return "";
}

std::string listOf(const VectorN& q) {
  std::ostringstream os;
  os.precision(17);
  for (int j = 0; j < q.size(); ++j) os << (j ? "," : "") << q[j];
  return os.str();
}

// The torso's proximal joint (the hip) in each shipped robot's tree.
int hipJoint(const RobotDescription& robot) { return robot.name == "nine_link" ? 4 : 2; }

// A robot file's text with one substitution (the edit must apply).
RobotDescription editedRobot(const std::string& path, const std::string& pattern, const std::string& replacement,
                             const std::string& source) {
  const std::string text = readTextFile(path).value_or("");
  const std::string edited = std::regex_replace(text, std::regex(pattern), replacement);
  REQUIRE(edited != text);
  return parseRobotDescription(edited, source);
}

}  // namespace

TEST_CASE("hold: a constant reference at the robot file's standing posture, zero derivatives, size n") {
  for (const RobotDescription* robot : gait_test::shippedRobots()) {
    INFO(robot->name);
    const int n = robot->dof();
    const VectorN posture = standingPosture(*robot);
    REQUIRE(posture.size() == n);
    const auto gait = gait_test::registryFor(*robot).create("hold", {});
    CHECK(gait->stepCount() == 1);
    CHECK(gait->stepDuration(0) == 1.0);  // the default duration
    CHECK(gait->duration() == 1.0);
    CHECK(gait->stance(0) == Stance::Right);
    CHECK(gait->pivot(0) == Point2::Zero());
    for (double s : {0.0, 1e-4, 0.25, 0.5, 0.999, 1.0, 1.5, 20.0}) {  // past the end too: still held
      INFO("s = " << s);
      const GaitSample g = gait->sample(0, s);
      REQUIRE(g.q_d.size() == n);
      REQUIRE(g.qdot_d.size() == n);
      REQUIRE(g.qddot_d.size() == n);
      CHECK(g.q_d == posture);  // exactly: the default reads back as the file's numbers
      CHECK(g.qdot_d.cwiseAbs().maxCoeff() == 0.0);
      CHECK(g.qddot_d.cwiseAbs().maxCoeff() == 0.0);
      CHECK(g.stance == Stance::Right);
      CHECK(g.step == 0);
      CHECK(g.phase == std::min(1.0, s));
      const GaitSample at = gait->at(s);
      CHECK(at.q_d == posture);
      CHECK(at.step == 0);
    }
  }
  // The nine-link robot's standing posture is the paper's initial vector.
  CHECK((gait_test::registry().create("hold", {})->at(0.3).q_d - gait_test::paperInitialVector()).cwiseAbs().maxCoeff() ==
        0.0);
}

TEST_CASE("hold: posture, duration and stance parameters, the Cartesian points are the tree's") {
  for (const RobotDescription* robot : gait_test::shippedRobots()) {
    INFO(robot->name);
    const int n = robot->dof();
    // Another posture: the standing one with every joint moved a little.
    VectorN posture = standingPosture(*robot);
    for (int j = 0; j < n; ++j) posture[j] += 0.05 * std::sin(1.0 + j);
    for (const Stance stance : {Stance::Right, Stance::Left}) {
      const auto gait = gait_test::registryFor(*robot).create(
          "hold", {{"posture", listOf(posture)}, {"duration", "0.3"}, {"stance", stance == Stance::Right ? "right" : "left"}});
      CHECK(gait->duration() == 0.3);
      CHECK(gait->stance(0) == stance);
      const GaitSample g = gait->sample(0, 0.15);
      CHECK(g.stance == stance);
      CHECK(g.phase == Approx(0.5).epsilon(1e-15));
      CHECK((g.q_d - posture).cwiseAbs().maxCoeff() == 0.0);
      CHECK(g.qdot_d.isZero(0.0));
      CHECK(g.qddot_d.isZero(0.0));
      // The Cartesian sample: forward kinematics of the held posture in that stance's tree.
      const ChainModel chain = buildChainModel(*robot, stance);
      const Posture p = forwardKinematics(chain, posture);
      const int hip = hipJoint(*robot);
      const CartesianSample c = gait->cartesian(0, 0.15);
      CHECK(c.pivot == Point2::Zero());
      CHECK(c.stance_ankle == Point2::Zero());
      CHECK((c.hip - p.joint[hip]).norm() == 0.0);
      CHECK((c.hip - p.joint[hip + 1]).norm() < 1e-15);  // the swing hip: the same point
      CHECK((c.swing_toe_tip - p.swing_contact).norm() == 0.0);
      CHECK((c.swing_ankle - p.swing_contact).norm() == 0.0);
      CHECK(c.torso_angle == Approx(absoluteAngles(chain, posture)[hip]).epsilon(1e-15));
    }
    // At the standing posture both robots stand upright: the torso within 0.4 rad of vertical,
    // the hip above the stance contact.
    const CartesianSample standing = gait_test::registryFor(*robot).create("hold", {})->cartesian(0, 0.0);
    CHECK(std::abs(standing.torso_angle - M_PI / 2) < 0.4);
    CHECK(standing.hip.y() > 0.7);
  }
}

TEST_CASE("hold refuses a posture that is not one angle per joint of the robot, naming the robot file") {
  for (const RobotDescription* robot : gait_test::shippedRobots()) {
    INFO(robot->name);
    const int n = robot->dof();
    const GaitRegistry reg = gait_test::registryFor(*robot);
    const VectorN posture = standingPosture(*robot);
    const std::string names_robot = "robot '" + robot->name + "' (" + robot->source + ") has " + std::to_string(n) + " joints";
    for (const int size : {1, n - 1, n + 1, kMaxDof, kMaxDof + 1, 40}) {
      INFO(size << " angles");
      VectorN q = VectorN::Constant(std::min(size, kMaxDof), 0.1);
      std::string list = listOf(q);
      for (int extra = kMaxDof; extra < size; ++extra) list += ",0.1";  // beyond what a VectorN holds
      const std::string message = errorOf(reg, "hold", {{"posture", list}});
      CHECK_THAT(message, Catch::Contains("gait 'hold'") && Catch::Contains("posture has " + std::to_string(size) + " angles") &&
                              Catch::Contains(names_robot));
    }
    // The class itself checks too.
    CHECK_THROWS_AS(PostureHold(*robot, posture.head(n - 1), 1.0, Stance::Right), ParameterError);
    CHECK_THROWS_WITH(PostureHold(*robot, posture.head(n - 1), 1.0, Stance::Right),
                      Catch::Contains("posture has " + std::to_string(n - 1) + " angles") && Catch::Contains(names_robot));
    // The other parameters, by the parameter ranges.
    CHECK_THAT(errorOf(reg, "hold", {{"duration", "0"}}), Catch::Contains("duration"));
    CHECK_THAT(errorOf(reg, "hold", {{"stance", "both"}}), Catch::Contains("stance") && Catch::Contains("right, left"));
    CHECK_THAT(errorOf(reg, "hold", {{"posture", ""}}), Catch::Contains("posture"));
    CHECK(errorOf(reg, "hold", {{"posture", listOf(posture)}}).empty());
  }
}

TEST_CASE("hold without a standing posture in the robot file holds every joint at zero") {
  const RobotDescription robot = editedRobot(rabbitRobotPath(), "\nstanding_posture = [^\n]*\n", "\n", "<rabbit, no standing_posture>");
  REQUIRE(robot.standing_posture_rad.empty());
  const auto gait = gait_test::registryFor(robot).create("hold", {});
  const GaitSample g = gait->at(0.5);
  REQUIRE(g.q_d.size() == 5);
  CHECK(g.q_d.isZero(0.0));
  CHECK(g.qdot_d.isZero(0.0));
}

TEST_CASE("steady and gather refuse RABBIT, naming its robot file") {
  const RobotDescription& rabbit = gait_test::rabbit();
  const GaitRegistry reg = gait_test::registryFor(rabbit);
  // Registered (a registry offers the same names for every robot), refused when made.
  for (const std::string& name : gait_test::patterns()) {
    INFO(name);
    REQUIRE(reg.contains(name));
    const std::string message = errorOf(reg, name, {});
    CHECK_THAT(message, Catch::Contains("gait '" + name + "'") && Catch::Contains("nine-link robot") &&
                            Catch::Contains("robot 'rabbit' (" + rabbit.source + ")") &&
                            Catch::Contains("has 5 joints, not 9"));
    CHECK_THAT(message, Catch::Contains("rabbit.toml"));
  }
  CHECK_THROWS_AS(makeSteadyGait(rabbit, GaitSettings{}), ParameterError);
  CHECK_THROWS_WITH(makeGatherGait(rabbit, GaitSettings{}), Catch::Contains("gait 'gather'") && Catch::Contains(rabbit.source));
  CHECK_NOTHROW(requireNineLinkStructure(gait_test::robot(), "steady"));
  // Nine joints are not enough: the structure must be the nine-link robot's.
  const RobotDescription off_axis = editedRobot(defaultRobotPath(), "com = \\[0\\.280, 0\\]", "com = [0.280, 0.01]",
                                                "<nine_link, torso com off its axis>");
  CHECK_THROWS_WITH(gait_test::registryFor(off_axis).create("steady", {}),
                    Catch::Contains("gait 'steady'") && Catch::Contains("<nine_link, torso com off its axis>") &&
                        Catch::Contains("link 'torso''s centre of mass off its axis"));
  // The same numbers with the nine-link structure are planned as before.
  const RobotDescription renamed = editedRobot(defaultRobotPath(), "name = \"nine_link\"", "name = \"nine_link_copy\"",
                                               "<nine_link copy>");
  CHECK(gait_test::registryFor(renamed).create("steady", {})->stepCount() == gait_test::make("steady")->stepCount());
}

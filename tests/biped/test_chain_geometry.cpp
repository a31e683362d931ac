// Conventions: the paper's initial vector is the upright posture of docs/model.md's conventions,
// RABBIT stands straight at q0 = pi/2; the relabelling at a stance exchange (the mirror map's,
// against the old nine-link formula, and physically: no point moves); Simbody's mobilizer angles
// are the robot file's q; the angle map's structured products and the point Jacobians, for every
// shipped robot and for random trees.
#include "biped/dynamics/biped_dynamics.hpp"
#include "biped/model/chain_geometry.hpp"
#include "biped/plants/simbody_biped.hpp"
#include "biped/support/text_file.hpp"
#include "fixtures.hpp"
#include "robot_test_support.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <regex>

using namespace biped;

namespace {

constexpr double kPi = 3.14159265358979323846;

std::vector<RobotDescription> shippedRobots() {
  std::vector<RobotDescription> out;
  for (const std::string& path : test::shippedRobotPaths()) out.push_back(loadRobotDescription(path));
  return out;
}

// The shipped robots and the generated sixteen-link biped (a self-mirrored head off the path,
// centres of mass off the link axes).
std::vector<RobotDescription> mirrorImageRobots() {
  std::vector<RobotDescription> out = shippedRobots();
  out.push_back(parseRobotDescription(test::generatedBipedText(7, true), "generated_16"));
  return out;
}

// Tree position of each physical link in a chain.
std::array<int, kMaxDof> positionOf(const ChainModel& chain) {
  std::array<int, kMaxDof> pos{};
  for (int p = 0; p < chain.n; ++p) pos[chain.physical_link[p]] = p;
  return pos;
}

}  // namespace

TEST_CASE("the paper's initial vector is the upright posture of docs/model.md's conventions") {
  // docs/model.md, "Conventions", the table of the upright stance: joints 0..8 (4 and 5 are both
  // the hip), then the swing toe tip.
  const double table[10][2] = {{0.0000, 0.0000},   {-0.0368, 0.1012}, {-0.0868, 0.1012}, {-0.0872, 0.6032},
                               {-0.0876, 1.0342},  {-0.0876, 1.0342}, {-0.0872, 0.6032}, {-0.0868, 0.1012},
                               {-0.0368, 0.1012},  {0.0000, 0.0000}};
  const RobotDescription robot = loadRobotDescription(defaultRobotPath());
  for (Stance stance : {Stance::Right, Stance::Left}) {
    const ChainModel chain = buildChainModel(robot, stance);
    const Posture p = forwardKinematics(chain, test::paperInitialQ());
    REQUIRE(p.n == 9);
    for (int j = 0; j < 10; ++j) {
      INFO("point " << j);
      const Point2 point = j < 9 ? p.joint[j] : p.swing_contact;
      CHECK(std::abs(point.x() - table[j][0]) < 1e-3);
      CHECK(std::abs(point.y() - table[j][1]) < 1e-3);
    }
    // Each link ends where the next one along the chain starts; the torso ends at the head, its
    // length above the hip.
    for (int i = 0; i < 9; ++i) {
      INFO("link " << i);
      if (i == 4) {
        CHECK((p.end[4] - p.joint[4]).norm() == Approx(0.827).epsilon(1e-14));
        CHECK(p.end[4].y() > p.joint[4].y() + 0.8);
      } else {
        CHECK((p.end[i] - (i == 8 ? p.swing_contact : p.joint[i + 1])).norm() < 1e-15);
      }
    }
    CHECK(pointPosition(chain, chain.swing_contact, test::paperInitialQ()) == p.swing_contact);
  }
}

TEST_CASE("RABBIT stands straight at q = (pi/2, 0, 0, 0, 0)") {
  const RobotDescription robot = loadRobotDescription(rabbitRobotPath());
  VectorN q = VectorN::Zero(5);
  q[0] = kPi / 2;
  for (Stance stance : {Stance::Right, Stance::Left}) {
    const Posture p = forwardKinematics(buildChainModel(robot, stance), q);
    const double joint_y[5] = {0, 0.4, 0.8, 0.8, 0.4}, end_y[5] = {0.4, 0.8, 1.43, 0.4, 0};
    const double com_y[5] = {0.16, 0.69, 1.04, 0.69, 0.16};
    for (int i = 0; i < 5; ++i) {
      INFO(toString(stance) << " link " << i);
      CHECK((p.joint[i] - Point2(0, joint_y[i])).norm() < 1e-15);
      CHECK((p.end[i] - Point2(0, end_y[i])).norm() < 1e-15);
      CHECK((p.com[i] - Point2(0, com_y[i])).norm() < 1e-15);
    }
    CHECK(p.swing_contact.norm() < 1e-15);  // both feet on the ground point
  }
}

TEST_CASE("Simbody's bodies sit where the closed-form kinematics puts them") {
  // Checks the mobilizer frame choices: each Pin angle is the file's q_i.
  std::mt19937 rng(7);
  for (const RobotDescription& robot : mirrorImageRobots()) {
    for (Stance stance : {Stance::Right, Stance::Left}) {
      INFO(robot.name << ", " << toString(stance));
      SimbodyBiped model(robot, stance, {0, 0});
      const ChainModel& chain = model.dynamics().chain();
      for (int trial = 0; trial < 10; ++trial) {
        const test::RobotState x = test::randomState(robot, rng, 0.8);
        SimTK::State s = model.makeState(x.q, x.qdot);
        model.system().realize(s, SimTK::Stage::Velocity);
        const Posture p = model.dynamics().posture(x.q);
        const VectorN phi = absoluteAngles(chain, x.q);
        const VectorN w = angleMapTimes(chain, x.qdot);
        for (int i = 0; i < chain.n; ++i) {
          const auto& body = model.matter().getMobilizedBody(SimTK::MobilizedBodyIndex(i + 1));
          const SimTK::Vec3 origin = body.getBodyOriginLocation(s);
          CHECK((Point2(origin[0], origin[1]) - p.joint[i]).norm() < 1e-12);
          const SimTK::Vec3 com = body.findMassCenterLocationInGround(s);
          CHECK((Point2(com[0], com[1]) - p.com[i]).norm() < 1e-12);
          const SimTK::Vec3 x_axis = body.getBodyRotation(s).x();
          CHECK(std::abs(wrapAngle(std::atan2(x_axis[1], x_axis[0]) - phi[i])) < 1e-12);
          CHECK(std::abs(body.getBodyAngularVelocity(s)[2] - w[i]) < 1e-12);
        }
      }
    }
  }
}

TEST_CASE("stance exchange of held torques: the same power in both labellings, each joint keeps its torque") {
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> u(-100.0, 100.0);
  for (const RobotDescription& robot : mirrorImageRobots()) {
    const ChainModel chains[2] = {buildChainModel(robot, Stance::Right), buildChainModel(robot, Stance::Left)};
    for (int trial = 0; trial < 20; ++trial) {
      INFO(robot.name << ", trial " << trial);
      const test::RobotState x = test::randomState(robot, rng, 0.6, 3.0);
      const ChainModel& before = chains[trial % 2];
      const ChainModel& after = chains[1 - trial % 2];
      VectorN tau(robot.dof());
      for (int j = 0; j < robot.dof(); ++j) tau[j] = u(rng);
      VectorN q1, qd1, tau1, tau2;
      exchangeStance(before, x.q, x.qdot, q1, qd1);
      exchangeStanceTorque(before, tau, tau1);
      exchangeStanceTorque(after, tau1, tau2);
      CHECK(tau1[0] == 0.0);  // the new pivot carries no moment
      // The actuators' power: the old pivot's moment (tau_0) ends with its contact.
      const double power = tau.tail(robot.dof() - 1).dot(x.qdot.tail(robot.dof() - 1));
      CHECK(tau1.dot(qd1) == Approx(power).epsilon(1e-12).margin(1e-9));
      CHECK((tau2.tail(robot.dof() - 1) - tau.tail(robot.dof() - 1)).cwiseAbs().maxCoeff() < 1e-11);
      // Relative joint angles (every shipped robot): the same torques on other labels, up to sign.
      std::vector<double> magnitudes_before, magnitudes_after;
      for (int j = 1; j < robot.dof(); ++j) {
        magnitudes_before.push_back(std::abs(tau[j]));
        magnitudes_after.push_back(std::abs(tau1[j]));
      }
      std::sort(magnitudes_before.begin(), magnitudes_before.end());
      std::sort(magnitudes_after.begin(), magnitudes_after.end());
      for (std::size_t j = 0; j < magnitudes_before.size(); ++j)
        CHECK(magnitudes_after[j] == Approx(magnitudes_before[j]).epsilon(1e-12));
    }
  }
}

TEST_CASE("stance exchange: twice is the identity, and no physical point moves") {
  std::mt19937 rng(11);
  for (const RobotDescription& robot : mirrorImageRobots()) {
    const ChainModel chains[2] = {buildChainModel(robot, Stance::Right), buildChainModel(robot, Stance::Left)};
    double worst_point = 0, worst_velocity = 0, worst_twice = 0;
    for (int trial = 0; trial < 50; ++trial) {
      const test::RobotState x = test::randomState(robot, rng, 0.6, 3.0);
      const Stance old_stance = trial % 2 ? Stance::Left : Stance::Right;
      const ChainModel& before_chain = chains[old_stance == Stance::Right ? 0 : 1];
      const ChainModel& after_chain = chains[old_stance == Stance::Right ? 1 : 0];
      INFO(robot.name << ", from " << toString(old_stance) << ", trial " << trial);
      VectorN q1, qd1, q2, qd2;
      exchangeStance(before_chain, x.q, x.qdot, q1, qd1);
      exchangeStance(after_chain, q1, qd1, q2, qd2);
      REQUIRE(q1.size() == robot.dof());
      CHECK(std::abs(q1[0]) <= kPi);  // wrapped
      // Twice: the identity (q0 is wrapped, so mod 2 pi).
      worst_twice = std::max(worst_twice, std::abs(wrapAngle(q2[0] - x.q[0])));
      worst_twice = std::max(worst_twice, (q2 - x.q).tail(robot.dof() - 1).cwiseAbs().maxCoeff());
      worst_twice = std::max(worst_twice, (qd2 - x.qdot).cwiseAbs().maxCoeff());

      // The new tree, shifted by the old swing contact (the new pivot in the old frame), puts
      // every physical link where the old one had it.
      const Posture before = forwardKinematics(before_chain, x.q);
      const Posture after = forwardKinematics(after_chain, q1);
      const Point2 shift = before.swing_contact;
      const std::array<int, kMaxDof> old_position = positionOf(before_chain);
      const VectorN phi_before = absoluteAngles(before_chain, x.q), phi_after = absoluteAngles(after_chain, q1);
      const VectorN w_before = angleMapTimes(before_chain, x.qdot), w_after = angleMapTimes(after_chain, qd1);
      const Point2 v_pivot = pointJacobian(before_chain, before_chain.swing_contact, x.q) * x.qdot;
      for (int p = 0; p < robot.dof(); ++p) {
        const int link = after_chain.physical_link[p];
        const int o = old_position[link];
        INFO("link " << robot.links[link].name);
        worst_point = std::max(worst_point, (after.com[p] + shift - before.com[o]).norm());
        // Its two ends, in the same or the other order (a link on the path turns round).
        const double same = std::max((after.joint[p] + shift - before.joint[o]).norm(),
                                     (after.end[p] + shift - before.end[o]).norm());
        const double turned = std::max((after.joint[p] + shift - before.end[o]).norm(),
                                       (after.end[p] + shift - before.joint[o]).norm());
        worst_point = std::max(worst_point, std::min(same, turned));
        // Its direction: the same, or turned by pi with it.
        const double turn = std::abs(wrapAngle(phi_after[p] - phi_before[o]));
        CHECK(std::min(turn, kPi - turn) < 1e-12);
        CHECK((turn > kPi / 2) == (turned < same));
        // Velocities are relative to the new pivot: v_new = v_old - v_old(old swing contact).
        const Point2 v_old = pointJacobian(before_chain, before_chain.com(o), x.q) * x.qdot;
        const Point2 v_new = pointJacobian(after_chain, after_chain.com(p), q1) * qd1;
        worst_velocity = std::max(worst_velocity, (v_new + v_pivot - v_old).norm());
        worst_velocity = std::max(worst_velocity, std::abs(w_after[p] - w_before[o]));
      }
      // The old pivot is the new swing contact.
      worst_point = std::max(worst_point, (after.swing_contact + shift).norm());
    }
    INFO(robot.name << ": worst point " << worst_point << " m, velocity " << worst_velocity << ", twice " << worst_twice);
    CHECK(worst_point < 1e-12);
    CHECK(worst_velocity < 1e-10);
    CHECK(worst_twice < 1e-12);
  }
}

TEST_CASE("the mirror map's stance exchange is the old nine-link relabelling") {
  // Before robots were data the exchange was hard-coded (docs/model.md, "Conventions"): with phi_9
  // the direction of the swing toe link,
  //   q' = (wrap(phi_9 + pi), q8, q7, -q6, -q5, -q4, -q3, q2, q1),
  //   qdot' = (phidot_9, qdot8, qdot7, -qdot6, -qdot5, -qdot4, -qdot3, qdot2, qdot1).
  // The joint angles are relabelled, so exactly; q'_0 and qdot'_0 are sums of nine terms, equal
  // up to the rounding of the sum: 1e-15 of the terms' size.
  const RobotDescription robot = loadRobotDescription(defaultRobotPath());
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double sign[9] = {1, 1, 1, -1, -1, -1, -1, 1, 1};
  const double a9[9] = {1, -1, -1, 1, 1, 1, 1, 1, 1};  // row 8 of the old angle map
  double worst_q0 = 0, worst_qdot0 = 0, worst_q0_absolute = 0, worst_qdot0_absolute = 0, worst_phi = 0;
  for (Stance stance : {Stance::Right, Stance::Left}) {
    const ChainModel chain = buildChainModel(robot, stance);
    for (int trial = 0; trial < 200; ++trial) {
      VectorN q = test::paperInitialQ(), qdot(9);
      for (int i = 0; i < 9; ++i) {
        q[i] += (trial < 100 ? 0.6 : 3.0) * u(rng);  // near the upright posture, then anywhere
        qdot[i] = 4.0 * u(rng);
      }
      double phi9_literal = -kPi, phi9_dot_literal = 0, q_size = kPi, qdot_size = 0;
      for (int k = 0; k < 9; ++k) {
        phi9_literal += a9[k] * q[k];
        phi9_dot_literal += a9[k] * qdot[k];
        q_size += std::abs(q[k]);
        qdot_size += std::abs(qdot[k]);
      }
      const double phi9 = absoluteAngles(chain, q)[8];
      const double phi9_dot = angleMapTimes(chain, qdot)[8];
      worst_phi = std::max({worst_phi, std::abs(phi9 - phi9_literal) / q_size,
                            std::abs(phi9_dot - phi9_dot_literal) / std::max(1.0, qdot_size)});
      VectorN expected_q(9), expected_qdot(9);
      expected_q[0] = wrapAngle(phi9 + kPi);
      expected_qdot[0] = phi9_dot;
      for (int j = 1; j < 9; ++j) {
        expected_q[j] = sign[j] * q[9 - j];
        expected_qdot[j] = sign[j] * qdot[9 - j];
      }
      VectorN q_new, qdot_new;
      exchangeStance(chain, q, qdot, q_new, qdot_new);
      INFO(toString(stance) << " trial " << trial);
      const double e_q0 = std::abs(wrapAngle(q_new[0] - expected_q[0]));
      const double e_qdot0 = std::abs(qdot_new[0] - expected_qdot[0]);
      worst_q0_absolute = std::max(worst_q0_absolute, e_q0);
      worst_qdot0_absolute = std::max(worst_qdot0_absolute, e_qdot0);
      worst_q0 = std::max(worst_q0, e_q0 / q_size);
      worst_qdot0 = std::max(worst_qdot0, e_qdot0 / std::max(1.0, qdot_size));
      CHECK((q_new - expected_q).tail(8).cwiseAbs().maxCoeff() == 0.0);
      CHECK((qdot_new - expected_qdot).tail(8).cwiseAbs().maxCoeff() == 0.0);
    }
    // A pure relabelling of the joint angles: no constant part in rows 1..8.
    for (int p = 1; p < 9; ++p) CHECK(chain.exchange_offset_rad[p] == 0.0);
  }
  INFO("worst |q'_0 - old q'_0| " << worst_q0_absolute << " rad (" << worst_q0 << " of the terms), |qdot'_0 - old| "
                                  << worst_qdot0_absolute << " rad/s (" << worst_qdot0
                                  << "); phi_9 against the literal sum " << worst_phi);
  CHECK(worst_q0 <= 1e-15);
  CHECK(worst_qdot0 <= 1e-15);
  CHECK(worst_phi <= 1e-15);
}

TEST_CASE("the structured products with the angle map equal the dense ones") {
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  std::vector<RobotDescription> robots = mirrorImageRobots();
  for (int k = 0; k < 20; ++k) robots.push_back(test::randomTree(rng, std::uniform_int_distribution<int>(2, 12)(rng)));
  robots.push_back(test::randomTree(rng, kMaxDof));
  for (const RobotDescription& robot : robots) {
    const int n = robot.dof();
    const MatrixN a = test::denseAngleMap(robot);
    for (Stance stance : {Stance::Right, Stance::Left}) {
      if (robot.name == "random_tree" && stance == Stance::Left) continue;  // one stance only
      INFO(robot.name << " (" << n << " links), " << toString(stance));
      const ChainModel chain = buildChainModel(robot, stance);
      CHECK(angleMap(chain) == a);
      VectorN x(n), v(n);
      MatrixN m(n, n);
      for (int i = 0; i < n; ++i) {
        x[i] = u(rng);
        v[i] = u(rng);
        for (int j = 0; j < n; ++j) m(i, j) = u(rng);
      }
      CHECK(test::relativeError(angleMapTimes(chain, x), VectorN(a * x)) < 1e-14);
      CHECK(test::relativeError(angleMapTransposeTimes(chain, v), VectorN(a.transpose() * v)) < 1e-14);
      MatrixN congruence;
      angleMapCongruence(chain, m, congruence);
      CHECK(test::relativeError(congruence, MatrixN(a.transpose() * m * a)) < 1e-14);
      // phi = A q + b with b the sum of the offsets down the tree.
      VectorN b(n);
      for (int i = 0; i < n; ++i) {
        b[i] = 0.0;
        for (int k = i; k >= 0; k = robot.joints[k].parent) b[i] += robot.joints[k].offset_rad;
      }
      CHECK(test::relativeError(absoluteAngles(chain, x), VectorN(a * x + b)) < 1e-14);
    }
  }
}

TEST_CASE("point Jacobians and bias accelerations are the derivatives of the point positions") {
  std::mt19937 rng(23);
  std::vector<RobotDescription> robots = mirrorImageRobots();
  for (int k = 0; k < 10; ++k) robots.push_back(test::randomTree(rng, std::uniform_int_distribution<int>(2, 12)(rng)));
  for (const RobotDescription& robot : robots) {
    const ChainModel chain = buildChainModel(robot, Stance::Right);
    const int n = chain.n;
    for (int trial = 0; trial < 3; ++trial) {
      const test::RobotState x = test::randomState(robot, rng, 1.0);
      std::vector<PointCoefficients> points = {chain.swing_contact};
      for (int i = 0; i < n; ++i) {
        points.push_back(chain.com(i));
        points.push_back(chain.joint(i));
        points.push_back(chain.end(i));
      }
      const Posture posture = forwardKinematics(chain, x.q);
      for (std::size_t k = 0; k < points.size(); ++k) {
        INFO(robot.name << " point " << k);
        const PointCoefficients& point = points[k];
        // Forward kinematics reports the same points.
        const Point2 position = pointPosition(chain, point, x.q);
        const Point2 reported = k == 0 ? posture.swing_contact
                                : (k - 1) % 3 == 0 ? posture.com[(k - 1) / 3]
                                : (k - 1) % 3 == 1 ? posture.joint[(k - 1) / 3]
                                                   : posture.end[(k - 1) / 3];
        CHECK((position - reported).norm() < 1e-14);
        // J by central differences, column by column; J qdot along the motion.
        const Jacobian2N j = pointJacobian(chain, point, x.q);
        const double h = 1e-6;
        for (int c = 0; c < n; ++c) {
          VectorN plus = x.q, minus = x.q;
          plus[c] += h;
          minus[c] -= h;
          const Point2 column = (pointPosition(chain, point, plus) - pointPosition(chain, point, minus)) / (2 * h);
          CHECK((column - j.col(c)).norm() < 1e-8);
        }
        // (d/dt J) qdot = d/dt (J(q + t qdot) qdot) at t = 0.
        const Point2 bias = pointBiasAcceleration(chain, point, x.q, x.qdot);
        const Point2 fd = (pointJacobian(chain, point, VectorN(x.q + h * x.qdot)) * x.qdot -
                           pointJacobian(chain, point, VectorN(x.q - h * x.qdot)) * x.qdot) / (2 * h);
        CHECK((bias - fd).norm() < 1e-6 * std::max(1.0, fd.norm()));
      }
    }
  }
}

// Joint 0 takes a sign and an offset like every joint (phi_0 = sign_0 q0 + offset_0): a
// convention for q0 only, which changes no geometry, so the nine-link file with one must still
// load and exchange its stances without moving a point (exchangeStance: q'_0 = sign_0 (phi'_0 -
// offset_0)).
TEST_CASE("a sign or offset on the contact joint is only a convention for q0") {
  const std::string text = readTextFile(defaultRobotPath()).value();
  for (const std::string convention : {"offset = 0.3", "sign = -1", "sign = -1\noffset = \"_pi/2\""}) {
    INFO(convention);
    const std::string changed = std::regex_replace(text, std::regex("child = \"right_toe\"\n"),
                                                   "child = \"right_toe\"\n" + convention + "\n",
                                                   std::regex_constants::format_first_only);
    REQUIRE(changed != text);
    CHECK_NOTHROW(parseRobotDescription(changed, "contact_convention.toml"));
  }
}

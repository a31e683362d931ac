// Robots for the biped library's tests: the shipped robot files (every structural check runs on
// each of them), a generated mirror-image biped of any size as robot-file text, and random planar
// trees built in code, with postures and states to evaluate them at.
#pragma once

#include "biped/model/chain_geometry.hpp"
#include "biped/model/robot_description.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace biped::test {

// Every robot file shipped in biped/robots/ (sorted), so that a new robot file is checked too.
inline std::vector<std::string> shippedRobotPaths() {
  std::vector<std::string> out;
  for (const auto& entry : std::filesystem::directory_iterator(std::string(BIPED_SOURCE_DIR) + "/biped/robots"))
    if (entry.path().extension() == ".toml") out.push_back(entry.path().string());
  std::sort(out.begin(), out.end());
  return out;
}

// A generic single-support posture of a robot: the paper's initial vector for the nine-link
// robot, a bent-knee walking posture for RABBIT; for another robot its file's standing posture,
// or else the upright one of a generated biped (q0 = pi/2, every other joint 0), plus a little of
// every coordinate so that no term vanishes.
inline VectorN referencePosture(const RobotDescription& robot) {
  const int n = robot.dof();
  VectorN q(n);
  if (robot.name == "nine_link" && n == 9) {
    q << 1.92, 1.92, 1.57, 0, 0, 0, 0, 1.57, 1.92;
    return q;
  }
  if (robot.name == "rabbit" && n == 5) {
    q << 1.40, 0.35, -0.20, 0.45, -0.50;
    return q;
  }
  for (int i = 0; i < n; ++i) q[i] = 0.15 * std::sin(1.3 * i + 0.4);
  if (static_cast<int>(robot.standing_posture_rad.size()) == n) {
    for (int i = 0; i < n; ++i) q[i] += robot.standing_posture_rad[i];
  } else {
    q[0] += 1.5707963267948966;
  }
  return q;
}

struct RobotState {
  VectorN q, qdot;
};

// The reference posture plus uniform noise of `spread` rad on each coordinate, and joint rates
// uniform in +-rate rad/s; q0 is kept in (-pi, pi].
inline RobotState randomState(const RobotDescription& robot, std::mt19937& rng, double spread = 0.4,
                              double rate = 2.0) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int n = robot.dof();
  RobotState s{referencePosture(robot), VectorN(n)};
  for (int i = 0; i < n; ++i) {
    s.q[i] += spread * u(rng);
    s.qdot[i] = rate * u(rng);
  }
  s.q[0] = wrapAngle(s.q[0]);
  return s;
}

// The text of a robot file for a planar biped whose legs have `leg_links` links each
// (right_1 at the contact ... right_k at the hip, mirrored by left_1 ... left_k), a torso, and,
// with `head`, a link hung off-axis on the torso's distal end (its own mirror image, off the
// path between the contacts). The stance leg's centres of mass lie off the link axes by
// +0.004 j m, the swing leg's by the mirror amount -0.004 j m, and the torso's off its axis too,
// so the mirror check and the across terms both have work to do. The leg joints and hips have
// drives whose rotors differ between the legs (like the actual masses), so the other stance's
// tree must find each at its physical joint; the neck has none. 2 leg_links + 1 + head links.
inline std::string generatedBipedText(int leg_links, bool head) {
  std::ostringstream os;
  os.precision(17);
  os << "name = \"generated_" << leg_links << "\"\ngravity = 9.81\n";
  const auto length = [](int j) { return 0.08 + 0.03 * j; };
  const auto along = [&](int j) { return length(j) * (0.3 + 0.04 * j); };  // from the foot-side end
  const auto across = [](int j) { return 0.004 * j; };
  const auto mass = [](int j) { return 0.5 + 0.7 * j; };
  const auto inertia = [](int j) { return 0.002 + 0.003 * j; };
  // The drive of the joint at the upper end of leg link j - 1 (j = leg_links + 1: the hip).
  const auto drive = [](int j, bool right) {
    std::ostringstream d;
    d.precision(17);
    d << "rotor_inertia = " << (right ? 1e-4 : 1.3e-4) * j << "\ngear_ratio = 30\n";
    return d.str();
  };
  for (int j = 1; j <= leg_links; ++j)
    os << "[links.right_" << j << "]\nmass_nominal = " << mass(j) << "\nmass_actual = " << 1.1 * mass(j)
       << "\nlength = " << length(j) << "\ncom = [" << along(j) << ", " << across(j) << "]\ninertia = " << inertia(j)
       << "\n";
  os << "[links.torso]\nmass_nominal = 20\nmass_actual = 22\nlength = 0.7\ncom = [0.3, 0.02]\ninertia = 1.1\n";
  if (head) os << "[links.head]\nmass_nominal = 3\nmass_actual = 3\nlength = 0.2\ncom = [0.1, -0.01]\ninertia = 0.05\n";
  for (int j = leg_links; j >= 1; --j)
    os << "[links.left_" << j << "]\nmass_nominal = " << mass(j) << "\nmass_actual = " << 1.2 * mass(j)
       << "\nlength = " << length(j) << "\ncom = [" << length(j) - along(j) << ", " << -across(j)
       << "]\ninertia = " << inertia(j) << "\n";
  os << "[[joints]]\nname = \"contact\"\nparent = \"ground\"\nchild = \"right_1\"\nactuated = false\n";
  for (int j = 2; j <= leg_links; ++j)
    os << "[[joints]]\nname = \"stance_" << j << "\"\nparent = \"right_" << j - 1 << "\"\nchild = \"right_" << j
       << "\"\nat = [" << length(j - 1) << ", 0]\n" << drive(j, true);
  os << "[[joints]]\nname = \"stance_hip\"\nparent = \"right_" << leg_links << "\"\nchild = \"torso\"\nat = ["
     << length(leg_links) << ", 0]\n" << drive(leg_links + 1, true);
  if (head) os << "[[joints]]\nname = \"neck\"\nparent = \"torso\"\nchild = \"head\"\nat = [0.7, 0.03]\n";
  os << "[[joints]]\nname = \"swing_hip\"\nparent = \"torso\"\nchild = \"left_" << leg_links
     << "\"\nat = [0, 0]\noffset = \"-_pi\"\n" << drive(leg_links + 1, false);
  for (int j = leg_links - 1; j >= 1; --j)
    os << "[[joints]]\nname = \"swing_" << j << "\"\nparent = \"left_" << j + 1 << "\"\nchild = \"left_" << j
       << "\"\nat = [" << length(j + 1) << ", 0]\n" << drive(j + 1, false);
  os << "[contacts.right]\nlink = \"right_1\"\nat = [0, 0]\n";
  os << "[contacts.left]\nlink = \"left_1\"\nat = [" << length(1) << ", 0]\n";
  os << "[mirror]\nlinks = [";
  for (int j = 1; j <= leg_links; ++j) os << (j > 1 ? ", " : "") << "[\"right_" << j << "\", \"left_" << j << "\"]";
  os << "]\n";
  return os.str();
}

// A random planar tree built in code (no file): `links` links, each hung on a random earlier
// link at a random point of its frame (off the parent's axis too), random sign and offset on
// every joint (joint 0's included), centres of mass off the link axes, the right contact at the
// root and the left one anywhere; a drive on every actuated joint (reflected rotor inertias 0.01 to
// 0.48 kg m^2), set from the joint's index so that the random stream, and so every tree, is the
// one drawn before the drives existed. Its mirror map is the identity: only the reference stance
// (Right) is meaningful.
inline RobotDescription randomTree(std::mt19937& rng, int links) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const auto between = [&](double lo, double hi) { return lo + (hi - lo) * u(rng); };
  const auto nonzero = [&](double magnitude) {  // +-[0.2, 1] * magnitude: never on the axis
    return (u(rng) < 0.5 ? -1.0 : 1.0) * between(0.2, 1.0) * magnitude;
  };
  RobotDescription r;
  r.source = "<random tree>";
  r.name = "random_tree";
  r.gravity_mps2 = 9.81;
  for (int i = 0; i < links; ++i) {
    LinkData l;
    l.name = "link_" + std::to_string(i);
    l.mass_nominal_kg = between(0.3, 12.0);
    l.mass_actual_kg = TimeExpression(l.mass_nominal_kg);
    l.length_m = between(0.05, 0.9);
    l.com_m = Point2(between(-0.3, 1.2) * l.length_m, nonzero(0.3 * l.length_m));
    l.inertia_kgm2 = between(0.001, 1.5);
    r.links.push_back(l);
    JointData j;
    j.name = "joint_" + std::to_string(i);
    j.parent = i == 0 ? -1 : std::uniform_int_distribution<int>(0, i - 1)(rng);
    if (i > 0) {
      const double parent_length = r.links[j.parent].length_m;
      j.attach_m = Point2(between(-0.2, 1.2) * parent_length, between(-0.4, 0.4) * parent_length);
    }
    j.sign = u(rng) < 0.5 ? -1.0 : 1.0;
    j.offset_rad = between(-3.14, 3.14);
    j.actuated = i != 0;
    if (j.actuated) {
      j.rotor_inertia_kgm2 = 1e-4 * (1 + i % 3);
      j.gear_ratio = 10.0 * (1 + i % 4);
    }
    r.joints.push_back(j);
    r.mirror.push_back(i);
  }
  r.contacts[0] = ContactData{0, Point2::Zero()};
  const int left = std::uniform_int_distribution<int>(0, links - 1)(rng);
  r.contacts[1] = ContactData{left, Point2(between(-0.2, 1.2) * r.links[left].length_m, nonzero(0.2))};
  r.reference_stance = Stance::Right;
  return r;
}

// The angle map A of phi = A q + b written out from the description alone: A(i, j) = sign_j
// when joint j's child is link i or one of its ancestors (for checking chain_geometry's).
inline MatrixN denseAngleMap(const RobotDescription& robot) {
  const int n = robot.dof();
  MatrixN a = MatrixN::Zero(n, n);
  for (int i = 0; i < n; ++i)
    for (int k = i; k >= 0; k = robot.joints[k].parent) a(i, k) = robot.joints[k].sign;
  return a;
}

}  // namespace biped::test

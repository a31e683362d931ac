// The robot as data: its structure (links, joints, contact points, the left/right mirror) and
// its numbers (nominal and actual link data, friction, the drives' rotor inertias, the external
// disturbance, the policy for unphysical actual masses), read from a TOML file (biped/robots/*.toml, docs/robot-file.md).
//
// The file describes the single-support tree of the reference stance: a pin at that leg's
// contact point (joint 0) carries the root link, and every further joint hangs a child link on a
// parent link. Coordinate i is the angle of joint i, with the file's angle convention
//   phi_child = phi_parent + sign_i q_i + offset_i      (phi: absolute link direction).
// The other stance is the mirror image: the same tree with each link replaced by its mirror
// (biped/model/chain_geometry.hpp). Only the numbers of the physical links and joints (actual
// masses, friction, rotors) may differ between the legs.
//
// The loader is strict: an unknown key, a missing link, a value of the wrong type, a length or
// inertia that is not positive, a tree that is not a tree, legs that are not mirror images, or an
// expression that does not parse is a RobotFileError "FILE:LINE: KEY.PATH: message" saying what
// is valid (the reading layer's form, biped/support/toml_reader.hpp).
#pragma once

#include "biped/model/types.hpp"
#include "biped/support/time_expression.hpp"

#include <array>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace biped {

// One rigid link. Its frame: origin at its proximal joint in the reference stance's tree, x axis
// towards its distal point.
struct LinkData {
  std::string name;
  double mass_nominal_kg = 0.0;
  TimeExpression mass_actual_kg;  // may depend on t
  double length_m = 0.0;          // proximal joint to distal point, along x
  Point2 com_m = Point2::Zero();  // centre of mass in the link frame
  double inertia_kgm2 = 0.0;      // about the centre of mass, z axis
};

// One joint = one coordinate. joints[i] carries links[i]: the description stores links in the
// order of their proximal joints, so link i is the child of joint i (joint 0's parent is the
// ground, at the reference stance's contact point).
struct JointData {
  std::string name;                // the coordinate's name (gains are keyed by it)
  int parent = -1;                 // link index, -1: the ground
  Point2 attach_m = Point2::Zero();  // on the parent, in its frame (joint 0: the ground origin)
  double sign = 1.0;               // +1 or -1
  double offset_rad = 0.0;
  bool actuated = true;
  double lower_rad = -std::numeric_limits<double>::infinity();  // limits of q_i
  double upper_rad = std::numeric_limits<double>::infinity();
  double torque_limit_Nm = std::numeric_limits<double>::infinity();
  // F_i(qdot) = viscous qdot_i + coulomb tanh(qdot_i / coulomb_velocity), of the physical joint.
  double viscous_nominal_Nms = 0.0, coulomb_nominal_Nm = 0.0;
  double viscous_actual_Nms = 0.0, coulomb_actual_Nm = 0.0;
  // The drive of the physical joint (actuated joints only): its motor's rotor, turning at
  // gear_ratio times the joint rate. Known to the nominal model and the plant alike.
  double rotor_inertia_kgm2 = 0.0;  // about the rotor's own axis
  double gear_ratio = 1.0;          // rotor rate / joint rate
  TimeExpression disturbance_Nm;   // tau_d on this coordinate, in either stance

  // gear_ratio^2 rotor_inertia: what the rotor adds to this joint's diagonal entry of M
  // (MuJoCo's armature; docs/model.md, "Drives").
  double reflectedInertia_kgm2() const { return gear_ratio * gear_ratio * rotor_inertia_kgm2; }
};

// A point of a leg that can rest on the ground: the pivot when that leg is in stance.
struct ContactData {
  int link = -1;
  Point2 at_m = Point2::Zero();  // in the link frame
  std::string point = "contact point";  // what it is, for messages ("toe tip": "swing toe tip")
};

// What an actual mass below zero does. Error: stop, naming link, time and value. Clamp: use
// max(m, mass_floor). Allow: integrate the negative mass as printed (the paper's literal model)
// as long as Mbar stays positive definite.
enum class MassPolicy { Error, Clamp, Allow };
inline constexpr std::array<EnumName<MassPolicy>, 3> kMassPolicyNames{
    {{MassPolicy::Error, "error"}, {MassPolicy::Clamp, "clamp"}, {MassPolicy::Allow, "allow"}}};
MassPolicy massPolicyFromString(const std::string& text);  // throws std::invalid_argument
std::string toString(MassPolicy p);

struct RobotDescription {
  std::string source;  // file the description came from, for messages and records
  std::string name;
  double gravity_mps2 = 9.81;
  std::vector<LinkData> links;    // link i is the child of joint i
  std::vector<JointData> joints;  // coordinate order
  std::vector<int> mirror;        // link -> its mirror image (itself: the torso)
  std::array<ContactData, 2> contacts;  // indexed by Stance: the right leg's, the left leg's
  Stance reference_stance = Stance::Right;  // the stance whose contact carries joint 0
  double coulomb_velocity_radps = 0.01;
  std::vector<double> standing_posture_rad;  // optional: q at rest standing (the `hold` gait's default)
  MassPolicy mass_policy = MassPolicy::Error;
  double mass_floor_kg = 0.01;
  // Add (partial Mbar / partial t) qdot, the mass-rate term of d/dt (dL/dqdot), to the actual
  // plant (docs/model.md). Off: the paper's algebraic form, barred terms at the masses of time t.
  bool mass_rate_term = false;

  int dof() const { return static_cast<int>(joints.size()); }
  const ContactData& contact(Stance s) const { return contacts[s == Stance::Right ? 0 : 1]; }
  int linkIndex(const std::string& link_name) const;  // -1 if there is none
  int jointIndex(const std::string& joint_name) const;
};

// Thrown for any defect of a robot file; what() names the file and the key.
class RobotFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

RobotDescription loadRobotDescription(const std::string& path);
// `source` names the text in messages (a path, or "<string>" in tests).
RobotDescription parseRobotDescription(const std::string& toml_text, const std::string& source);

// The files shipped with the project (paths resolved at build time): Table 1 of the paper, and
// RABBIT.
std::string defaultRobotPath();
std::string rabbitRobotPath();

}  // namespace biped

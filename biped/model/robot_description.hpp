// The robot as data: Table 1 of the paper (nominal and actual link data), gravity, joint
// friction, the external disturbance and the policy for unphysical actual masses.
//
// Everything numeric about the robot lives in a TOML file (biped/robots/nine_link.toml) so a
// user changes the robot without recompiling. The loader is strict: an unknown key, a missing
// link, a value of the wrong type, a length or inertia that is not positive, or an expression
// that does not parse is an error naming the file, the key and what is valid.
#pragma once

#include "biped/support/time_expression.hpp"
#include "biped/model/types.hpp"

#include <array>
#include <stdexcept>
#include <string>

namespace biped {

// Physical links in Table 1 order. Index 0..8 here is "LINK 1".."LINK 9" of the paper.
inline constexpr std::array<const char*, kLinks> kLinkNames = {
    "right_toe", "right_foot", "right_leg", "right_thigh", "torso",
    "left_thigh", "left_leg",  "left_foot", "left_toe"};

// Physical joints. "contact" is the stance toe tip on the ground (joint 0, unactuated); with the
// right leg in stance, physical joint j is chain joint j.
inline constexpr std::array<const char*, kDof> kJointNames = {
    "contact", "right_ball", "right_ankle", "right_knee", "right_hip",
    "left_hip", "left_knee", "left_ankle", "left_ball"};

struct LinkData {
  std::string name;
  double mass_nominal_kg = 0.0;
  TimeExpression mass_actual_kg;  // may depend on t
  double length_m = 0.0;
  double com_distance_m = 0.0;  // from the anatomical end nearer the stance toe (docs/model.md)
  double inertia_kgm2 = 0.0;    // about the centre of mass, z axis
};

// F_j(qdot) = viscous_j qdot_j + coulomb_j tanh(qdot_j / coulomb_velocity), physical joints.
struct FrictionCoefficients {
  std::array<double, kDof> viscous_Nms = {};
  std::array<double, kDof> coulomb_Nm = {};
};

// What an actual mass below zero does. Error: stop, naming link, time and value. Clamp: use
// max(m, mass_floor). Allow: integrate the negative mass as printed (the paper's literal model)
// as long as Mbar stays positive definite.
enum class MassPolicy { Error, Clamp, Allow };
MassPolicy massPolicyFromString(const std::string& text);  // throws std::invalid_argument
std::string toString(MassPolicy p);

struct RobotDescription {
  std::string source;  // file the description came from, for messages and records
  std::string name;
  double gravity_mps2 = 9.81;
  std::array<LinkData, kLinks> links;  // physical order, kLinkNames
  FrictionCoefficients friction_nominal;
  FrictionCoefficients friction_actual;
  double coulomb_velocity_radps = 0.01;
  std::array<TimeExpression, kDof> disturbance_Nm;  // chain joints 0..8
  MassPolicy mass_policy = MassPolicy::Error;
  double mass_floor_kg = 0.01;
  // Add (partial Mbar / partial t) qdot, the mass-rate term of d/dt (dL/dqdot), to the actual
  // plant (docs/model.md). Off: the paper's algebraic form, barred terms at the masses of time t.
  bool mass_rate_term = false;
};

// Thrown for any defect of a robot file; what() names the file and the key.
class RobotFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

RobotDescription loadRobotDescription(const std::string& path);
// `source` names the text in messages (a path, or "<string>" in tests).
RobotDescription parseRobotDescription(const std::string& toml_text, const std::string& source);

// The file shipped with the project: Table 1 of the paper (path resolved at build time).
std::string defaultRobotPath();

}  // namespace biped

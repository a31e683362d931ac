// The gait file of a design for the zero dynamics (gaits/periodic_gait_design.hpp): TOML with
//   robot, robot_file, kind = "hybrid-zero-dynamics"
//   [constraints]  phase (c), theta_plus, theta_minus, degree, alpha (one row per actuated
//                  joint, named by joint_names, columns alpha_0..alpha_M)
//   [request]      what the design had to satisfy (GaitDesignRequest)
//   [ground]       the floor it was designed for (friction_coefficient, min_normal_force)
//   [orbit]        the orbit on the nominal model (OrbitSummary), for the record
//   [solver]       solver, status, evaluations, time, violation, active constraints
// Numbers are written as the shortest text that reads back as the same double, so a file read
// and written again is byte-identical. Only [constraints] and the robot name define the gait; the
// rest is the record the issue asks for and is re-verified by tests, not trusted.
#pragma once

#include "biped/model/robot_description.hpp"
#include "biped/support/toml_reader.hpp"
#include "gaits/periodic_gait_design.hpp"

#include <string>

namespace biped::gaits {

class GaitFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

void writeGaitFile(const PeriodicGaitDesign& design, const RobotDescription& robot, const std::string& path);
std::string gaitFileText(const PeriodicGaitDesign& design, const RobotDescription& robot);
// Throws GaitFileError, "FILE:LINE: KEY.PATH: message" (biped/support/toml_reader.hpp). `robot`
// must be the robot the gait was designed for (its name and joint names are checked). Every
// table is strict and every value typed, the record's ([request], [orbit], [solver]) too.
PeriodicGaitDesign readGaitFile(const std::string& path, const RobotDescription& robot);
// The keys of GaitDesignRequest in `t`, each optional (absent: left as it is) and within its
// range: a gait file's [request] and the [design] of `biped gait optimize --config`.
void readDesignRequest(const TomlTable& t, GaitDesignRequest& request);
// A [ground] table (biped/model/ground.hpp): friction_coefficient, min_normal_force (N), each
// optional: a gait file's, and the floor of `biped gait optimize --config`.
void readGround(const TomlTable& t, Ground& ground);

}  // namespace biped::gaits

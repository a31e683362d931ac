// The gait file of a design for the zero dynamics (gaits/periodic_gait_design.hpp): TOML with
//   robot, robot_file, kind = "hybrid-zero-dynamics"
//   [constraints]  phase (c), theta_plus, theta_minus, degree, alpha (one row per actuated
//                  joint, named by joint_names, columns alpha_0..alpha_M)
//   [request]      what the design had to satisfy (GaitDesignRequest)
//   [orbit]        the orbit on the nominal model (OrbitSummary), for the record
//   [solver]       solver, status, evaluations, time, violation, active constraints
// Numbers are written as the shortest text that reads back as the same double, so a file read
// and written again is byte-identical. Only [constraints] and the robot name define the gait; the
// rest is the record the issue asks for and is re-verified by tests, not trusted.
#pragma once

#include "biped/model/robot_description.hpp"
#include "gaits/periodic_gait_design.hpp"

#include <string>

namespace biped::gaits {

class GaitFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

void writeGaitFile(const PeriodicGaitDesign& design, const RobotDescription& robot, const std::string& path);
std::string gaitFileText(const PeriodicGaitDesign& design, const RobotDescription& robot);
// Throws GaitFileError naming the file and the key. `robot` must be the robot the gait was designed
// for (its name and joint names are checked).
PeriodicGaitDesign readGaitFile(const std::string& path, const RobotDescription& robot);

}  // namespace biped::gaits

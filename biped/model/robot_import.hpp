// Robots from other formats (URDF, MJCF): a model read by its format's own library
// (biped/import/: urdfdom, MuJoCo's compiler) as a ForeignModel, its bodies and joints in the
// world frame with every joint coordinate zero, and from that a robot file (docs/robot-file.md,
// "Importing a robot"): the planar tree read from the stance contact, whose coordinates are the
// source's joint coordinates (qpos = q), through each joint's `sign` and `offset`.
//
// What the conversion checks, naming the joint or body: the hinge axes parallel, gravity and every
// joint, centre of mass and contact point in the plane they span, no joints of other kinds but a
// floating base (which is replaced by a pin at the stance contact: --contact), every joint but the
// stance contact actuated, every link with mass and inertia; then the robot file it writes passes
// the loader's own checks (the mirror image of the legs included).
#pragma once

#include "biped/model/robot_description.hpp"

#include <Eigen/Dense>

#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace biped {

struct ForeignJoint {
  enum class Type { Hinge, Slide, Ball, Free };
  std::string name;
  Type type = Type::Hinge;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  // m, world, at q = 0
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  // unit, world; a positive q turns the child about it
  std::optional<std::pair<double, double>> limits;  // rad
  double damping_Nms = 0.0;                         // viscous, N m s/rad
  double armature_kgm2 = 0.0;                       // reflected drive inertia on M's diagonal
  double torque_limit_Nm = 0.0;                     // 0: none
  bool actuated = true;                             // the source has an actuator for it (MJCF), or cannot say (URDF)
};

struct ForeignBody {
  std::string name;
  int parent = -1;  // body index; -1: the world
  // The joints between the parent and this body (MJCF may stack several, e.g. a planar floating
  // base's slide, slide, hinge); none: welded to the parent.
  std::vector<ForeignJoint> joints;
  double mass_kg = 0.0;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();          // m, world
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();      // kg m^2, world axes, about the centre of mass
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();       // the body frame, world
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity(); // body axes in world
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> segments;  // drawn geometry (world), for the link's length
};

struct ForeignModel {
  std::string name, source, format;  // format: "URDF" or "MJCF"
  Eigen::Vector3d gravity = Eigen::Vector3d(0, 0, -9.81);  // m/s^2, world
  std::string gravity_note;  // where gravity came from, for the file's header
  std::vector<ForeignBody> bodies;  // parents before children
  std::map<std::string, std::pair<int, Eigen::Vector3d>> sites;  // name -> body, world point
  std::map<std::string, double> standing_posture;  // joint name -> rad (an MJCF keyframe "standing_posture")
};

struct ImportOptions {
  std::string contact;        // the stance link (a body), for a model with a floating base
  std::string contact_point;  // the stance contact: a site's name, or "X,Y,Z" in the contact body's frame
  std::vector<std::pair<std::string, std::string>> mirror;  // stance-side body, swing-side body; empty: inferred
  std::string name;           // empty: the model's
};

// The robot file (TOML text) of a foreign model. Throws RobotFileError naming the source and the
// joint, body or option at fault, and what to do.
std::string importedRobotToml(const ForeignModel& model, const ImportOptions& options);

// Readers of other formats, registered by the programs that link them (biped/import/): a file
// whose extension has one is read through it by loadForeignRobot, and by loadRobotDescription
// (as `--robot FILE.urdf` loads it) with default options.
using ForeignModelReader = ForeignModel (*)(const std::string& path);
void registerForeignModelReader(const std::string& extension, ForeignModelReader reader);
// ".urdf" and ".xml" (MJCF): whether the path names a foreign model (the reader may be missing).
bool isForeignModelFile(const std::string& path);
// The robot file of a foreign model file; throws RobotFileError (also when no reader is registered).
std::string importRobotFile(const std::string& path, const ImportOptions& options);

}  // namespace biped

// The single-support tree of a robot file written as a URDF or an MJCF (MuJoCo) model, so that
// another tool (ROS, MuJoCo, Pinocchio, ...) sees the same nominal robot: links with their masses,
// centres of mass and inertias, one revolute joint per coordinate about the plane's normal, the
// joint limits, for either leg in stance (docs/robot-file.md, "Exporting a robot").
//
// The joint angles of the exported model are the project's coordinates q: each body's frame is
// the project's link frame (origin at its proximal joint, x towards its distal point), rotated on
// its parent by the joint's `offset` about the normal, and the joint turns about +z or -z by its
// `sign`. So qpos = q at every state, with no ref and no coordinate map, and the exported model's
// joint-space inertia matrix and bias forces are the closed form's M(q) and C(q, qdot) + G(q)
// (tests/experiments/test_export.cpp checks it with MuJoCo).
//
// World frame: z up, x forward, gravity along -z; the project's plane x-y (y up) is the world's
// x-z plane. A world-fixed frame `stance_contact` at the stance contact point carries that
// rotation (Rx(pi/2): the project's y is the world's z, its z, the plane's normal, is the world's
// -y); everything below it is in the project's own planar frames.
#pragma once

#include "biped/model/robot_description.hpp"
#include "biped/model/types.hpp"

#include <string>

namespace biped {

enum class ExportFormat { Urdf, Mjcf };
inline constexpr std::array<EnumName<ExportFormat>, 2> kExportFormatNames{{{ExportFormat::Urdf, "urdf"}, {ExportFormat::Mjcf, "mjcf"}}};

// "urdf" or "mjcf"; throws std::invalid_argument naming the valid values otherwise.
ExportFormat exportFormatFromString(const std::string& text);

// The nominal model of `robot` in single support on `stance`'s leg, as URDF or MJCF text. Link
// (body) names are the physical links' names from the file, joint names the coordinates' names.
std::string exportUrdf(const RobotDescription& robot, Stance stance);
std::string exportMjcf(const RobotDescription& robot, Stance stance);
std::string exportRobot(const RobotDescription& robot, Stance stance, ExportFormat format);

// The name of the world-fixed frame at the stance contact point in both formats (a URDF link, an
// MJCF body), and the URDF's root link.
inline constexpr const char* kExportContactFrame = "stance_contact";
inline constexpr const char* kExportWorldLink = "world";

}  // namespace biped

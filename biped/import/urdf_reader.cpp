// A URDF file as a ForeignModel, read by urdfdom (the ROS parser): every link's frame composed
// from the joint origins at q = 0, inertials and cylinder visuals in the world.
#include "biped/import/foreign_readers.hpp"

#include <urdf_parser/urdf_parser.h>

#include <fstream>
#include <functional>
#include <sstream>

namespace biped {

namespace {

struct Frame {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Frame then(const urdf::Pose& pose) const {
    double x, y, z, w;
    pose.rotation.getQuaternion(x, y, z, w);
    const Eigen::Quaterniond q(w, x, y, z);
    return {origin + rotation * Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z),
            rotation * q.normalized().toRotationMatrix()};
  }
  Eigen::Vector3d apply(const Eigen::Vector3d& p) const { return origin + rotation * p; }
};

}  // namespace

ForeignModel readUrdf(const std::string& path) {
  std::ifstream probe(path);
  if (!probe) throw RobotFileError(path + ": cannot open the URDF file");
  const urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDFFile(path);
  if (!urdf) throw RobotFileError(path + ": not a valid URDF (urdfdom could not parse it; its reason is on stderr)");
  ForeignModel m;
  m.name = urdf->getName();
  m.source = path;
  m.format = "URDF";
  m.gravity = Eigen::Vector3d(0, 0, -9.81);
  m.gravity_note = "URDF has no gravity element: 9.81 m/s^2 along the world's -z, the ROS convention";
  const std::function<void(const urdf::LinkConstSharedPtr&, int, const Frame&)> add =
      [&](const urdf::LinkConstSharedPtr& link, int parent, const Frame& frame) {
        ForeignBody b;
        b.name = link->name;
        b.parent = parent;
        b.origin = frame.origin;
        b.rotation = frame.rotation;
        if (const urdf::JointConstSharedPtr& j = link->parent_joint; j && j->type != urdf::Joint::FIXED) {
          ForeignJoint fj;
          fj.name = j->name;
          switch (j->type) {
            case urdf::Joint::REVOLUTE:
            case urdf::Joint::CONTINUOUS: fj.type = ForeignJoint::Type::Hinge; break;
            case urdf::Joint::PRISMATIC: fj.type = ForeignJoint::Type::Slide; break;
            case urdf::Joint::PLANAR:
            case urdf::Joint::FLOATING: fj.type = ForeignJoint::Type::Free; break;
            default: throw RobotFileError(path + ": joint '" + j->name + "' has an unknown type");
          }
          fj.point = frame.origin;
          fj.axis = frame.rotation * Eigen::Vector3d(j->axis.x, j->axis.y, j->axis.z).normalized();
          if (j->type == urdf::Joint::REVOLUTE && j->limits) fj.limits = std::make_pair(j->limits->lower, j->limits->upper);
          // effort <= 0: none (biped export writes -1 for no limit, 0 on the passive contact).
          if (j->limits && j->limits->effort > 0) fj.torque_limit_Nm = j->limits->effort;
          if (j->dynamics) fj.damping_Nms = j->dynamics->damping;
          b.joints.push_back(fj);
        }
        if (const urdf::InertialSharedPtr& in = link->inertial) {
          const Frame inertial = frame.then(in->origin);
          Eigen::Matrix3d I;
          I << in->ixx, in->ixy, in->ixz, in->ixy, in->iyy, in->iyz, in->ixz, in->iyz, in->izz;
          b.mass_kg = in->mass;
          b.com = inertial.origin;
          b.inertia = inertial.rotation * I * inertial.rotation.transpose();
        }
        for (const urdf::VisualSharedPtr& v : link->visual_array) {
          if (!v || !v->geometry || v->geometry->type != urdf::Geometry::CYLINDER) continue;
          const Frame visual = frame.then(v->origin);
          const double half = static_cast<const urdf::Cylinder&>(*v->geometry).length / 2;
          b.segments.emplace_back(visual.apply({0, 0, -half}), visual.apply({0, 0, half}));
        }
        const int index = static_cast<int>(m.bodies.size());
        m.bodies.push_back(std::move(b));
        for (const urdf::JointSharedPtr& j : link->child_joints) {
          const urdf::LinkConstSharedPtr child = urdf->getLink(j->child_link_name);
          add(child, index, frame.then(j->parent_to_joint_origin_transform));
        }
      };
  const urdf::LinkConstSharedPtr root = urdf->getRoot();
  // A root named "world" is the world (ROS's convention for a fixed base); another root link is
  // the robot's base, free in space.
  if (root->name == "world") {
    for (const urdf::JointSharedPtr& j : root->child_joints)
      add(urdf->getLink(j->child_link_name), -1, Frame{}.then(j->parent_to_joint_origin_transform));
  } else {
    add(root, -1, Frame{});
    ForeignJoint base;
    base.name = "(the root link '" + root->name + "' has no joint to a link 'world': it floats)";
    base.type = ForeignJoint::Type::Free;
    m.bodies.front().joints.push_back(base);
  }
  return m;
}

}  // namespace biped

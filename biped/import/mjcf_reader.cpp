// An MJCF file as a ForeignModel, compiled by MuJoCo itself (mj_loadXML: defaults, classes,
// inertiafromgeom and includes are MuJoCo's), then its kinematics at qpos = 0 (quaternions of free
// and ball joints at identity): bodies, joint anchors and axes, inertias, sites and capsule or
// cylinder geoms in the world, actuators as torque limits, a keyframe "standing_posture".
#include "biped/import/foreign_readers.hpp"

#include <mujoco/mujoco.h>

#include <cmath>
#include <memory>

namespace biped {

namespace {

Eigen::Vector3d vec(const mjtNum* p) { return {p[0], p[1], p[2]}; }
Eigen::Matrix3d mat(const mjtNum* p) {
  Eigen::Matrix3d r;
  r << p[0], p[1], p[2], p[3], p[4], p[5], p[6], p[7], p[8];
  return r;
}
std::string nameOf(const mjModel* m, mjtObj type, int id, const std::string& fallback) {
  const char* n = mj_id2name(m, type, id);
  return n && *n ? std::string(n) : fallback + std::to_string(id);
}

}  // namespace

ForeignModel readMjcf(const std::string& path) {
  char error[1000] = "";
  std::unique_ptr<mjModel, void (*)(mjModel*)> model(mj_loadXML(path.c_str(), nullptr, error, sizeof error), mj_deleteModel);
  if (!model) throw RobotFileError(path + ": MuJoCo cannot load this MJCF file: " + error);
  const mjModel* m = model.get();
  std::unique_ptr<mjData, void (*)(mjData*)> data(mj_makeData(m), mj_deleteData);
  mjData* d = data.get();
  for (int j = 0; j < m->njnt; ++j) {
    const int a = m->jnt_qposadr[j];
    if (m->jnt_type[j] == mjJNT_FREE || m->jnt_type[j] == mjJNT_BALL) {
      const int q = m->jnt_type[j] == mjJNT_FREE ? a + 3 : a;
      if (m->jnt_type[j] == mjJNT_FREE) d->qpos[a] = d->qpos[a + 1] = d->qpos[a + 2] = 0;
      d->qpos[q] = 1;
      d->qpos[q + 1] = d->qpos[q + 2] = d->qpos[q + 3] = 0;
    } else {
      d->qpos[a] = 0;
    }
  }
  mj_kinematics(m, d);

  ForeignModel f;
  f.name = m->names[0] ? std::string(m->names) : std::string("imported");
  f.source = path;
  f.format = "MJCF";
  f.gravity = vec(m->opt.gravity);
  f.gravity_note = "the model's <option gravity>";
  // Bodies 1.. (0 is the world), parents first as MuJoCo numbers them.
  for (int b = 1; b < m->nbody; ++b) {
    ForeignBody body;
    body.name = nameOf(m, mjOBJ_BODY, b, "body");
    body.parent = m->body_parentid[b] - 1;  // -1: the world
    body.origin = vec(d->xpos + 3 * b);
    body.rotation = mat(d->xmat + 9 * b);
    body.mass_kg = m->body_mass[b];
    body.com = vec(d->xipos + 3 * b);
    const Eigen::Matrix3d R = mat(d->ximat + 9 * b);
    body.inertia = R * vec(m->body_inertia + 3 * b).asDiagonal() * R.transpose();
    for (int k = 0; k < m->body_jntnum[b]; ++k) {
      const int j = m->body_jntadr[b] + k;
      ForeignJoint joint;
      joint.name = nameOf(m, mjOBJ_JOINT, j, "joint");
      switch (m->jnt_type[j]) {
        case mjJNT_HINGE: joint.type = ForeignJoint::Type::Hinge; break;
        case mjJNT_SLIDE: joint.type = ForeignJoint::Type::Slide; break;
        case mjJNT_BALL: joint.type = ForeignJoint::Type::Ball; break;
        default: joint.type = ForeignJoint::Type::Free; break;
      }
      joint.point = vec(d->xanchor + 3 * j);
      joint.axis = vec(d->xaxis + 3 * j);
      if (m->jnt_limited[j]) joint.limits = std::make_pair(m->jnt_range[2 * j], m->jnt_range[2 * j + 1]);
      const int dof = m->jnt_dofadr[j];
      joint.damping_Nms = m->dof_damping[dof];
      joint.armature_kgm2 = m->dof_armature[dof];
      joint.actuated = false;
      body.joints.push_back(joint);
    }
    f.bodies.push_back(std::move(body));
  }
  // Actuators on joints: the joint is actuated; a motor's control or force range, times its gear,
  // is the torque limit (the smaller bound's magnitude when they differ).
  for (int u = 0; u < m->nu; ++u) {
    if (m->actuator_trntype[u] != mjTRN_JOINT) continue;
    const int j = m->actuator_trnid[2 * u];
    const int b = m->jnt_bodyid[j] - 1;
    ForeignJoint& joint = f.bodies[static_cast<std::size_t>(b)].joints[static_cast<std::size_t>(j - m->body_jntadr[b + 1])];
    joint.actuated = true;
    const double gear = std::abs(m->actuator_gear[6 * u]);
    const bool motor = m->actuator_gaintype[u] == mjGAIN_FIXED && m->actuator_biastype[u] == mjBIAS_NONE &&
                       m->actuator_dyntype[u] == mjDYN_NONE;
    double limit = 0;
    if (m->actuator_forcelimited[u])
      limit = std::min(std::abs(m->actuator_forcerange[2 * u]), std::abs(m->actuator_forcerange[2 * u + 1])) * gear;
    else if (motor && m->actuator_ctrllimited[u])
      limit = std::min(std::abs(m->actuator_ctrlrange[2 * u]), std::abs(m->actuator_ctrlrange[2 * u + 1])) *
              std::abs(m->actuator_gainprm[mjNGAIN * u]) * gear;
    if (limit > 0) joint.torque_limit_Nm = joint.torque_limit_Nm > 0 ? std::min(joint.torque_limit_Nm, limit) : limit;
  }
  for (int s = 0; s < m->nsite; ++s)
    f.sites[nameOf(m, mjOBJ_SITE, s, "site")] = {m->site_bodyid[s] - 1, vec(d->site_xpos + 3 * s)};
  for (int g = 0; g < m->ngeom; ++g) {
    const int b = m->geom_bodyid[g];
    if (b == 0 || (m->geom_type[g] != mjGEOM_CAPSULE && m->geom_type[g] != mjGEOM_CYLINDER)) continue;
    const Eigen::Vector3d centre = vec(d->geom_xpos + 3 * g);
    const Eigen::Vector3d half = mat(d->geom_xmat + 9 * g).col(2) * m->geom_size[3 * g + 1];
    f.bodies[static_cast<std::size_t>(b - 1)].segments.emplace_back(centre - half, centre + half);
  }
  for (int k = 0; k < m->nkey; ++k) {
    if (nameOf(m, mjOBJ_KEY, k, "key") != "standing_posture") continue;
    for (int j = 0; j < m->njnt; ++j)
      if (m->jnt_type[j] == mjJNT_HINGE) f.standing_posture[nameOf(m, mjOBJ_JOINT, j, "joint")] = m->key_qpos[k * m->nq + m->jnt_qposadr[j]];
  }
  return f;
}

}  // namespace biped

// `biped export` (issue 12, item 3): the nominal single-support tree as MJCF and URDF.
//
// MuJoCo (Debian's libmujoco-dev) is a second, independent engine: it loads the exported MJCF,
// and its joint-space inertia matrix (mj_fullM of qM) and bias forces (qfrc_bias, Coriolis plus
// gravity at zero acceleration) must equal the closed form's nominal M(q) and C(q, qdot) + G(q)
// at random states, with qpos = q and qvel = qdot (no coordinate map), for every shipped robot in
// both stances and for random trees (off-axis centres of mass, a sign and an offset on every
// joint), the drives' reflected rotor inertias included (MuJoCo's armature, RABBIT's 0.83 kg m^2). Its bodies must be where the closed-form kinematics puts the links. The URDF must parse
// with urdfdom and carry the robot file's links, joints, limits, masses and inertias, and its
// frames composed joint by joint must give the same link positions and directions.
#include "biped/dynamics/biped_dynamics.hpp"
#include "biped/model/robot_export.hpp"
#include "biped/support/number_text.hpp"
#include "biped/robot_test_support.hpp"
#include "experiments/cli_test_support.hpp"

#include <catch2/catch.hpp>
#include <mujoco/mujoco.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <string>

#include <unistd.h>

namespace biped {
namespace {

namespace fs = std::filesystem;

constexpr int kStates = 200;  // random states per robot and stance

fs::path scratchDirectory() {
  const fs::path dir = fs::temp_directory_path() / ("biped_test_export_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir;
}

std::string writeFile(const std::string& name, const std::string& text) {
  const fs::path path = scratchDirectory() / name;
  std::ofstream(path) << text;
  return path.string();
}

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

struct MujocoModel {
  mjModel* m = nullptr;
  mjData* d = nullptr;
  explicit MujocoModel(const std::string& path) {
    char error[1000] = "";
    m = mj_loadXML(path.c_str(), nullptr, error, sizeof error);
    INFO("mj_loadXML " << path << ": " << error);
    REQUIRE(m != nullptr);
    d = mj_makeData(m);
  }
  ~MujocoModel() {
    if (d) mj_deleteData(d);
    if (m) mj_deleteModel(m);
  }
  MujocoModel(const MujocoModel&) = delete;
  MujocoModel& operator=(const MujocoModel&) = delete;
};

// The project's point (x, y) in the plane is the world's (x, 0, y) (robot_export.hpp).
void requireWorldPoint(const mjtNum* world, const Point2& planar, double tol) {
  CHECK(std::abs(world[0] - planar.x()) < tol);
  CHECK(std::abs(world[1]) < tol);
  CHECK(std::abs(world[2] - planar.y()) < tol);
}

struct Agreement {
  double mass_matrix = 0.0;  // max over states of max|M_mj - M| / max|M|
  double bias = 0.0;         // max over states of max|bias_mj - (C + G)| / max|C + G|
};

// The same tree with its joints renumbered depth-first (each joint's subtree right after it), the
// order MuJoCo numbers a nested MJCF in; a chain is unchanged.
RobotDescription depthFirst(const RobotDescription& robot) {
  const int n = robot.dof();
  std::vector<int> order, position(static_cast<std::size_t>(n));
  const auto visit = [&](const auto& self, int p) -> void {
    position[static_cast<std::size_t>(p)] = static_cast<int>(order.size());
    order.push_back(p);
    for (int c = 0; c < n; ++c)
      if (robot.joints[c].parent == p) self(self, c);
  };
  visit(visit, 0);
  RobotDescription out = robot;
  for (int k = 0; k < n; ++k) {
    out.links[k] = robot.links[order[k]];
    out.joints[k] = robot.joints[order[k]];
    if (k > 0) out.joints[k].parent = position[static_cast<std::size_t>(robot.joints[order[k]].parent)];
    out.mirror[k] = k;
  }
  for (ContactData& c : out.contacts) c.link = position[static_cast<std::size_t>(c.link)];
  return out;
}

bool isDepthFirst(const RobotDescription& robot) {
  const RobotDescription d = depthFirst(robot);
  for (int k = 0; k < robot.dof(); ++k)
    if (d.joints[k].name != robot.joints[k].name) return false;
  return true;
}

// MuJoCo on the exported MJCF against the closed form at kStates random states.
Agreement compareWithMujoco(const RobotDescription& robot, Stance stance, std::mt19937& rng, double spread,
                            double rate) {
  const std::string path =
      writeFile(robot.name + "_" + toString(stance) + ".xml", exportMjcf(robot, stance));
  MujocoModel mj(path);
  const int n = robot.dof();
  REQUIRE(mj.m->nq == n);
  REQUIRE(mj.m->nv == n);
  CHECK(mj.m->opt.gravity[0] == 0.0);
  CHECK(mj.m->opt.gravity[1] == 0.0);
  CHECK(mj.m->opt.gravity[2] == -robot.gravity_mps2);

  const BipedDynamics dyn(robot, stance, {0.0, 0.0});
  const ChainModel& chain = dyn.chain();
  // Names, masses, limits: body p + 2 is tree position p (world 0, the contact frame 1).
  REQUIRE(mj.m->nbody == n + 2);
  for (int p = 0; p < n; ++p) {
    const int body = mj_name2id(mj.m, mjOBJ_BODY, robot.links[chain.physical_link[p]].name.c_str());
    const int joint = mj_name2id(mj.m, mjOBJ_JOINT, robot.joints[p].name.c_str());
    REQUIRE(body == p + 2);
    REQUIRE(joint == p);
    CHECK(mj.m->jnt_qposadr[joint] == p);
    CHECK(mj.m->jnt_type[joint] == mjJNT_HINGE);
    CHECK(mj.m->body_mass[body] == Approx(chain.mass_nominal_kg[p]).epsilon(1e-15));
    CHECK(mj.m->dof_armature[mj.m->jnt_dofadr[joint]] == chain.armature_kgm2[p]);  // of the physical joint
    const bool limited = std::isfinite(robot.joints[p].lower_rad);
    CHECK(static_cast<bool>(mj.m->jnt_limited[joint]) == limited);
    if (limited) {
      CHECK(mj.m->jnt_range[2 * joint] == robot.joints[p].lower_rad);
      CHECK(mj.m->jnt_range[2 * joint + 1] == robot.joints[p].upper_rad);
    }
  }
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Agreement worst;
  std::vector<mjtNum> full(static_cast<std::size_t>(n * n));
  DynamicsTerms terms(n);
  for (int k = 0; k < kStates; ++k) {
    test::RobotState s = test::randomState(robot, rng, spread, rate);
    for (int i = 0; i < n; ++i) {
      mj.d->qpos[i] = s.q[i];
      mj.d->qvel[i] = s.qdot[i];
    }
    mj_forward(mj.m, mj.d);
    mj_fullM(mj.m, full.data(), mj.d->qM);
    dyn.nominal(s.q, s.qdot, terms);
    const VectorN bias = terms.C + terms.G;
    double dm = 0, mm = 0, db = 0, bm = 0;
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        dm = std::max(dm, std::abs(full[static_cast<std::size_t>(i * n + j)] - terms.M(i, j)));
        mm = std::max(mm, std::abs(terms.M(i, j)));
      }
      db = std::max(db, std::abs(mj.d->qfrc_bias[i] - bias[i]));
      bm = std::max(bm, std::abs(bias[i]));
    }
    worst.mass_matrix = std::max(worst.mass_matrix, dm / mm);
    worst.bias = std::max(worst.bias, db / bm);
    // Kinematics: each body's origin is its link's proximal joint, its x axis the link direction
    // phi (so qpos is the project's q, angles and all), and the swing contact site is the contact.
    const Posture posture = dyn.posture(s.q);
    const VectorN phi = absoluteAngles(chain, s.q);
    for (int p = 0; p < n; ++p) {
      requireWorldPoint(mj.d->xpos + 3 * (p + 2), posture.joint[p], 1e-12);
      const mjtNum* r = mj.d->xmat + 9 * (p + 2);  // row-major; column 0 is the body's x axis
      CHECK(std::abs(r[0] - std::cos(phi[p])) < 1e-12);
      CHECK(std::abs(r[3]) < 1e-12);
      CHECK(std::abs(r[6] - std::sin(phi[p])) < 1e-12);
    }
    const int site = mj_name2id(mj.m, mjOBJ_SITE, (toString(otherStance(stance)) + "_contact").c_str());
    REQUIRE(site >= 0);
    requireWorldPoint(mj.d->site_xpos + 3 * site, posture.swing_contact, 1e-12);
  }
  return worst;
}

TEST_CASE("MuJoCo on the exported MJCF has the closed form's M and C + G at random states", "[export][mujoco]") {
  std::printf("MuJoCo %s (mj_version %d)\n", mj_versionString(), mj_version());
  std::mt19937 rng(12);
  int with_rotors = 0;
  for (const std::string& path : test::shippedRobotPaths()) {
    const RobotDescription robot = loadRobotDescription(path);
    with_rotors += buildChainModel(robot, Stance::Right).armature_kgm2.maxCoeff() > 0.0;
    for (const Stance stance : {Stance::Right, Stance::Left}) {
      INFO(path << ", " << toString(stance) << " stance");
      // Wide states: every coordinate +-1.5 rad about the reference posture, rates +-4 rad/s.
      const Agreement a = compareWithMujoco(robot, stance, rng, 1.5, 4.0);
      std::printf("export cross-check %s %s: %d states, max rel. |dM| %.3g, max rel. |d(C+G)| %.3g\n",
                  robot.name.c_str(), toString(stance).c_str(), kStates, a.mass_matrix, a.bias);
      CHECK(a.mass_matrix < 1e-12);
      CHECK(a.bias < 1e-12);
    }
  }
  CHECK(with_rotors > 0);  // the armature was compared (RABBIT)
}

TEST_CASE("MuJoCo agrees on random trees: off-axis centres of mass, signs and offsets on every joint",
          "[export][mujoco]") {
  std::mt19937 rng(5);
  int refused = 0;
  for (const int links : {2, 6, 12, 16}) {
    const RobotDescription random = test::randomTree(rng, links);
    if (!isDepthFirst(random)) {
      // MuJoCo's qpos is depth-first: the export refuses another order rather than permute q.
      CHECK_THROWS_WITH(exportMjcf(random, Stance::Right), Catch::Contains("not listed depth-first") &&
                                                               Catch::Contains("qpos could not be the file's q"));
      ++refused;
    }
    const RobotDescription robot = depthFirst(random);
    INFO("random tree of " << links << " links");
    const Agreement a = compareWithMujoco(robot, Stance::Right, rng, 1.5, 4.0);
    std::printf("export cross-check random tree %d links: %d states, max rel. |dM| %.3g, max rel. |d(C+G)| %.3g\n",
                links, kStates, a.mass_matrix, a.bias);
    CHECK(a.mass_matrix < 1e-12);
    CHECK(a.bias < 1e-12);
  }
  CHECK(refused > 0);  // the refusal was exercised
}

// The rotation of angle a about the unit axis (0, 0, s).
urdf::Rotation aboutZ(double s, double a) { return urdf::Rotation(0, 0, s * std::sin(a / 2), std::cos(a / 2)); }

TEST_CASE("the exported URDF parses and carries the robot file's tree", "[export][urdf]") {
  std::mt19937 rng(3);
  std::vector<RobotDescription> robots;
  for (const std::string& path : test::shippedRobotPaths()) robots.push_back(loadRobotDescription(path));
  robots.push_back(test::randomTree(rng, 7));
  for (const RobotDescription& robot : robots) {
    for (const Stance stance : {Stance::Right, Stance::Left}) {
      if (robot.name == "random_tree" && stance == Stance::Left) continue;  // its mirror map is the identity
      INFO(robot.source << ", " << toString(stance) << " stance");
      const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(exportUrdf(robot, stance));
      REQUIRE(model);
      const int n = robot.dof();
      const ChainModel chain = buildChainModel(robot, stance);
      CHECK(model->getName() == robot.name);
      CHECK(model->getRoot()->name == kExportWorldLink);
      CHECK(static_cast<int>(model->links_.size()) == n + 2);
      CHECK(static_cast<int>(model->joints_.size()) == n + 1);
      const urdf::JointConstSharedPtr frame = model->getJoint(std::string(kExportWorldLink) + "_to_" + kExportContactFrame);
      REQUIRE(frame);
      CHECK(frame->type == urdf::Joint::FIXED);
      for (int p = 0; p < n; ++p) {
        const std::string link_name = robot.links[chain.physical_link[p]].name;
        const JointData& jd = robot.joints[p];
        INFO("link " << link_name << ", joint " << jd.name);
        const urdf::LinkConstSharedPtr link = model->getLink(link_name);
        const urdf::JointConstSharedPtr joint = model->getJoint(jd.name);
        REQUIRE(link);
        REQUIRE(joint);
        REQUIRE(link->inertial);
        CHECK(link->inertial->mass == chain.mass_nominal_kg[p]);
        CHECK(link->inertial->izz == chain.inertia_kgm2[p]);
        CHECK(link->inertial->origin.position.x == chain.com_along(p, p));
        CHECK(link->inertial->origin.position.y == chain.com_across(p, p));
        CHECK(joint->child_link_name == link_name);
        CHECK(joint->parent_link_name ==
              (p == 0 ? std::string(kExportContactFrame) : robot.links[chain.physical_link[chain.parent[p]]].name));
        CHECK(joint->axis.z == chain.angle_sign[p]);
        CHECK(joint->parent_to_joint_origin_transform.position.x == jd.attach_m.x());
        CHECK(joint->parent_to_joint_origin_transform.position.y == jd.attach_m.y());
        const bool limited = std::isfinite(jd.lower_rad);
        CHECK(joint->type == (limited ? urdf::Joint::REVOLUTE : urdf::Joint::CONTINUOUS));
        REQUIRE(joint->limits);
        if (limited) {
          CHECK(joint->limits->lower == jd.lower_rad);
          CHECK(joint->limits->upper == jd.upper_rad);
        }
        // effort: the file's torque_limit, -1 (not enforced) without one, 0 on the passive joint.
        CHECK(joint->limits->effort ==
              (!jd.actuated ? 0.0 : std::isfinite(jd.torque_limit_Nm) ? jd.torque_limit_Nm : -1.0));
      }
      // URDF has no rotor inertia: the file's header names the reflected inertias it lacks.
      const std::string text = exportUrdf(robot, stance);
      for (int p = 0; p < n; ++p)
        if (chain.armature_kgm2[p] > 0.0)
          CHECK(text.find(robot.joints[p].name + " " + shortestText(chain.armature_kgm2[p])) != std::string::npos);
      CHECK((text.find("reflected rotor") != std::string::npos) == (chain.armature_kgm2.maxCoeff() > 0.0));
      // Compose the URDF's frames joint by joint at random q: link origins and x axes must be the
      // closed-form kinematics' joints and link directions (the world's (x, 0, y)).
      const BipedDynamics dyn(robot, stance, {0.0, 0.0});
      for (int k = 0; k < 20; ++k) {
        const test::RobotState s = test::randomState(robot, rng, 1.5, 0.0);
        const Posture posture = dyn.posture(s.q);
        const VectorN phi = absoluteAngles(chain, s.q);
        std::map<std::string, urdf::Pose> world;  // link -> its pose in the world
        world[kExportWorldLink] = urdf::Pose();
        world[kExportContactFrame] = frame->parent_to_joint_origin_transform;
        for (int p = 0; p < n; ++p) {
          const urdf::JointConstSharedPtr joint = model->getJoint(robot.joints[p].name);
          const urdf::Pose& parent = world.at(joint->parent_link_name);
          const urdf::Pose& origin = joint->parent_to_joint_origin_transform;
          urdf::Pose pose;
          const urdf::Vector3 offset = parent.rotation * origin.position;
          pose.position = urdf::Vector3(parent.position.x + offset.x, parent.position.y + offset.y,
                                        parent.position.z + offset.z);
          pose.rotation = parent.rotation * origin.rotation * aboutZ(joint->axis.z, s.q[p]);
          world[joint->child_link_name] = pose;
          const urdf::Vector3 x_axis = pose.rotation * urdf::Vector3(1, 0, 0);
          CHECK(std::abs(pose.position.x - posture.joint[p].x()) < 1e-12);
          CHECK(std::abs(pose.position.y) < 1e-12);
          CHECK(std::abs(pose.position.z - posture.joint[p].y()) < 1e-12);
          CHECK(std::abs(x_axis.x - std::cos(phi[p])) < 1e-12);
          CHECK(std::abs(x_axis.y) < 1e-12);
          CHECK(std::abs(x_axis.z - std::sin(phi[p])) < 1e-12);
        }
      }
    }
  }
}

TEST_CASE("biped export writes both formats and names the option of a bad input", "[export][cli]") {
  const fs::path dir = scratchDirectory();
  const std::string rabbit = rabbitRobotPath();
  SECTION("both formats, both stances, loadable") {
    for (const std::string stance : {"right", "left"}) {
      const std::string mjcf = (dir / ("cli_" + stance + ".xml")).string();
      const std::string urdf = (dir / ("cli_" + stance + ".urdf")).string();
      const test::Outcome a =
          test::runBiped("export --robot " + rabbit + " --stance " + stance + " --format mjcf --out " + mjcf);
      INFO(a.output);
      REQUIRE(a.status == 0);
      CHECK(a.output.find("wrote " + mjcf) != std::string::npos);
      const RobotDescription robot = loadRobotDescription(rabbit);
      CHECK(readFile(mjcf) == exportMjcf(robot, stanceFromString(stance)));
      MujocoModel mj(mjcf);
      CHECK(mj.m->nq == 5);
      const test::Outcome b =
          test::runBiped("export --robot " + rabbit + " --stance " + stance + " --format urdf --out " + urdf);
      INFO(b.output);
      REQUIRE(b.status == 0);
      CHECK(urdf::parseURDFFile(urdf));
    }
    // Default robot (the paper's) and stance (right).
    const std::string nine = (dir / "nine_link.xml").string();
    REQUIRE(test::runBiped("export --format mjcf --out " + nine).status == 0);
    CHECK(readFile(nine) == exportMjcf(loadRobotDescription(defaultRobotPath()), Stance::Right));
  }
  SECTION("bad inputs") {
    const std::string out = (dir / "bad.xml").string();
    const test::Outcome format = test::runBiped("export --format sdf --out " + out);
    CHECK(format.status != 0);
    CHECK(format.output.find("--format") != std::string::npos);
    CHECK(format.output.find("unknown format 'sdf'; valid: urdf, mjcf") != std::string::npos);
    const test::Outcome stance = test::runBiped("export --format mjcf --stance middle --out " + out);
    CHECK(stance.status != 0);
    CHECK(stance.output.find("--stance") != std::string::npos);
    CHECK(stance.output.find("unknown stance 'middle'; valid: right, left") != std::string::npos);
    const test::Outcome unwritable = test::runBiped("export --format urdf --out " + (dir / "no/such/dir/x.urdf").string());
    CHECK(unwritable.status != 0);
    CHECK(unwritable.output.find("--out") != std::string::npos);
    CHECK(unwritable.output.find("cannot write") != std::string::npos);
    const test::Outcome missing = test::runBiped("export --format urdf");
    CHECK(missing.status != 0);
    CHECK(missing.output.find("--out") != std::string::npos);
    CHECK_FALSE(fs::exists(out));
  }
}

TEST_CASE("exportFormatFromString names the valid formats", "[export]") {
  CHECK(exportFormatFromString("urdf") == ExportFormat::Urdf);
  CHECK(exportFormatFromString("mjcf") == ExportFormat::Mjcf);
  CHECK_THROWS_WITH(exportFormatFromString("URDF"), "export format 'URDF' is not valid; valid: urdf, mjcf");
}

}  // namespace
}  // namespace biped

// `biped import` and `--robot FILE.urdf|.xml` (biped/model/robot_import.hpp, biped/import/): the
// round trip export -> import gives the shipped robots' dynamics again to 1e-12 (MJCF; URDF too but
// the drives, which URDF cannot carry), and a third-party-style MJCF walker with a planar floating
// base, defaults, classes and inertias from its geoms imports, pinned at its foot, with MuJoCo's
// own kinetic and potential energies and joint positions at random states; what cannot be a planar
// robot file is refused naming the joint, body or option.
#include "biped/dynamics/biped_dynamics.hpp"
#include "biped/import/foreign_readers.hpp"
#include "biped/model/robot_export.hpp"
#include "biped/robot_test_support.hpp"
#include "experiments/cli/cli_errors.hpp"
#include "experiments/cli_test_support.hpp"

#include <catch2/catch.hpp>
#include <mujoco/mujoco.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <regex>
#include <string>

#include <unistd.h>

namespace biped {
namespace {

namespace fs = std::filesystem;

const std::string kWalker = std::string(BIPED_SOURCE_DIR) + "/tests/fixtures/import/five_link_walker.xml";

fs::path scratch() {
  const fs::path dir = fs::temp_directory_path() / ("biped_test_import_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir;
}

std::string writeFile(const std::string& name, const std::string& text) {
  const fs::path path = scratch() / name;
  std::ofstream(path) << text;
  return path.string();
}

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

RobotDescription imported(const std::string& path, const ImportOptions& options = {}) {
  registerForeignModelReaders();
  return parseRobotDescription(importRobotFile(path, options), path);
}

// max over random states of the relative differences of M and C + G + F, both stances.
double dynamicsDifference(const RobotDescription& a, const RobotDescription& b, std::mt19937& rng) {
  double worst = 0.0;
  for (const Stance stance : {Stance::Right, Stance::Left}) {
    const BipedDynamics da(a, stance, {0.0, 0.0}), db(b, stance, {0.0, 0.0});
    for (int k = 0; k < 100; ++k) {
      const test::RobotState s = test::randomState(a, rng, 1.5, 4.0);
      DynamicsTerms ta(a.dof()), tb(b.dof());
      da.nominal(s.q, s.qdot, ta);
      db.nominal(s.q, s.qdot, tb);
      worst = std::max(worst, (ta.M - tb.M).cwiseAbs().maxCoeff() / ta.M.cwiseAbs().maxCoeff());
      const VectorN ha = ta.C + ta.G + ta.F, hb = tb.C + tb.G + tb.F;
      worst = std::max(worst, (ha - hb).cwiseAbs().maxCoeff() / std::max(1.0, ha.cwiseAbs().maxCoeff()));
    }
  }
  return worst;
}

RobotDescription withoutDrives(RobotDescription robot) {
  for (JointData& j : robot.joints) j.rotor_inertia_kgm2 = 0.0;
  return robot;
}

}  // namespace

TEST_CASE("export then import gives the shipped robots again: dynamics to 1e-12, limits, contacts, mirror", "[import]") {
  std::mt19937 rng(21);
  for (const std::string& path : test::shippedRobotPaths()) {
    const RobotDescription original = loadRobotDescription(path);
    for (const ExportFormat format : {ExportFormat::Mjcf, ExportFormat::Urdf}) {
      const bool mjcf = format == ExportFormat::Mjcf;
      INFO(original.name << (mjcf ? " MJCF" : " URDF"));
      const std::string file = writeFile(original.name + (mjcf ? ".xml" : ".urdf"), exportRobot(original, Stance::Right, format));
      const RobotDescription back = imported(file);
      // URDF has no element for the drives' rotor inertia (the export says so in its header).
      const RobotDescription reference = mjcf ? original : withoutDrives(original);
      REQUIRE(back.dof() == original.dof());
      const double difference = dynamicsDifference(reference, back, rng);
      std::printf("import round trip %s %s: max rel. difference of M, C + G + F %.3g\n", original.name.c_str(),
                  mjcf ? "MJCF" : "URDF", difference);
      CHECK(difference < 1e-12);
      CHECK(back.gravity_mps2 == original.gravity_mps2);
      for (int j = 0; j < original.dof(); ++j) {
        INFO("joint " << original.joints[j].name);
        CHECK(back.joints[j].name == original.joints[j].name);
        CHECK(back.joints[j].lower_rad == original.joints[j].lower_rad);
        CHECK(back.joints[j].upper_rad == original.joints[j].upper_rad);
        CHECK(back.joints[j].torque_limit_Nm == original.joints[j].torque_limit_Nm);
        CHECK(back.links[j].mass_nominal_kg == original.links[j].mass_nominal_kg);
        CHECK(back.links[j].length_m == Approx(original.links[j].length_m).epsilon(1e-12));
        CHECK(back.mirror[j] == original.mirror[j]);
      }
      CHECK(back.contacts[1].link == original.contacts[1].link);
      CHECK((back.contacts[1].at_m - original.contacts[1].at_m).norm() < 1e-12);
      if (mjcf) CHECK(back.standing_posture_rad == original.standing_posture_rad);
      // --robot FILE loads it directly, as imported.
      CHECK(loadRobotDescription(file).joints.size() == back.joints.size());
      CHECK(dynamicsDifference(back, loadRobotDescription(file), rng) == 0.0);
    }
  }
}

TEST_CASE("a third-party-style MJCF walker, pinned at its foot, has MuJoCo's energies and joint positions", "[import][mujoco]") {
  ImportOptions options;
  options.contact = "shin";
  options.contact_point = "foot";
  const RobotDescription robot = imported(kWalker, options);
  REQUIRE(robot.dof() == 5);
  CHECK(robot.joints[0].name == "contact");
  CHECK(robot.joints[4].name == "knee_left");
  CHECK(robot.joints[1].torque_limit_Nm == 150.0);  // ctrlrange 1 x gear 150
  CHECK(robot.joints[1].viscous_nominal_Nms == 0.05);
  CHECK(robot.joints[1].rotor_inertia_kgm2 == 0.02);
  CHECK(robot.joints[1].lower_rad == Approx(-130.0 * M_PI / 180).epsilon(1e-15));

  char error[1000] = "";
  mjModel* m = mj_loadXML(kWalker.c_str(), nullptr, error, sizeof error);
  REQUIRE(m != nullptr);
  mjData* d = mj_makeData(m);
  const int foot = mj_name2id(m, mjOBJ_SITE, "foot"), shin = mj_name2id(m, mjOBJ_BODY, "shin");
  const int knee = mj_name2id(m, mjOBJ_JOINT, "knee");
  const BipedDynamics dyn(robot, Stance::Right, {0.0, 0.0});
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> angle(-1.0, 1.0);
  double worst_energy = 0.0, worst_point = 0.0;
  for (int k = 0; k < 100; ++k) {
    for (int i = 0; i < m->nq; ++i) d->qpos[i] = angle(rng);
    for (int i = 0; i < m->nv; ++i) d->qvel[i] = 3.0 * angle(rng);
    mj_kinematics(m, d);
    mj_comPos(m, d);
    // The foot held still: the base's slides cancel its velocity (a planar pin at the foot).
    std::vector<mjtNum> jacp(3 * m->nv), jacr(3 * m->nv);
    mj_jacSite(m, d, jacp.data(), nullptr, foot);
    d->qvel[0] = d->qvel[1] = 0.0;
    double vx = 0, vz = 0;
    for (int i = 2; i < m->nv; ++i) {
      vx += jacp[i] * d->qvel[i];
      vz += jacp[2 * m->nv + i] * d->qvel[i];
    }
    d->qvel[0] = -vx;
    d->qvel[1] = -vz;
    mj_forward(m, d);
    std::vector<mjtNum> M(m->nv * m->nv);
    mj_fullM(m, M.data(), d->qM);
    double ke_mj = 0.0;
    for (int i = 0; i < m->nv; ++i)
      for (int j = 0; j < m->nv; ++j) ke_mj += 0.5 * d->qvel[i] * M[i * m->nv + j] * d->qvel[j];
    const double* f = d->site_xpos + 3 * foot;
    double pe_mj = 0.0;
    for (int b = 1; b < m->nbody; ++b) pe_mj += m->body_mass[b] * 9.81 * (d->xipos[3 * b + 2] - f[2]);
    // The robot file's q: the stance shin's direction (foot -> knee) and the hinges' qpos; q0's
    // rate is the shin's angular velocity about the plane's normal (-y: x forward, z up).
    mj_jacBody(m, d, nullptr, jacr.data(), shin);
    double omega = 0.0;
    for (int i = 0; i < m->nv; ++i) omega += -jacr[m->nv + i] * d->qvel[i];
    const double* kp = d->xanchor + 3 * knee;
    VectorN q(5), qdot(5);
    q[0] = std::atan2(kp[2] - f[2], kp[0] - f[0]) - robot.joints[0].offset_rad;
    qdot[0] = omega;
    for (int j = 1; j < 5; ++j) {
      const int id = mj_name2id(m, mjOBJ_JOINT, robot.joints[j].name.c_str());
      q[j] = d->qpos[m->jnt_qposadr[id]];
      qdot[j] = d->qvel[m->jnt_dofadr[id]];
    }
    const double ke = dyn.kineticEnergy(q, qdot), pe = dyn.potentialEnergy(q);
    worst_energy = std::max({worst_energy, std::abs(ke - ke_mj) / ke_mj, std::abs(pe - pe_mj) / std::abs(pe_mj)});
    const Posture posture = dyn.posture(q);
    for (int j = 1; j < 5; ++j) {
      const double* p = d->xanchor + 3 * mj_name2id(m, mjOBJ_JOINT, robot.joints[j].name.c_str());
      worst_point = std::max(worst_point, (posture.joint[j] - Point2(p[0] - f[0], p[2] - f[2])).norm());
    }
    const double* left = d->site_xpos + 3 * mj_name2id(m, mjOBJ_SITE, "foot_left");
    worst_point = std::max(worst_point, (posture.swing_contact - Point2(left[0] - f[0], left[2] - f[2])).norm());
  }
  mj_deleteData(d);
  mj_deleteModel(m);
  std::printf("third-party walker: max rel. energy difference %.3g, max joint position difference %.3g m\n", worst_energy,
              worst_point);
  CHECK(worst_energy < 1e-12);
  CHECK(worst_point < 1e-12);
}

TEST_CASE("what cannot be a planar robot file is refused, naming the joint, body or option", "[import]") {
  registerForeignModelReaders();
  const std::string walker = readFile(kWalker);
  const auto variant = [&](const std::string& from, const std::string& to) {
    const std::string text = std::regex_replace(walker, std::regex(from), to, std::regex_constants::format_first_only);
    REQUIRE(text != walker);
    return writeFile("variant.xml", text);
  };
  ImportOptions pinned;
  pinned.contact = "shin";
  pinned.contact_point = "foot";
  CHECK_THROWS_WITH(importRobotFile(kWalker, {}), Catch::Contains("floating base (rootx, rootz, rooty)") &&
                                                       Catch::Contains("--contact LINK"));
  ImportOptions no_point;
  no_point.contact = "shin";
  CHECK_THROWS_WITH(importRobotFile(kWalker, no_point), Catch::Contains("a site of link 'shin' (foot)"));
  ImportOptions bad_link = pinned;
  bad_link.contact = "shinn";
  CHECK_THROWS_WITH(importRobotFile(kWalker, bad_link), Catch::Contains("no body named 'shinn'") && Catch::Contains("shin_left"));
  CHECK_THROWS_WITH(importRobotFile(variant("<joint name=\"knee_left\" range", "<joint name=\"knee_left\" axis=\"0 -1 0.2\" range"), pinned),
                    Catch::Contains("joint 'knee_left' turns about an axis") && Catch::Contains("parallel axes"));
  CHECK_THROWS_WITH(importRobotFile(variant("<body name=\"thigh_left\" pos=\"0 0 0\"", "<body name=\"thigh_left\" pos=\"0 0.1 0\""), pinned),
                    Catch::Contains("joint 'hip_left' is 0.1 m off the plane of motion"));
  CHECK_THROWS_WITH(importRobotFile(variant("<joint name=\"knee\" range=\"-130 0\"/>", "<joint name=\"knee\" type=\"slide\" axis=\"0 0 1\" limited=\"false\"/>"), pinned),
                    Catch::Contains("joint 'knee' is not a hinge"));
  CHECK_THROWS_WITH(importRobotFile(variant("<motor name=\"knee_left\" joint=\"knee_left\" gear=\"150\"/>", ""), pinned),
                    Catch::Contains("joint 'knee_left' has no actuator"));
  CHECK_THROWS_WITH(importRobotFile(variant("fromto=\"0 0 0 0 0 -0.4\" mass=\"3.2\"/>\n          <site name=\"foot_left\"",
                                            "fromto=\"0 0 0 0 0 -0.4\" mass=\"3.3\"/>\n          <site name=\"foot_left\""), pinned),
                    Catch::Contains("no swing leg mirrors the stance leg") && Catch::Contains("--mirror"));
  ImportOptions mirror = pinned;
  mirror.mirror = {{"thigh", "thigh_left"}};
  CHECK_THROWS_WITH(importRobotFile(kWalker, mirror), Catch::Contains("does not pair the stance link 'shin'"));
  CHECK_THROWS_WITH(importRobotFile(variant("gravity=\"0 0 -9.81\"", "gravity=\"0 1 -9.81\""), pinned),
                    Catch::Contains("gravity (the model's <option gravity>) is not in the plane of motion"));
  CHECK_THROWS_WITH(importRobotFile(writeFile("broken.xml", "<mujoco><worldbody><body></mujoco>"), {}),
                    Catch::Contains("MuJoCo cannot load this MJCF file"));
  CHECK_THROWS_WITH(importRobotFile(writeFile("broken.urdf", "<robot name='x'><link name='a'/><joint name='j'/></robot>"), {}),
                    Catch::Contains("not a valid URDF"));
}

TEST_CASE("biped import writes the robot file, and a robot without gains files runs no built-in controller, by name", "[import][cli]") {
  const fs::path out = scratch() / "walker.toml";
  const auto r = test::runBiped("import " + kWalker + " --contact shin --contact-point foot --out " + out.string());
  CHECK(r.status == 0);
  CHECK_THAT(r.output, Catch::Contains("wrote " + out.string()) && Catch::Contains("robot 'five_link_walker', 5 joints"));
  CHECK(loadRobotDescription(out.string()).dof() == 5);
  const auto refused = test::runBiped("import " + kWalker + " --out " + out.string());
  CHECK(refused.status == kExitInputError);
  CHECK_THAT(refused.output, Catch::Contains("biped: error:") && Catch::Contains("floating base"));
  const auto bad_mirror = test::runBiped("import " + kWalker + " --contact shin --contact-point foot --mirror thigh --out " + out.string());
  CHECK_THAT(bad_mirror.output, Catch::Contains("--mirror") && Catch::Contains("STANCE_LINK:SWING_LINK"));
  const auto no_gains = test::runBiped("simulate --robot " + out.string() +
                                       " --gait hold --controller ctc --set mode=single-support --set duration=0.1 --out " +
                                       (scratch() / "run").string());
  CHECK(no_gains.status == kExitInputError);
  CHECK_THAT(no_gains.output, Catch::Contains("controller 'ctc' needs the gains files of robot 'five_link_walker'") &&
                                  Catch::Contains("controllers/gains/five_link_walker.toml"));
  // A pinned model loads directly: the exported RABBIT.
  const std::string rabbit = writeFile("rabbit.xml", exportMjcf(loadRobotDescription(rabbitRobotPath()), Stance::Right));
  const auto model = test::runBiped("model --robot " + rabbit + " --q 1.6,0,0,0.3,-0.6");
  CHECK(model.status == 0);
  CHECK_THAT(model.output, Catch::Contains("rabbit"));
}

}  // namespace biped

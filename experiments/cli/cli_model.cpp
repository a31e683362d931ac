#include "experiments/cli/cli_model.hpp"

#include "biped/dynamics/biped_dynamics.hpp"
#include "experiments/cli/cli_common.hpp"
#include "experiments/engine/json_values.hpp"
#include "experiments/report/svg_canvas.hpp"

#include <iostream>
#include <memory>

namespace biped {

namespace {

struct ModelOptions {
  std::vector<double> q, qdot;
  double t = 0.0;
  std::string stance = "right";
  std::string robot = defaultRobotPath();
  double alpha = 1.0, beta = 1.0;
  std::string mass_policy;  // empty: the robot file's
  double mass_floor = -1.0;
  std::string svg;
};

void drawPosture(const Posture& p, const std::string& path) {
  double x_min = 0, x_max = 0, y_max = 0;
  for (int i = 0; i < p.n; ++i)
    for (const Point2& pt : {p.joint[i], p.end[i]}) {
      x_min = std::min(x_min, pt.x());
      x_max = std::max(x_max, pt.x());
      y_max = std::max(y_max, pt.y());
    }
  SvgCanvas canvas(x_min - 0.35, x_max + 0.35, -0.08, y_max + 0.08, 400.0);
  canvas.ground();
  canvas.stickFigure(p, Point2::Zero(), 1.0, true, true);
  canvas.save(path);
}

void runModel(const ModelOptions& o) {
  RobotDescription robot = loadRobotDescription(o.robot);
  if (!o.mass_policy.empty()) robot.mass_policy = massPolicyFromString(o.mass_policy);
  if (o.mass_floor > 0) robot.mass_floor_kg = o.mass_floor;
  const Stance stance = stanceFromString(o.stance);
  const VectorN q = toJointVector(o.q, robot.dof(), "--q");
  const VectorN qdot = o.qdot.empty() ? VectorN::Zero(robot.dof()) : toJointVector(o.qdot, robot.dof(), "--qdot");
  const BipedDynamics dyn(robot, stance, {o.alpha, o.beta});

  DynamicsTerms nom(robot.dof()), act(robot.dof());
  dyn.nominal(q, qdot, nom);
  const ActualMasses masses = dyn.actualMasses(o.t);  // throws per the mass policy
  dyn.actual(o.t, q, qdot, act);
  const Posture p = dyn.posture(q);

  nlohmann::ordered_json j;
  j["q"] = toJson(q);
  j["qdot"] = toJson(qdot);
  j["t"] = o.t;
  j["stance"] = toString(stance);
  // points: the joints 0..n-1 and the swing contact; com: the tree links' centres of mass.
  j["points"] = nlohmann::ordered_json::array();
  for (int i = 0; i < p.n; ++i) j["points"].push_back(toJson(p.joint[i]));
  j["points"].push_back(toJson(p.swing_contact));
  j["com"] = nlohmann::ordered_json::array();
  for (int i = 0; i < p.n; ++i) j["com"].push_back(toJson(p.com[i]));
  // Per link of the tree (position i), world coordinates with the pivot at the origin.
  j["links"] = nlohmann::ordered_json::array();
  for (int i = 0; i < p.n; ++i)
    j["links"].push_back({{"name", robot.links[dyn.chain().physical_link[i]].name},
                          {"proximal", toJson(p.joint[i])},
                          {"distal", toJson(p.end[i])},
                          {"com", toJson(p.com[i])}});
  j["swing_contact"] = toJson(p.swing_contact);
  j["joint_names"] = nlohmann::ordered_json::array();
  for (const JointData& joint : robot.joints) j["joint_names"].push_back(joint.name);
  j["M"] = toJson(nom.M);
  j["C"] = toJson(nom.C);
  j["G"] = toJson(nom.G);
  j["F"] = toJson(nom.F);
  j["M_actual"] = toJson(act.M);
  j["C_actual"] = toJson(act.C);
  j["G_actual"] = toJson(act.G);
  j["F_actual"] = toJson(act.F);
  j["masses_actual"] = toJson(masses.kg);
  // Tree order, kg m^2: gear_ratio^2 rotor_inertia of each position's physical joint, in M and M_actual.
  j["reflected_rotor_inertia"] = toJson(dyn.chain().armature_kgm2);
  j["kinetic_energy"] = dyn.kineticEnergy(q, qdot);
  j["potential_energy"] = dyn.potentialEnergy(q);
  // What produced these numbers, so the output stands on its own.
  j["disturbance"] = toJson(dyn.disturbance(o.t));
  j["robot"] = robot.source;
  j["alpha"] = o.alpha;
  j["beta"] = o.beta;
  j["mass_policy"] = toString(robot.mass_policy);
  j["mass_floor"] = robot.mass_floor_kg;
  j["clamped_links"] = nlohmann::ordered_json::array();
  for (int pos = 0; pos < robot.dof(); ++pos)
    if (masses.clamped_mask & (1u << pos))
      j["clamped_links"].push_back(robot.links[dyn.chain().physical_link[pos]].name);
  j["masses_order"] = "tree positions 1.." + std::to_string(robot.dof()) + " from the stance contact";
  std::cout << j.dump(1) << "\n";
  if (!o.svg.empty()) drawPosture(p, o.svg);
}

}  // namespace

void addModelCommand(CLI::App& app) {
  auto o = std::make_shared<ModelOptions>();
  CLI::App* cmd = app.add_subcommand(
      "model", "Print the robot's kinematics and nominal and actual dynamics at one state as JSON");
  addJointVectorOption(*cmd, "--q", o->q, "joint angles q0..q(n-1) in rad (the robot file's coordinates)", -100.0, 100.0)
      ->required();
  addJointVectorOption(*cmd, "--qdot", o->qdot, "joint velocities in rad/s (default all zero)", -1e4, 1e4);
  cmd->add_option("--t", o->t, "time in s at which the actual masses and disturbance are evaluated")
      ->check(numberIn(0.0, 1e6))
      ->capture_default_str();
  cmd->add_option("--stance", o->stance, "stance leg")->check(CLI::IsMember(enumChoices(kStanceNames)))->capture_default_str();
  cmd->add_option("--robot", o->robot, "robot file (TOML) or shipped robot name")->transform(dataFile(DataFileKind::Robot))->capture_default_str();
  cmd->add_option("--alpha", o->alpha, "uncertainty level: scales actual minus nominal model (0 nominal, 1 paper)")
      ->check(numberIn(0.0, 1e3))
      ->capture_default_str();
  cmd->add_option("--beta", o->beta, "disturbance scale (0 none, 1 paper)")->check(numberIn(0.0, 1e3))->capture_default_str();
  cmd->add_option("--mass-policy", o->mass_policy, "override the robot file's actual_model.mass_policy")
      ->check(CLI::IsMember(enumChoices(kMassPolicyNames)));
  cmd->add_option("--mass-floor", o->mass_floor, "override actual_model.mass_floor in kg (used by clamp)")
      ->check(numberIn(0.0, 1e5, LowerBound::Exclusive));
  cmd->add_option("--svg", o->svg, "also draw the posture (links, joints, centres of mass, ground) to this SVG file");
  cmd->callback([o] { runModel(*o); });
}

}  // namespace biped

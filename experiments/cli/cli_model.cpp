#include "experiments/cli/cli_model.hpp"

#include "biped/dynamics/biped_dynamics.hpp"
#include "experiments/cli/cli_common.hpp"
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
  for (const Point2& pt : p.points) {
    x_min = std::min(x_min, pt.x());
    x_max = std::max(x_max, pt.x());
    y_max = std::max(y_max, pt.y());
  }
  y_max = std::max(y_max, p.head.y());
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
  const Vector9 q = toVector9(o.q);
  const Vector9 qdot = o.qdot.empty() ? Vector9::Zero() : toVector9(o.qdot);
  const BipedDynamics dyn(robot, stance, {o.alpha, o.beta});

  DynamicsTerms nom, act;
  dyn.nominal(q, qdot, nom);
  const ActualMasses masses = dyn.actualMasses(o.t);  // throws per the mass policy
  dyn.actual(o.t, q, qdot, act);
  const Posture p = dyn.posture(q);

  nlohmann::ordered_json j;
  j["q"] = toJson(q);
  j["qdot"] = toJson(qdot);
  j["t"] = o.t;
  j["stance"] = toString(stance);
  j["points"] = nlohmann::ordered_json::array();
  for (const Point2& pt : p.points) j["points"].push_back(toJson(pt));
  j["com"] = nlohmann::ordered_json::array();
  for (const Point2& c : p.com) j["com"].push_back(toJson(c));
  j["M"] = toJson(nom.M);
  j["C"] = toJson(nom.C);
  j["G"] = toJson(nom.G);
  j["F"] = toJson(nom.F);
  j["M_actual"] = toJson(act.M);
  j["C_actual"] = toJson(act.C);
  j["G_actual"] = toJson(act.G);
  j["F_actual"] = toJson(act.F);
  j["masses_actual"] = toJson(masses.kg);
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
  for (int pos = 0; pos < kLinks; ++pos)
    if (masses.clamped_mask & (1u << pos)) j["clamped_links"].push_back(kLinkNames[dyn.chain().physical_link[pos]]);
  j["masses_order"] = "chain positions 1..9 from the stance toe tip";
  std::cout << j.dump(1) << "\n";
  if (!o.svg.empty()) drawPosture(p, o.svg);
}

}  // namespace

void addModelCommand(CLI::App& app) {
  auto o = std::make_shared<ModelOptions>();
  CLI::App* cmd = app.add_subcommand(
      "model", "Print the robot's kinematics and nominal and actual dynamics at one state as JSON");
  addVector9Option(*cmd, "--q", o->q, "joint angles q0..q8 in rad (paper's relative angles)")->required();
  addVector9Option(*cmd, "--qdot", o->qdot, "joint velocities in rad/s (default all zero)");
  cmd->add_option("--t", o->t, "time in s at which the actual masses and disturbance are evaluated")
      ->capture_default_str();
  cmd->add_option("--stance", o->stance, "stance leg")->check(CLI::IsMember({"right", "left"}))->capture_default_str();
  cmd->add_option("--robot", o->robot, "robot description (TOML)")->check(CLI::ExistingFile)->capture_default_str();
  cmd->add_option("--alpha", o->alpha, "uncertainty level: scales actual minus nominal model (0 nominal, 1 paper)")
      ->check(CLI::Range(0.0, 1e6))
      ->capture_default_str();
  cmd->add_option("--beta", o->beta, "disturbance scale (0 none, 1 paper)")->check(CLI::Range(0.0, 1e6))->capture_default_str();
  cmd->add_option("--mass-policy", o->mass_policy, "override the robot file's actual_model.mass_policy")
      ->check(CLI::IsMember({"error", "clamp", "allow"}));
  cmd->add_option("--mass-floor", o->mass_floor, "override actual_model.mass_floor in kg (used by clamp)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--svg", o->svg, "also draw the posture (links, joints, centres of mass, ground) to this SVG file");
  cmd->callback([o] { runModel(*o); });
}

}  // namespace biped

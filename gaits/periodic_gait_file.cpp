#include "gaits/periodic_gait_file.hpp"

#include "biped/support/number_text.hpp"
#include "biped/support/text_file.hpp"
#include "biped/support/toml_keys.hpp"

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

namespace biped::gaits {

namespace {

std::string list(const std::vector<double>& v) {
  std::string text = "[";
  for (std::size_t i = 0; i < v.size(); ++i) text += (i ? ", " : "") + shortestText(v[i] + 0.0);
  return text + "]";
}

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char ch : s) out += (ch == '"' || ch == '\\') ? std::string("\\") + ch : std::string(1, ch);
  return out + "\"";
}

}  // namespace

std::string gaitFileText(const PeriodicGaitDesign& d, const RobotDescription& robot) {
  std::ostringstream os;
  const GaitDesignRequest& r = d.request;
  const OrbitSummary& o = d.orbit;
  os << "# A periodic gait for the zero dynamics, written by `biped gait optimize` (docs/gaits.md).\n"
     << "# [constraints] define the gait; [orbit] and [solver] are the record of the design.\n"
     << "kind = \"hybrid-zero-dynamics\"\n"
     << "robot = " << quoted(d.robot_name) << "\n"
     << "robot_file = " << quoted(d.robot_path) << "\n\n"
     << "[constraints]\n"
     << "# theta = phase . q: the contact-to-hip line's angle, linearised at the standing posture\n"
     << "phase = " << list(d.phase) << "\n"
     << "theta_plus = " << shortestText(d.theta_plus_rad) << "    # rad, just after an impact\n"
     << "theta_minus = " << shortestText(d.theta_minus_rad) << "   # rad, just before the next\n"
     << "degree = " << d.alpha.cols() - 1 << "\n"
     << "# alpha: joint q_j = sum_k alpha[j][k] C(M,k) s^k (1-s)^(M-k), s = (theta - theta+) / (theta- - theta+)\n"
     << "[constraints.alpha]\n";
  for (int r_ = 0; r_ < d.alpha.rows(); ++r_) {
    std::vector<double> row(d.alpha.cols());
    for (int k = 0; k < d.alpha.cols(); ++k) row[k] = d.alpha(r_, k);
    os << robot.joints[r_ + 1].name << " = " << list(row) << "\n";
  }
  os << "\n[request]\n"
     << "degree = " << r.degree << "\n"
     << "grid_intervals = " << r.grid_intervals << "\n"
     << "step_length = " << shortestText(r.step_length_m) << "\n"
     << "speed = " << shortestText(r.speed_mps) << "\n"
     << "multiplier_bound = " << shortestText(r.multiplier_bound) << "\n"
     << "friction_coefficient = " << shortestText(r.friction_coefficient) << "\n"
     << "min_normal_force_fraction = " << shortestText(r.min_normal_force_fraction) << "\n"
     << "swing_clearance = " << shortestText(r.swing_clearance_m) << "\n"
     << "min_phase_rate_fraction = " << shortestText(r.min_phase_rate_fraction) << "\n"
     << "max_joint_speed = " << shortestText(r.max_joint_speed_radps) << "\n"
     << "max_torso_lean = " << shortestText(r.max_torso_lean_rad) << "\n"
     << "max_torque = " << shortestText(r.max_torque_Nm) << "\n"
     << "max_evaluations = " << r.max_evaluations << "\n"
     << "tolerance = " << shortestText(r.tolerance) << "\n"
     << "constraint_tolerance = " << shortestText(r.constraint_tolerance) << "\n"
     << "\n[orbit]\n"
     << "multiplier = " << shortestText(o.multiplier) << "\n"
     << "delta = " << shortestText(o.delta) << "\n"
     << "zeta_plus = " << shortestText(o.zeta_plus) << "          # kg^2 m^4 / s^2\n"
     << "thetadot_plus = " << shortestText(o.thetadot_plus_radps) << "      # rad/s\n"
     << "step_period = " << shortestText(o.step_period_s) << "        # s\n"
     << "step_length = " << shortestText(o.step_length_m) << "        # m\n"
     << "speed = " << shortestText(o.speed_mps) << "              # m/s\n"
     << "min_normal_force = " << shortestText(o.min_normal_force_N) << "   # N\n"
     << "peak_friction_ratio = " << shortestText(o.peak_friction_ratio) << "\n"
     << "impulse_friction_ratio = " << shortestText(o.impulse_friction_ratio) << "\n"
     << "old_contact_lift = " << shortestText(o.old_contact_lift_mps) << "   # m/s\n"
     << "min_swing_clearance = " << shortestText(o.min_swing_clearance_m) << "   # m, for 0.1 <= s <= 0.9\n"
     << "cost = " << shortestText(o.cost) << "               # integral of |tau|^2 dt per m, N^2 m s\n"
     << "peak_torque = " << list(o.peak_torque_Nm) << "   # N m\n"
     << "# constraints exceeded between the design grid's points (200 intervals; scaled excess)\n"
     << "between_grid_excess = " << quoted(o.between_grid_excess) << "\n"
     << "\n[solver]\n"
     << "name = " << quoted(d.solver.name) << "\n"
     << "status = " << quoted(d.solver.status) << "\n"
     << "evaluations = " << d.solver.evaluations << "\n"
     << "starts = " << d.solver.starts << "\n"
     << "time = " << shortestText(d.solver.time_s) << "   # s, wall\n"
     << "max_violation = " << shortestText(d.solver.max_violation) << "\n"
     << "active_constraints = " << quoted(d.solver.active_constraint) << "\n";
  return os.str();
}

void writeGaitFile(const PeriodicGaitDesign& design, const RobotDescription& robot, const std::string& path) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw GaitFileError(path + ": cannot write the gait file");
  out << gaitFileText(design, robot);
  if (!out) throw GaitFileError(path + ": write failed");
}

PeriodicGaitDesign readGaitFile(const std::string& path, const RobotDescription& robot) {
  const std::optional<std::string> text = readConfigurationFile(path);
  if (!text) throw GaitFileError(path + ": cannot open the gait file");
  toml::table root;
  try {
    root = toml::parse(*text, path);
  } catch (const toml::parse_error& e) {
    std::ostringstream os;
    os << path << ": not valid TOML: " << e.description() << " (line " << e.source().begin.line << ")";
    throw GaitFileError(os.str());
  }
  const auto fail = [&](const std::string& key, const std::string& what) -> GaitFileError {
    return GaitFileError(path + ": " + key + ": " + what);
  };
  if (auto unknown = findUnknownKey(root, {"kind", "robot", "robot_file", "constraints", "request", "orbit", "solver"}))
    throw fail(unknown->key, unknown->message);
  if (root["kind"].value<std::string>() != std::optional<std::string>("hybrid-zero-dynamics"))
    throw fail("kind", "must be \"hybrid-zero-dynamics\"");
  PeriodicGaitDesign d;
  d.robot_name = root["robot"].value_or(std::string());
  d.robot_path = root["robot_file"].value_or(std::string());
  if (d.robot_name != robot.name)
    throw fail("robot", "the gait is for robot '" + d.robot_name + "', not '" + robot.name + "' (" + robot.source + ")");
  const toml::table* c = root["constraints"].as_table();
  if (!c) throw fail("constraints", "missing table");
  if (auto unknown = findUnknownKey(*c, {"phase", "theta_plus", "theta_minus", "degree", "alpha"}))
    throw fail("constraints." + unknown->key, unknown->message);
  const auto number = [&](auto node, const std::string& key) {
    const std::optional<double> v = node.template value<double>();
    if (!v || !std::isfinite(*v)) throw fail(key, "must be a finite number");
    return *v;
  };
  const auto numbers = [&](auto node, const std::string& key, std::size_t size) {
    const toml::array* a = node.as_array();
    if (!a || a->size() != size) throw fail(key, "must be a list of " + std::to_string(size) + " numbers");
    std::vector<double> out;
    for (std::size_t i = 0; i < a->size(); ++i) {
      const std::optional<double> v = (*a)[i].value<double>();
      if (!v || !std::isfinite(*v)) throw fail(key, "entry " + std::to_string(i) + " must be a finite number");
      out.push_back(*v);
    }
    return out;
  };
  const toml::table& ct = *c;
  const int n = robot.dof();
  d.phase = numbers(ct["phase"], "constraints.phase", n);
  if (d.phase[0] == 0.0) throw fail("constraints.phase", "entry 0 must not be 0 (the phase must depend on q0)");
  d.theta_plus_rad = number(ct["theta_plus"], "constraints.theta_plus");
  d.theta_minus_rad = number(ct["theta_minus"], "constraints.theta_minus");
  if (d.theta_plus_rad == d.theta_minus_rad) throw fail("constraints.theta_minus", "must differ from theta_plus");
  const std::optional<int64_t> degree = ct["degree"].value<int64_t>();
  if (!degree || *degree < 2 || *degree > kMaxBezierDegree)
    throw fail("constraints.degree", "must be an integer in 2.." + std::to_string(kMaxBezierDegree));
  const toml::table* alpha = ct["alpha"].as_table();
  if (!alpha) throw fail("constraints.alpha", "missing table (one list per actuated joint)");
  std::set<std::string> joint_names;
  for (int j = 1; j < n; ++j) joint_names.insert(robot.joints[j].name);
  if (auto unknown = findUnknownKey(*alpha, joint_names)) throw fail("constraints.alpha." + unknown->key, unknown->message);
  d.alpha.resize(n - 1, *degree + 1);
  for (int j = 1; j < n; ++j) {
    const std::string key = "constraints.alpha." + robot.joints[j].name;
    const auto row = numbers((*alpha)[robot.joints[j].name], key, *degree + 1);
    for (int k = 0; k <= *degree; ++k) d.alpha(j - 1, k) = row[k];
  }
  // The record: read what is there, for reports (not needed to run the gait).
  if (const toml::table* r = root["request"].as_table()) {
    GaitDesignRequest& q = d.request;
    q.degree = static_cast<int>((*r)["degree"].value_or<int64_t>(q.degree));
    q.grid_intervals = static_cast<int>((*r)["grid_intervals"].value_or<int64_t>(q.grid_intervals));
    q.step_length_m = (*r)["step_length"].value_or(q.step_length_m);
    q.speed_mps = (*r)["speed"].value_or(q.speed_mps);
    q.multiplier_bound = (*r)["multiplier_bound"].value_or(q.multiplier_bound);
    q.friction_coefficient = (*r)["friction_coefficient"].value_or(q.friction_coefficient);
    q.min_normal_force_fraction = (*r)["min_normal_force_fraction"].value_or(q.min_normal_force_fraction);
    q.swing_clearance_m = (*r)["swing_clearance"].value_or(q.swing_clearance_m);
    q.min_phase_rate_fraction = (*r)["min_phase_rate_fraction"].value_or(q.min_phase_rate_fraction);
    q.max_joint_speed_radps = (*r)["max_joint_speed"].value_or(q.max_joint_speed_radps);
    q.max_torso_lean_rad = (*r)["max_torso_lean"].value_or(q.max_torso_lean_rad);
    q.max_torque_Nm = (*r)["max_torque"].value_or(q.max_torque_Nm);
    q.max_evaluations = static_cast<int>((*r)["max_evaluations"].value_or<int64_t>(q.max_evaluations));
    q.tolerance = (*r)["tolerance"].value_or(q.tolerance);
    q.constraint_tolerance = (*r)["constraint_tolerance"].value_or(q.constraint_tolerance);
  }
  if (const toml::table* o = root["orbit"].as_table()) {
    OrbitSummary& s = d.orbit;
    s.multiplier = (*o)["multiplier"].value_or(0.0);
    s.delta = (*o)["delta"].value_or(0.0);
    s.zeta_plus = (*o)["zeta_plus"].value_or(0.0);
    s.thetadot_plus_radps = (*o)["thetadot_plus"].value_or(0.0);
    s.step_period_s = (*o)["step_period"].value_or(0.0);
    s.step_length_m = (*o)["step_length"].value_or(0.0);
    s.speed_mps = (*o)["speed"].value_or(0.0);
    s.min_normal_force_N = (*o)["min_normal_force"].value_or(0.0);
    s.peak_friction_ratio = (*o)["peak_friction_ratio"].value_or(0.0);
    s.impulse_friction_ratio = (*o)["impulse_friction_ratio"].value_or(0.0);
    s.old_contact_lift_mps = (*o)["old_contact_lift"].value_or(0.0);
    s.min_swing_clearance_m = (*o)["min_swing_clearance"].value_or(0.0);
    s.cost = (*o)["cost"].value_or(0.0);
    s.between_grid_excess = (*o)["between_grid_excess"].value_or(std::string());
    if (const toml::array* a = (*o)["peak_torque"].as_array())
      for (const auto& v : *a) s.peak_torque_Nm.push_back(v.value_or(0.0));
  }
  if (const toml::table* s = root["solver"].as_table()) {
    d.solver.name = (*s)["name"].value_or(std::string());
    d.solver.status = (*s)["status"].value_or(std::string());
    d.solver.evaluations = static_cast<int>((*s)["evaluations"].value_or<int64_t>(0));
    d.solver.starts = static_cast<int>((*s)["starts"].value_or<int64_t>(1));
    d.solver.time_s = (*s)["time"].value_or(0.0);
    d.solver.max_violation = (*s)["max_violation"].value_or(0.0);
    d.solver.active_constraint = (*s)["active_constraints"].value_or(std::string());
  }
  return d;
}

}  // namespace biped::gaits

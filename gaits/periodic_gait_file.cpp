#include "gaits/periodic_gait_file.hpp"

#include "biped/support/atomic_file.hpp"
#include "biped/support/number_text.hpp"
#include "gaits/gait_design_limits.hpp"

#include <fstream>
#include <limits>
#include <sstream>
#include <vector>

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
     << "max_friction_ratio = " << shortestText(r.max_friction_ratio) << "\n"
     << "min_normal_force_fraction = " << shortestText(r.min_normal_force_fraction) << "\n"
     << "swing_clearance = " << shortestText(r.swing_clearance_m) << "\n"
     << "min_phase_rate_fraction = " << shortestText(r.min_phase_rate_fraction) << "\n"
     << "min_lift_speed_fraction = " << shortestText(r.min_lift_speed_fraction) << "\n"
     << "joint_limit_margin = " << shortestText(r.joint_limit_margin_rad) << "   # rad\n"
     << "max_joint_speed = " << shortestText(r.max_joint_speed_radps) << "\n"
     << "max_torso_lean = " << shortestText(r.max_torso_lean_rad) << "\n"
     << "max_torque = " << shortestText(r.max_torque_Nm) << "\n"
     << "torque_limit_margin = " << shortestText(r.torque_limit_margin) << "   # of each torque limit\n"
     << "robot_torque_limits = " << (r.robot_torque_limits ? "true" : "false") << "\n"
     << "robust_alpha = " << shortestText(r.robust_alpha) << "\n"
     << "robust_instants = " << r.robust_instants << "\n"
     << "objective = " << quoted(objectiveName(r.objective)) << "\n"
     << "max_mesh_refinements = " << r.max_mesh_refinements << "\n"
     << "max_evaluations = " << r.max_evaluations << "\n"
     << "tolerance = " << shortestText(r.tolerance) << "\n"
     << "constraint_tolerance = " << shortestText(r.constraint_tolerance) << "\n"
     << "\n[ground]\n"
     << "# the floor the gait is for: a run on another one says so in its summary\n"
     << "friction_coefficient = " << shortestText(r.ground.friction_coefficient) << "\n"
     << "min_normal_force = " << shortestText(r.ground.min_normal_force_N) << "   # N\n"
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
     << "cost_of_transport = " << shortestText(o.cost_of_transport) << "   # positive joint work / (m g d)\n"
     << "peak_torque = " << list(o.peak_torque_Nm) << "   # N m\n"
     << "# the verification: every constraint on check_intervals intervals of the phase; those exceeded\n"
     << "# between the design's points, with their worst scaled excess\n"
     << "check_intervals = " << o.check_intervals << "\n"
     << "between_grid_excess = " << quoted(o.between_grid_excess) << "\n"
     << "max_between_grid_excess = " << shortestText(o.max_between_grid_excess) << "\n"
     << "\n[solver]\n"
     << "name = " << quoted(d.solver.name) << "\n"
     << "status = " << quoted(d.solver.status) << "\n"
     << "evaluations = " << d.solver.evaluations << "\n"
     << "starts = " << d.solver.starts << "\n"
     << "mesh_intervals = " << d.solver.mesh_intervals << "   # the grid solved on\n"
     << "time = " << shortestText(d.solver.time_s) << "   # s, wall\n"
     << "max_violation = " << shortestText(d.solver.max_violation) << "\n"
     << "active_constraints = " << quoted(d.solver.active_constraint) << "\n";
  return os.str();
}

void writeGaitFile(const PeriodicGaitDesign& design, const RobotDescription& robot, const std::string& path) {
  try {
    writeFileAtomically(path, gaitFileText(design, robot));
  } catch (const std::runtime_error& e) {
    throw GaitFileError(e.what());
  }
}

namespace {

// A field of a record table, read when present (an absent one keeps its value).
struct NumberField {
  const char* key;
  double* target;
  double lo = -kNoBound, hi = kNoBound;
};
struct IntegerField {
  const char* key;
  int* target;
  int lo, hi;
};
struct StringField {
  const char* key;
  std::string* target;
};

// The fields given, and `other_keys` (which the caller reads), are the only keys of `t`.
void readFields(const TomlTable& t, const std::vector<NumberField>& numbers, const std::vector<IntegerField>& integers,
                const std::vector<StringField>& strings, const std::vector<std::string>& other_keys = {}) {
  std::vector<std::string> keys;
  for (const IntegerField& f : integers) keys.push_back(f.key);
  for (const NumberField& f : numbers) keys.push_back(f.key);
  for (const StringField& f : strings) keys.push_back(f.key);
  keys.insert(keys.end(), other_keys.begin(), other_keys.end());
  t.allowOnly(keys);
  for (const NumberField& f : numbers)
    if (const std::optional<TomlValue> v = t.find(f.key)) *f.target = v->number(f.lo, f.hi);
  for (const IntegerField& f : integers)
    if (const std::optional<TomlValue> v = t.find(f.key)) *f.target = static_cast<int>(v->integer(f.lo, f.hi));
  for (const StringField& f : strings)
    if (const std::optional<TomlValue> v = t.find(f.key)) *f.target = v->string();
}

// Which gait, for which robot: only the robot's name must match (the path is the record's).
void readGaitHeader(const TomlTable& root, const RobotDescription& robot, PeriodicGaitDesign& d) {
  if (root.string("kind") != "hybrid-zero-dynamics") root.failAt("kind", "must be \"hybrid-zero-dynamics\"");
  d.robot_name = root.string("robot");
  if (d.robot_name != robot.name)
    root.failAt("robot", "the gait is for robot '" + d.robot_name + "', not '" + robot.name + "' (" + robot.source + ")");
  if (const std::optional<TomlValue> file = root.find("robot_file")) d.robot_path = file->string();
}

// The gait itself: the phase variable, its range over a step, and the Bezier coefficients.
void readConstraints(const TomlTable& c, const RobotDescription& robot, PeriodicGaitDesign& d) {
  c.allowOnly({"phase", "theta_plus", "theta_minus", "degree", "alpha"});
  const int n = robot.dof();
  d.phase = c.numbers("phase", n);
  if (d.phase[0] == 0.0) c.failAt("phase", "entry 0 must not be 0 (the phase must depend on q0)");
  d.theta_plus_rad = c.number("theta_plus");
  d.theta_minus_rad = c.number("theta_minus");
  if (d.theta_plus_rad == d.theta_minus_rad) c.failAt("theta_minus", "must differ from theta_plus");
  const int degree = static_cast<int>(c.integer("degree", 2, kMaxBezierDegree));
  if (!c.has("alpha")) c.failAt("alpha", "missing table (one list per actuated joint)");
  const TomlTable alpha = c.table("alpha");
  std::vector<std::string> joint_names;
  for (int j = 1; j < n; ++j) joint_names.push_back(robot.joints[j].name);
  alpha.allowOnly(joint_names);
  d.alpha.resize(n - 1, degree + 1);
  for (int j = 1; j < n; ++j) {
    const std::vector<double> row = alpha.numbers(joint_names[j - 1], degree + 1);
    for (int k = 0; k <= degree; ++k) d.alpha(j - 1, k) = row[k];
  }
}

void readOrbit(const TomlTable& t, OrbitSummary& o) {
  readFields(t,
             {{"multiplier", &o.multiplier}, {"delta", &o.delta}, {"zeta_plus", &o.zeta_plus},
              {"thetadot_plus", &o.thetadot_plus_radps}, {"step_period", &o.step_period_s},
              {"step_length", &o.step_length_m}, {"speed", &o.speed_mps}, {"min_normal_force", &o.min_normal_force_N},
              {"peak_friction_ratio", &o.peak_friction_ratio}, {"impulse_friction_ratio", &o.impulse_friction_ratio},
              {"old_contact_lift", &o.old_contact_lift_mps}, {"min_swing_clearance", &o.min_swing_clearance_m},
              {"cost", &o.cost}, {"cost_of_transport", &o.cost_of_transport},
              {"max_between_grid_excess", &o.max_between_grid_excess}},
             {{"check_intervals", &o.check_intervals, 0, 1000000}}, {{"between_grid_excess", &o.between_grid_excess}},
             {"peak_torque"});
  if (t.has("peak_torque")) o.peak_torque_Nm = t.numbers("peak_torque");
}

void readSolver(const TomlTable& t, SolverRecord& s) {
  constexpr int kMaxCount = std::numeric_limits<int>::max();
  readFields(t, {{"time", &s.time_s, 0.0}, {"max_violation", &s.max_violation}},
             {{"evaluations", &s.evaluations, 0, kMaxCount}, {"starts", &s.starts, 1, kMaxCount},
              {"mesh_intervals", &s.mesh_intervals, 0, kMaxCount}},
             {{"name", &s.name}, {"status", &s.status}, {"active_constraints", &s.active_constraint}});
}

}  // namespace

void readDesignRequest(const TomlTable& t, GaitDesignRequest& r) {
  if (t.has("friction_coefficient"))
    t.failAt("friction_coefficient",
             "is two keys now: the floor's, [ground] friction_coefficient, and the design's bound on |F_x| / F_y, "
             "max_friction_ratio (at most the floor's); move it, or write the gait again with biped gait optimize");
  readFields(t,
             {{"step_length", &r.step_length_m, 1e-3, 5.0},
              {"speed", &r.speed_mps, 0.0, 10.0},
              {"multiplier_bound", &r.multiplier_bound, 1e-3, 0.999},
              {"max_friction_ratio", &r.max_friction_ratio, 1e-3, 5.0},
              {"min_normal_force_fraction", &r.min_normal_force_fraction, 0.0, 1.0},
              {"swing_clearance", &r.swing_clearance_m, 0.0, 1.0},
              {"min_phase_rate_fraction", &r.min_phase_rate_fraction, 0.0, 0.99},
              {"min_lift_speed_fraction", &r.min_lift_speed_fraction, 0.0, 1.0},
              {"joint_limit_margin", &r.joint_limit_margin_rad, 0.0, 0.5},
              {"max_joint_speed", &r.max_joint_speed_radps, 0.1, 1000.0},
              {"max_torso_lean", &r.max_torso_lean_rad, 0.0, 3.1416},
              {"max_torque", &r.max_torque_Nm, 0.0, 1e6},
              {"torque_limit_margin", &r.torque_limit_margin, 0.0, 0.5},
              {"robust_alpha", &r.robust_alpha, 0.0, 10.0},
              {"tolerance", &r.tolerance, 1e-14, 1e-2},
              {"constraint_tolerance", &r.constraint_tolerance, 1e-12, 1e-2}},
             {{"degree", &r.degree, 3, 12}, {"grid_intervals", &r.grid_intervals, 4, 400},
              {"max_evaluations", &r.max_evaluations, 1, 1000000},
              {"max_mesh_refinements", &r.max_mesh_refinements, 0, 4},
              {"robust_instants", &r.robust_instants, 1, 64}},
             {}, {"objective", "robot_torque_limits"});
  if (const std::optional<TomlValue> v = t.find("robot_torque_limits")) r.robot_torque_limits = v->boolean();
  if (const std::optional<TomlValue> objective = t.find("objective")) {
    const std::optional<GaitObjective> named = objectiveNamed(objective->string());
    if (!named) t.failAt("objective", "'" + objective->string() + "' is not an objective; valid: " + objectiveNames());
    r.objective = *named;
  }
  if (r.grid_intervals % 2)
    t.failAt("grid_intervals", "must be even (Simpson's rule), not " + std::to_string(r.grid_intervals));
}

void readGround(const TomlTable& t, Ground& ground) {
  readFields(t, {{"friction_coefficient", &ground.friction_coefficient, 1e-9, 1e6}, {"min_normal_force", &ground.min_normal_force_N, 0.0, 1e7}},
             {}, {});
}

PeriodicGaitDesign readGaitFile(const std::string& path, const RobotDescription& robot) {
  return withTomlErrorsAs<GaitFileError>([&] {
    const std::optional<TomlTable> root = readTomlFile(path);
    if (!root) throw TomlInputError(path + ": cannot open the gait file");
    root->allowOnly({"kind", "robot", "robot_file", "constraints", "request", "ground", "orbit", "solver"});
    PeriodicGaitDesign d;
    readGaitHeader(*root, robot, d);
    readConstraints(root->table("constraints"), robot, d);
    // The record: read what is there, for reports (not needed to run the gait).
    if (const std::optional<TomlTable> request = root->findTable("request")) readDesignRequest(*request, d.request);
    if (const std::optional<TomlTable> ground = root->findTable("ground")) readGround(*ground, d.request.ground);
    if (const std::optional<TomlTable> orbit = root->findTable("orbit")) readOrbit(*orbit, d.orbit);
    if (const std::optional<TomlTable> solver = root->findTable("solver")) readSolver(*solver, d.solver);
    return d;
  });
}

}  // namespace biped::gaits

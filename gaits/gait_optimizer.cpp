// The AD matrices of a design (up to 18 x 18 entries, each with up to kMaxVariables derivatives)
// live on the stack, beyond Eigen's default per-object check (they are a few hundred kB each,
// a few MB in all, inside the main thread's stack). No layout changes with this limit.
#define EIGEN_STACK_ALLOCATION_LIMIT 0
#include "gaits/gait_optimizer.hpp"

#include "biped/dynamics/generic_scalar_dynamics.hpp"
#include "biped/model/chain_geometry.hpp"

#include <nlopt.hpp>
#include <unsupported/Eigen/AutoDiff>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>

namespace biped::gaits {

namespace {

constexpr int kMaxVariables = 64;
using Gradient = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxVariables, 1>;
using AD = Eigen::AutoDiffScalar<Gradient>;
template <class S>
using SVec = generic::Vec<S>;

using std::abs;
using std::sqrt;

// What does not change between evaluations: the nominal model of the reference stance, the grid,
// the Bernstein basis on it, the scales that make every constraint and the cost of order one.
struct DesignContext {
  const RobotDescription* robot = nullptr;
  GaitDesignRequest request;
  ChainModel chain;
  MassDistribution md;
  double total_mass_kg = 0.0, gravity = 9.81;
  RowN phase;  // c
  int n = 0, na = 0, m = 0, grid = 0;
  int torso = 0;  // tree index of the unpaired link (its proximal joint is the hip)
  std::vector<double> s;                      // grid points in [0, 1]
  std::vector<VectorN> basis, dbasis, ddbasis;  // B_k(s_i), B_k'(s_i), B_k''(s_i), k = 0..m
  double ell = 1.0;           // m: hip height at the standing posture
  double weight = 1.0;        // N
  double zeta_scale = 1.0;    // kg^2 m^4 / s^2
  double kappa_scale = 1.0;   // kg m^2
  double velocity_scale = 1.0;  // m/s
  double cost_scale = 1.0;
  int variables() const { return na * (m - 1) + 2; }
};

// Every constraint's kind, so that a report can say which is active ("normal force at s = 0.5").
struct ConstraintNames {
  std::vector<std::string> inequality, equality;
};

template <class S>
struct Evaluation {
  S cost;
  std::vector<S> inequality;  // each <= 0 when satisfied
  std::vector<S> equality;    // each = 0
  // The design and its orbit in plain numbers.
  std::vector<VectorN> alpha;
  double theta_plus = 0.0, theta_minus = 0.0, zeta_plus = 0.0;
  double v_z_max = 0.0, v_z_minus = 0.0, kappa_mean = 0.0;
  OrbitSummary orbit;
};

template <class S>
S dotPhase(const RowN& c, const SVec<S>& v) {
  S sum = S(0.0);
  for (int i = 0; i < c.size(); ++i) sum += c[i] * v[i];
  return sum;
}

// q, Lambda = dq/dtheta and dLambda/dtheta on the surface at grid point i (virtual_constraints.hpp).
template <class S>
void surfaceAt(const DesignContext& ctx, const std::vector<SVec<S>>& alpha, int i, const S& theta, const S& span,
               SVec<S>& q, SVec<S>& lam, SVec<S>& dlam) {
  const int n = ctx.n;
  q.resize(n);
  lam.resize(n);
  dlam.resize(n);
  for (int r = 0; r < ctx.na; ++r) {
    S b = S(0.0), db = S(0.0), ddb = S(0.0);
    for (int k = 0; k <= ctx.m; ++k) {
      b += ctx.basis[i][k] * alpha[k][r];
      db += ctx.dbasis[i][k] * alpha[k][r];
      ddb += ctx.ddbasis[i][k] * alpha[k][r];
    }
    q[r + 1] = b;
    lam[r + 1] = db / span;
    dlam[r + 1] = ddb / (span * span);
  }
  S cq = S(0.0), cl = S(0.0), cdl = S(0.0);
  for (int r = 1; r < n; ++r) {
    cq += ctx.phase[r] * q[r];
    cl += ctx.phase[r] * lam[r];
    cdl += ctx.phase[r] * dlam[r];
  }
  q[0] = (theta - cq) / ctx.phase[0];
  lam[0] = (1.0 - cl) / ctx.phase[0];
  dlam[0] = -cdl / ctx.phase[0];
}

// Simpson's rule weights on the grid (even number of intervals), times the interval.
double simpsonWeight(int i, int grid) {
  const double h = 1.0 / grid;
  if (i == 0 || i == grid) return h / 3.0;
  return (i % 2 ? 4.0 : 2.0) * h / 3.0;
}

template <class S>
S floorPositive(const S& x, double floor) {
  // The floor keeps a zero derivative of the right size (AD expressions need coherent sizes).
  return generic::valueOf(x) > floor ? x : S(x * 0.0 + floor);
}

// The whole nonlinear program at one point. `names` (when given) receives what each constraint is.
template <class S>
void evaluate(const DesignContext& ctx, const std::vector<S>& x, Evaluation<S>& out, ConstraintNames* names) {
  const GaitDesignRequest& rq = ctx.request;
  const ChainModel& chain = ctx.chain;
  const int n = ctx.n, na = ctx.na, m = ctx.m;
  out.inequality.clear();
  out.equality.clear();
  const auto ineq = [&](const S& value, const std::string& what) {
    out.inequality.push_back(value);
    if (names) names->inequality.push_back(what);
  };
  const auto eq = [&](const S& value, const std::string& what) {
    out.equality.push_back(value);
    if (names) names->equality.push_back(what);
  };
  const auto at = [&](int i) {
    std::ostringstream os;
    os.precision(3);
    os << " at s = " << ctx.s[i];
    return os.str();
  };

  std::vector<SVec<S>> alpha(m + 1, SVec<S>(na));
  for (int k = 2; k <= m; ++k)
    for (int r = 0; r < na; ++r) alpha[k][r] = x[(k - 2) * na + r];
  const S theta_minus = x[na * (m - 1)];
  const S zeta_plus = x[na * (m - 1) + 1] * ctx.zeta_scale;

  // Impact invariance (hybrid_zero_dynamics.hpp): q- from alpha_M and theta-, then alpha_0, alpha_1.
  SVec<S> q_minus(n), lam_minus(n);
  {
    S ca = S(0.0);
    for (int r = 0; r < na; ++r) {
      q_minus[r + 1] = alpha[m][r];
      ca += ctx.phase[r + 1] * alpha[m][r];
    }
    q_minus[0] = (theta_minus - ca) / ctx.phase[0];
  }
  const SVec<S> q_plus = generic::exchangeConfiguration<S>(chain, q_minus);
  const S theta_plus = dotPhase<S>(ctx.phase, q_plus);
  const S span = theta_minus - theta_plus;
  {
    S cl = S(0.0);
    for (int r = 0; r < na; ++r) {
      lam_minus[r + 1] = double(m) * (alpha[m][r] - alpha[m - 1][r]) / span;
      cl += ctx.phase[r + 1] * lam_minus[r + 1];
    }
    lam_minus[0] = (1.0 - cl) / ctx.phase[0];
  }
  const generic::Trig<S> trig_minus = generic::trig<S>(chain, q_minus);
  const generic::Impact<S> impact = generic::touchdown<S>(chain, ctx.md, ctx.total_mass_kg, trig_minus, lam_minus);
  const SVec<S> qdot_plus = generic::exchangeVelocity<S>(chain, impact.qdot_plus);  // for thetadot- = 1
  const S thetadot_plus_unit = dotPhase<S>(ctx.phase, qdot_plus);
  for (int r = 0; r < na; ++r) {
    alpha[0][r] = q_plus[r + 1];
    alpha[1][r] = alpha[0][r] + (span / double(m)) * qdot_plus[r + 1] / thetadot_plus_unit;
  }

  // Along the step.
  const int g = ctx.grid;
  std::vector<S> kappa(g + 1), v_z(g + 1), integrand(g + 1);
  std::vector<generic::Terms<S>> terms(g + 1);
  std::vector<generic::Trig<S>> trig(g + 1);
  std::vector<SVec<S>> q(g + 1), lam(g + 1), dlam(g + 1);
  for (int i = 0; i <= g; ++i) {
    const S theta = theta_plus + ctx.s[i] * span;
    surfaceAt<S>(ctx, alpha, i, theta, span, q[i], lam[i], dlam[i]);
    trig[i] = generic::trig<S>(chain, q[i]);
    terms[i] = generic::dynamicsTerms<S>(chain, ctx.md, ctx.gravity, trig[i], lam[i]);  // C(q, Lambda)
    kappa[i] = S(0.0);
    for (int k = 0; k < n; ++k) kappa[i] += terms[i].M(0, k) * lam[i][k];
    integrand[i] = kappa[i] * terms[i].G[0] * span;  // dV_Z / ds
  }
  // V_Z(s) by a third-order cumulative rule (the parabola through three neighbours on each interval).
  const double h = 1.0 / g;
  v_z[0] = S(0.0);
  for (int i = 0; i < g; ++i) {
    const int a = i == 0 ? 0 : i - 1;  // left-most of the three points
    if (i == 0)
      v_z[1] = (h / 12.0) * (5.0 * integrand[0] + 8.0 * integrand[1] - integrand[2]);
    else
      v_z[i + 1] = v_z[i] + (h / 12.0) * (-integrand[a] + 8.0 * integrand[i] + 5.0 * integrand[i + 1]);
  }
  // The impact on the surface and the Poincare map.
  S sigma_plus = S(0.0);
  for (int k = 0; k < n; ++k) sigma_plus += terms[0].M(0, k) * qdot_plus[k];
  const S delta = sigma_plus / kappa[g];
  const S multiplier = delta * delta;
  eq((zeta_plus * (1.0 - multiplier) + multiplier * v_z[g]) / ctx.zeta_scale, "the Poincare fixed point");
  ineq(multiplier - rq.multiplier_bound, "the multiplier bound");

  S period = S(0.0), cost = S(0.0);
  double min_fy = std::numeric_limits<double>::infinity(), peak_ratio = 0.0, min_clearance = std::numeric_limits<double>::infinity();
  std::vector<double> peak_torque(n, 0.0);
  const double span_sign = generic::valueOf(span) > 0 ? 1.0 : -1.0;
  for (int i = 0; i <= g; ++i) {
    const S zeta = zeta_plus - v_z[i];
    const S thd2 = 2.0 * zeta / (kappa[i] * kappa[i]);
    S m0_dlam = S(0.0);
    for (int k = 0; k < n; ++k) m0_dlam += terms[i].M(0, k) * dlam[i][k];
    const S thdd = -((m0_dlam + terms[i].C[0]) * thd2 + terms[i].G[0]) / kappa[i];
    SVec<S> qdd(n), tau(n);
    for (int k = 0; k < n; ++k) qdd[k] = lam[i][k] * thdd + dlam[i][k] * thd2;
    for (int j = 0; j < n; ++j) {
      S sum = terms[i].C[j] * thd2 + terms[i].G[j];
      for (int k = 0; k < n; ++k) sum += terms[i].M(j, k) * qdd[k];
      tau[j] = sum;
    }
    // The contact force: the velocity part scales with thetadot^2 (no square root needed).
    const SVec<S> w_unit = generic::angleMapApply<S>(chain, lam[i]);
    const SVec<S> wdot = generic::angleMapApply<S>(chain, qdd);
    const RowN h_row = ctx.md.h.transpose();
    const RowN h_across = chain.has_across ? RowN(ctx.md.h_across.transpose()) : RowN::Zero(n);
    const SVec<S> zero = SVec<S>::Zero(n);
    const generic::Vec2<S> f_velocity = generic::pointAcceleration<S>(trig[i], h_row, h_across, w_unit, zero);
    const generic::Vec2<S> f_accel = generic::pointAcceleration<S>(trig[i], h_row, h_across, zero, wdot);
    const S fx = f_velocity[0] * thd2 + f_accel[0];
    const S fy = f_velocity[1] * thd2 + f_accel[1] + ctx.weight;
    const double min_force = rq.min_normal_force_fraction * ctx.weight;
    ineq((min_force - fy) / ctx.weight, "the normal force" + (names ? at(i) : ""));
    ineq((fx - rq.friction_coefficient * fy) / ctx.weight, "the friction cone (forward)" + (names ? at(i) : ""));
    ineq((-fx - rq.friction_coefficient * fy) / ctx.weight, "the friction cone (backward)" + (names ? at(i) : ""));
    ineq((rq.min_phase_rate_fraction * rq.min_phase_rate_fraction * zeta_plus - zeta) / ctx.zeta_scale,
         "the phase rate margin" + (names ? at(i) : ""));
    ineq((0.05 * ctx.kappa_scale - kappa[i]) / ctx.kappa_scale, "kappa > 0" + (names ? at(i) : ""));
    // The torso upright within the lean bound: its direction's vertical part at least cos(bound).
    ineq((std::cos(rq.max_torso_lean_rad) - trig[i].s[ctx.torso]) / 1.0, "the torso lean" + (names ? at(i) : ""));
    const generic::Vec2<S> swing = generic::point<S>(trig[i], chain.swing_contact.along, chain.swing_contact.across);
    if (i > 0 && i < g)
      ineq((rq.swing_clearance_m * 4.0 * ctx.s[i] * (1.0 - ctx.s[i]) - swing[1]) / ctx.ell,
           "the swing clearance" + (names ? at(i) : ""));
    for (int j = 1; j < n; ++j) {
      const generic::Vec2<S> joint = generic::point<S>(trig[i], chain.joint_along.row(j), chain.joint_across.row(j));
      ineq(-joint[1] / ctx.ell, "joint " + ctx.robot->joints[j].name + " above the ground" + (names ? at(i) : ""));
      const JointData& jd = ctx.robot->joints[j];
      // Joint limits at the grid points (alpha_2..alpha_M are also bounded by them; bounding
      // alpha_0, alpha_1 too, which would hold the limits everywhere by the convex hull property,
      // is too strict: alpha_1 carries the post-impact velocity and leaves the range when a joint
      // is fast after the impact).
      if (std::isfinite(jd.upper_rad)) ineq(q[i][j] - jd.upper_rad, "the upper limit of " + jd.name + (names ? at(i) : ""));
      if (std::isfinite(jd.lower_rad)) ineq(jd.lower_rad - q[i][j], "the lower limit of " + jd.name + (names ? at(i) : ""));
      const double torque_limit =
          rq.max_torque_Nm > 0 ? std::min(rq.max_torque_Nm, jd.torque_limit_Nm) : jd.torque_limit_Nm;
      if (std::isfinite(torque_limit)) {
        ineq((tau[j] - torque_limit) / torque_limit, "the torque limit of " + jd.name + (names ? at(i) : ""));
        ineq((-tau[j] - torque_limit) / torque_limit, "the torque limit of " + jd.name + (names ? at(i) : ""));
      }
    }
    const S thetadot = sqrt(floorPositive<S>(thd2, 1e-8));
    for (int j = 0; j < n; ++j) {  // the passive contact too: a flipping toe is no walk
      const S speed = lam[i][j] * thetadot;
      ineq((speed - rq.max_joint_speed_radps) / rq.max_joint_speed_radps,
           "the speed limit of " + ctx.robot->joints[j].name + (names ? at(i) : ""));
      ineq((-speed - rq.max_joint_speed_radps) / rq.max_joint_speed_radps,
           "the speed limit of " + ctx.robot->joints[j].name + (names ? at(i) : ""));
    }
    const double w = simpsonWeight(i, g);
    period += w * abs(span) / thetadot;
    S tau_sq = S(0.0);
    for (int j = 1; j < n; ++j) tau_sq += tau[j] * tau[j];
    cost += w * tau_sq * abs(span) / thetadot;
    // Plain numbers for the summary.
    const double fyv = generic::valueOf(fy);
    min_fy = std::min(min_fy, fyv);
    if (fyv > 0) peak_ratio = std::max(peak_ratio, std::abs(generic::valueOf(fx)) / fyv);
    if (ctx.s[i] >= 0.1 - 1e-12 && ctx.s[i] <= 0.9 + 1e-12) min_clearance = std::min(min_clearance, generic::valueOf(swing[1]));
    for (int j = 0; j < n; ++j) peak_torque[j] = std::max(peak_torque[j], std::abs(generic::valueOf(tau[j])));
  }

  // The landing: on the ground at the step length, moving down; the old contact lifts; the
  // impulse in the friction cone. Velocities at the impact scale with thetadot-.
  const generic::Vec2<S> swing_minus = generic::point<S>(trig_minus, chain.swing_contact.along, chain.swing_contact.across);
  eq(swing_minus[1] / ctx.ell, "the swing contact on the ground at the impact");
  eq((swing_minus[0] - rq.step_length_m) / ctx.ell, "the step length");
  const auto j_swing = generic::pointJacobian<S>(chain, trig_minus, chain.swing_contact.along, chain.swing_contact.across);
  S dy_ds = S(0.0);
  for (int k = 0; k < n; ++k) dy_ds += j_swing(1, k) * lam_minus[k] * span;
  ineq((dy_ds + 0.02 * ctx.ell) / ctx.ell, "the swing contact moving down at the impact");
  const S zeta_minus = zeta_plus - v_z[g];
  const S thetadot_minus = span_sign * sqrt(floorPositive<S>(2.0 * zeta_minus, 1e-8)) / kappa[g];
  const S px = impact.impulse[0] * thetadot_minus, py = impact.impulse[1] * thetadot_minus;
  const double impulse_scale = ctx.total_mass_kg * ctx.velocity_scale;
  ineq(-py / impulse_scale, "the impact impulse pointing up");
  ineq((px - rq.friction_coefficient * py) / impulse_scale, "the impulse in the friction cone (forward)");
  ineq((-px - rq.friction_coefficient * py) / impulse_scale, "the impulse in the friction cone (backward)");
  const S lift = impact.base_velocity[1] * thetadot_minus;
  ineq((0.02 * ctx.velocity_scale - lift) / ctx.velocity_scale, "the old stance contact lifting at the impact");
  if (rq.speed_mps > 0) eq((rq.step_length_m / period - rq.speed_mps) / ctx.velocity_scale, "the speed");
  out.cost = cost / (rq.step_length_m * ctx.cost_scale);

  // The plain numbers.
  out.alpha.assign(m + 1, VectorN(na));
  for (int k = 0; k <= m; ++k)
    for (int r = 0; r < na; ++r) out.alpha[k][r] = generic::valueOf(alpha[k][r]);
  out.theta_plus = generic::valueOf(theta_plus);
  out.theta_minus = generic::valueOf(theta_minus);
  out.zeta_plus = generic::valueOf(zeta_plus);
  out.v_z_max = 0.0;
  out.kappa_mean = 0.0;
  for (int i = 0; i <= g; ++i) {
    out.v_z_max = std::max(out.v_z_max, generic::valueOf(v_z[i]));
    out.kappa_mean += generic::valueOf(kappa[i]) / (g + 1);
  }
  out.v_z_minus = generic::valueOf(v_z[g]);
  OrbitSummary& o = out.orbit;
  o.delta = generic::valueOf(delta);
  o.multiplier = generic::valueOf(multiplier);
  o.zeta_plus = out.zeta_plus;
  o.thetadot_plus_radps = generic::valueOf(thetadot_plus_unit * thetadot_minus);
  o.step_period_s = generic::valueOf(period);
  o.step_length_m = generic::valueOf(swing_minus[0]);
  o.speed_mps = o.step_length_m / o.step_period_s;
  o.min_normal_force_N = min_fy;
  o.peak_friction_ratio = peak_ratio;
  const double pyv = generic::valueOf(py);
  o.impulse_friction_ratio = pyv > 0 ? std::abs(generic::valueOf(px)) / pyv : std::numeric_limits<double>::infinity();
  o.old_contact_lift_mps = generic::valueOf(lift);
  o.min_swing_clearance_m = min_clearance;
  o.cost = generic::valueOf(cost) / rq.step_length_m;
  o.peak_torque_Nm = peak_torque;
}

int hipTreeIndex(const ChainModel& chain) {
  const int hip = hipLink(chain);
  if (chain.part[hip] != 't')
    throw GaitDesignError("gait design: the robot has no unpaired link (torso) whose proximal joint is the hip");
  return hip;
}

DesignContext makeContext(const RobotDescription& robot, const GaitDesignRequest& rq, int grid) {
  if (robot.dof() < 3) throw GaitDesignError("gait design: robot '" + robot.name + "' (" + robot.source + ") has " +
                                             std::to_string(robot.dof()) + " joints; at least 3 are needed");
  if (robot.joints[0].actuated)
    throw GaitDesignError("gait design: joint 0 ('" + robot.joints[0].name + "') of robot '" + robot.name + "' (" +
                          robot.source + ") is actuated; the zero dynamics need the passive stance contact");
  if (rq.degree < 3 || rq.degree > 12)
    throw GaitDesignError("gait design: degree " + std::to_string(rq.degree) + " is not valid; valid: 3..12");
  if (grid < 4 || grid % 2) throw GaitDesignError("gait design: grid_intervals " + std::to_string(grid) +
                                                  " is not valid; valid: an even number >= 4");
  for (const JointData& j : robot.joints)
    if (j.viscous_nominal_Nms != 0.0 || j.coulomb_nominal_Nm != 0.0)
      throw GaitDesignError("gait design: joint '" + j.name + "' of robot '" + robot.name +
                            "' has nominal friction; the zero dynamics here are frictionless");
  DesignContext ctx;
  ctx.robot = &robot;
  ctx.request = rq;
  ctx.chain = buildChainModel(robot, robot.reference_stance);
  ctx.n = ctx.chain.n;
  ctx.na = ctx.n - 1;
  ctx.m = rq.degree;
  ctx.grid = grid;
  ctx.md = massDistribution(ctx.chain, ctx.chain.mass_nominal_kg);
  ctx.total_mass_kg = ctx.chain.mass_nominal_kg.sum();
  ctx.gravity = robot.gravity_mps2;
  ctx.torso = hipTreeIndex(ctx.chain);
  const std::vector<double> c = hipLinePhase(robot);
  ctx.phase = Eigen::Map<const RowN>(c.data(), static_cast<Eigen::Index>(c.size()));
  // Bernstein basis and its derivatives: a Bezier curve with the identity as coefficients.
  BezierCoefficients identity = BezierCoefficients::Identity(ctx.m + 1, ctx.m + 1);
  const BezierCurve basis(identity);
  for (int i = 0; i <= grid; ++i) {
    ctx.s.push_back(double(i) / grid);
    const BezierValue v = basis.evaluate(ctx.s.back());
    ctx.basis.push_back(v.b);
    ctx.dbasis.push_back(v.db);
    ctx.ddbasis.push_back(v.ddb);
  }
  // Scales: the hip height at the standing posture, the weight, the momentum of the whole robot
  // turning at 1 rad/s about the contact.
  std::vector<double> standing = robot.standing_posture_rad;
  if (static_cast<int>(standing.size()) != ctx.n)
    throw GaitDesignError("gait design: robot '" + robot.name + "' (" + robot.source +
                          ") has no standing_posture; it is the design's starting point");
  const VectorN q_stand = Eigen::Map<const VectorN>(standing.data(), ctx.n);
  const Posture posture = forwardKinematics(ctx.chain, q_stand);
  double top = 0.0;
  for (int i = 0; i < ctx.n; ++i) top = std::max(top, posture.joint[i].y());
  ctx.ell = std::max(0.1, top);
  ctx.weight = ctx.total_mass_kg * ctx.gravity;
  ctx.kappa_scale = ctx.total_mass_kg * ctx.ell * ctx.ell;
  ctx.zeta_scale = 0.5 * ctx.kappa_scale * ctx.kappa_scale;
  ctx.velocity_scale = std::sqrt(ctx.gravity * ctx.ell);
  ctx.cost_scale = ctx.weight * ctx.weight * ctx.ell * ctx.ell * std::sqrt(ctx.ell / ctx.gravity) / ctx.ell;
  return ctx;
}


std::string violatedConstraints(const std::vector<double>& ineq, const std::vector<double>& eq,
                                const ConstraintNames& names, double tol, double& worst) {
  // Grouped by kind (the text before " at s ="), with the largest value of each.
  std::map<std::string, double> kinds;
  worst = 0.0;
  const auto add = [&](const std::string& name, double v) {
    worst = std::max(worst, v);
    if (v <= tol) return;
    const std::string kind = name.substr(0, name.find(" at s ="));
    kinds[kind] = std::max(kinds[kind], v);
  };
  for (std::size_t i = 0; i < ineq.size(); ++i) add(names.inequality[i], ineq[i]);
  for (std::size_t i = 0; i < eq.size(); ++i) add(names.equality[i], std::abs(eq[i]));
  std::string text;
  for (const auto& [kind, v] : kinds) {
    std::ostringstream os;
    os.precision(3);
    os << kind << " (" << v << ")";
    text += (text.empty() ? "" : "; ") + os.str();
  }
  return text;
}

// The inequality constraints within `band` of being active at a solution, by kind.
std::string activeConstraints(const std::vector<double>& ineq, const ConstraintNames& names, double band) {
  std::map<std::string, int> kinds;
  for (std::size_t i = 0; i < ineq.size(); ++i)
    if (ineq[i] > -band) ++kinds[names.inequality[i].substr(0, names.inequality[i].find(" at s ="))];
  std::string text;
  for (const auto& [kind, count] : kinds)
    text += (text.empty() ? "" : "; ") + kind + (count > 1 ? " (" + std::to_string(count) + " points)" : "");
  return text.empty() ? "none" : text;
}

// The variables of a design (alpha_2..alpha_M, theta-, zeta+ scaled).
std::vector<double> packVariables(const DesignContext& ctx, const std::vector<VectorN>& alpha, double theta_minus,
                                  double zeta_plus) {
  std::vector<double> x;
  for (int k = 2; k <= ctx.m; ++k)
    for (int r = 0; r < ctx.na; ++r) x.push_back(alpha[k][r]);
  x.push_back(theta_minus);
  x.push_back(zeta_plus / ctx.zeta_scale);
  return x;
}

// The starting posture's problem: nearest the standing posture, the swing contact at the step
// length on the ground, the hip midway.
struct PostureProblem {
  const DesignContext* ctx;
  VectorN stand;
  int hip;
  double hip_fraction;  // of the step length, ahead of the stance contact
};

void evalPosture(const PostureProblem& p, const double* x, std::vector<AD>& out) {
  const int n = p.ctx->n;
  SVec<AD> q(n);
  for (int i = 0; i < n; ++i) q[i] = AD(x[i], n, i);
  const auto t = generic::trig<AD>(p.ctx->chain, q);
  const auto sw = generic::point<AD>(t, p.ctx->chain.swing_contact.along, p.ctx->chain.swing_contact.across);
  const auto hp = generic::point<AD>(t, p.ctx->chain.joint_along.row(p.hip), p.ctx->chain.joint_across.row(p.hip));
  AD cost = AD(0.0);
  for (int i = 1; i < n; ++i) cost += (q[i] - p.stand[i]) * (q[i] - p.stand[i]);
  out = {cost, sw[1] / p.ctx->ell, (sw[0] - p.ctx->request.step_length_m) / p.ctx->ell,
         (hp[0] - p.hip_fraction * p.ctx->request.step_length_m) / p.ctx->ell};
}

// A starting point: the pre-impact posture nearest the standing posture with the swing contact
// at the step length on the ground and the hip at a fraction of it (a small SLSQP problem of its own), the
// post-impact posture its exchange, the coefficients in a straight line between them, and zeta+
// so that thetadot stays away from zero.
struct Start {
  double hip_fraction = 0.5;  // the pre-impact hip's place between the feet
  double zeta_factor = 1.0;   // scales the kinetic part of the initial zeta+
};

std::vector<double> initialGuess(const DesignContext& ctx, const Start& start) {
  const int n = ctx.n;
  const int hip = hipTreeIndex(ctx.chain);
  const RobotDescription& robot = *ctx.robot;
  const VectorN q_stand = Eigen::Map<const VectorN>(robot.standing_posture_rad.data(), n);
  PostureProblem pp{&ctx, q_stand, hip, start.hip_fraction};
  nlopt::opt posture_opt(nlopt::LD_SLSQP, n);
  posture_opt.set_min_objective(
      [](unsigned nv, const double* x, double* grad, void* data) -> double {
        std::vector<AD> out;
        const auto& p = *static_cast<PostureProblem*>(data);
        evalPosture(p, x, out);
        if (grad)
          for (unsigned j = 0; j < nv; ++j) grad[j] = out[0].derivatives()[j];
        return out[0].value();
      },
      &pp);
  posture_opt.add_equality_mconstraint(
      [](unsigned mc, double* result, unsigned nv, const double* x, double* grad, void* data) {
        std::vector<AD> out;
        const auto& p = *static_cast<PostureProblem*>(data);
        evalPosture(p, x, out);
        for (unsigned i = 0; i < mc; ++i) {
          result[i] = out[i + 1].value();
          if (grad)
            for (unsigned j = 0; j < nv; ++j) grad[i * nv + j] = out[i + 1].derivatives()[j];
        }
      },
      &pp, std::vector<double>(3, 1e-10));
  std::vector<double> q_lower(n, -2.0 * M_PI), q_upper(n, 2.0 * M_PI);
  for (int j = 1; j < n; ++j) {
    if (std::isfinite(robot.joints[j].lower_rad)) q_lower[j] = robot.joints[j].lower_rad;
    if (std::isfinite(robot.joints[j].upper_rad)) q_upper[j] = robot.joints[j].upper_rad;
  }
  posture_opt.set_lower_bounds(q_lower);
  posture_opt.set_upper_bounds(q_upper);
  posture_opt.set_xtol_rel(1e-10);
  posture_opt.set_maxeval(500);
  std::vector<double> xq(q_stand.data(), q_stand.data() + n);
  for (int j = 0; j < n; ++j) xq[j] = std::clamp(xq[j], q_lower[j], q_upper[j]);
  double value = 0.0;
  try {
    posture_opt.optimize(xq, value);
  } catch (const std::exception& e) {
    throw GaitDesignError(std::string("gait design: no pre-impact posture found for step length ") +
                          std::to_string(ctx.request.step_length_m) + " m (" + e.what() + ")");
  }
  const VectorN q_minus = Eigen::Map<const VectorN>(xq.data(), n);
  SVec<double> qm = q_minus;
  const SVec<double> qp = generic::exchangeConfiguration<double>(ctx.chain, qm);
  std::vector<VectorN> alpha(ctx.m + 1, VectorN(ctx.na));
  for (int k = 0; k <= ctx.m; ++k)
    alpha[k] = qp.tail(ctx.na) + (double(k) / ctx.m) * (q_minus.tail(ctx.na) - qp.tail(ctx.na));
  const double theta_minus = ctx.phase.dot(q_minus);
  // zeta+: first the orbit's V_Z and kappa at a trial value, then the value giving the reference period.
  Evaluation<double> trial;
  std::vector<double> x = packVariables(ctx, alpha, theta_minus, ctx.zeta_scale);
  evaluate<double>(ctx, x, trial, nullptr);
  const double span = std::abs(trial.theta_minus - trial.theta_plus);
  const double speed = ctx.request.speed_mps > 0 ? ctx.request.speed_mps : 0.3 * ctx.velocity_scale;
  const double thetadot = span * speed / ctx.request.step_length_m;
  const double kappa = std::max(trial.kappa_mean, 0.1 * ctx.kappa_scale);
  return packVariables(ctx, alpha, theta_minus, trial.v_z_max + start.zeta_factor * 0.5 * kappa * kappa * thetadot * thetadot);
}

std::string nloptResultName(nlopt::result r) {
  switch (r) {
    case nlopt::SUCCESS: return "success";
    case nlopt::STOPVAL_REACHED: return "stopval reached";
    case nlopt::FTOL_REACHED: return "ftol reached";
    case nlopt::XTOL_REACHED: return "xtol reached";
    case nlopt::MAXEVAL_REACHED: return "maxeval reached";
    case nlopt::MAXTIME_REACHED: return "maxtime reached";
    default: return "failure " + std::to_string(static_cast<int>(r));
  }
}

// The NLP with its last evaluation cached (NLopt asks for the cost and each constraint block
// separately at the same point).
struct Problem {
  const DesignContext* ctx;
  std::vector<double> last_x;
  Evaluation<AD> last;
  int evaluations = 0;
  DesignProgress progress;
  double cost_weight = 1.0;  // the first round looks for feasibility with a small weight

  const Evaluation<AD>& at(const double* x) {
    const int nv = ctx->variables();
    if (static_cast<int>(last_x.size()) == nv && std::equal(last_x.begin(), last_x.end(), x)) return last;
    last_x.assign(x, x + nv);
    std::vector<AD> xa(nv);
    for (int j = 0; j < nv; ++j) xa[j] = AD(x[j], nv, j);
    evaluate<AD>(*ctx, xa, last, nullptr);
    ++evaluations;
    if (progress) {
      double violation = 0.0;
      for (const AD& v : last.inequality) violation = std::max(violation, v.value());
      for (const AD& v : last.equality) violation = std::max(violation, std::abs(v.value()));
      progress(evaluations, last.cost.value(), violation);
    }
    return last;
  }
};

void fillBlock(const std::vector<AD>& values, unsigned m, double* result, unsigned nv, double* grad) {
  for (unsigned i = 0; i < m; ++i) {
    result[i] = values[i].value();
    if (grad) {
      const Gradient& d = values[i].derivatives();
      for (unsigned j = 0; j < nv; ++j) grad[i * nv + j] = d.size() ? d[j] : 0.0;
    }
  }
}

// One SLSQP solve of `ctx`'s problem from x (updated in place); returns NLopt's result.
std::string solveOnce(Problem& problem, const DesignContext& ctx, std::vector<double>& x, const std::vector<double>& lower,
                      const std::vector<double>& upper, double cost_weight) {
  problem.ctx = &ctx;
  problem.last_x.clear();
  problem.cost_weight = cost_weight;
  problem.at(x.data());
  const unsigned n_ineq = static_cast<unsigned>(problem.last.inequality.size());
  const unsigned n_eq = static_cast<unsigned>(problem.last.equality.size());
  const GaitDesignRequest& request = ctx.request;
  nlopt::opt opt(nlopt::LD_SLSQP, static_cast<unsigned>(x.size()));
  opt.set_lower_bounds(lower);
  opt.set_upper_bounds(upper);
  opt.set_min_objective(
      [](unsigned nvars, const double* xv, double* grad, void* data) -> double {
        Problem& p = *static_cast<Problem*>(data);
        const Evaluation<AD>& e = p.at(xv);
        if (grad)
          for (unsigned j = 0; j < nvars; ++j)
            grad[j] = p.cost_weight * (e.cost.derivatives().size() ? e.cost.derivatives()[j] : 0.0);
        return p.cost_weight * e.cost.value();
      },
      &problem);
  opt.add_inequality_mconstraint(
      [](unsigned mc, double* result, unsigned nvars, const double* xv, double* grad, void* data) {
        fillBlock(static_cast<Problem*>(data)->at(xv).inequality, mc, result, nvars, grad);
      },
      &problem, std::vector<double>(n_ineq, request.constraint_tolerance));
  opt.add_equality_mconstraint(
      [](unsigned mc, double* result, unsigned nvars, const double* xv, double* grad, void* data) {
        fillBlock(static_cast<Problem*>(data)->at(xv).equality, mc, result, nvars, grad);
      },
      &problem, std::vector<double>(n_eq, request.constraint_tolerance));
  opt.set_ftol_rel(request.tolerance);
  opt.set_xtol_rel(request.tolerance);
  opt.set_maxeval(std::max(1, request.max_evaluations - problem.evaluations));
  double cost = 0.0;
  try {
    return nloptResultName(opt.optimize(x, cost));
  } catch (const nlopt::roundoff_limited&) {
    return "roundoff limited";
  } catch (const std::exception& e) {
    return std::string("failed: ") + e.what();
  }
}

}  // namespace

std::vector<double> hipLinePhase(const RobotDescription& robot) {
  const ChainModel chain = buildChainModel(robot, robot.reference_stance);
  const int n = chain.n;
  if (static_cast<int>(robot.standing_posture_rad.size()) != n)
    throw GaitDesignError("gait design: robot '" + robot.name + "' (" + robot.source +
                          ") has no standing_posture; the phase variable is linearised there");
  const VectorN q = Eigen::Map<const VectorN>(robot.standing_posture_rad.data(), n);
  const int hip = hipTreeIndex(chain);
  const Posture posture = forwardKinematics(chain, q);
  const Point2 p = posture.joint[hip];
  const Jacobian2N j = pointJacobian(chain, chain.joint(hip), q);
  // d atan2(y, x) = (x dy - y dx) / (x^2 + y^2).
  std::vector<double> c(n);
  for (int k = 0; k < n; ++k) c[k] = (p.x() * j(1, k) - p.y() * j(0, k)) / p.squaredNorm();
  c[0] = chain.angle_sign[0];  // exact: q0 turns the whole robot about the contact
  return c;
}

OrbitSummary checkOrbit(const RobotDescription& robot, const PeriodicGaitDesign& design, int grid_intervals,
                        std::vector<std::string>* violations, double tolerance) {
  GaitDesignRequest rq = design.request;
  rq.degree = static_cast<int>(design.alpha.cols()) - 1;
  const DesignContext ctx = makeContext(robot, rq, grid_intervals + grid_intervals % 2);
  std::vector<VectorN> alpha(ctx.m + 1);
  for (int k = 0; k <= ctx.m; ++k) alpha[k] = design.alpha.col(k);
  // zeta+ at the fixed point of this grid's Poincare map.
  Evaluation<double> first, second;
  evaluate<double>(ctx, packVariables(ctx, alpha, design.theta_minus_rad, ctx.zeta_scale), first, nullptr);
  const double mult = first.orbit.multiplier;
  const double zeta_star = mult < 1.0 ? -mult * first.v_z_minus / (1.0 - mult) : 0.0;
  ConstraintNames names;
  evaluate<double>(ctx, packVariables(ctx, alpha, design.theta_minus_rad, zeta_star), second, &names);
  if (violations) {
    double worst = 0.0;
    const std::string text = violatedConstraints(second.inequality, second.equality, names, tolerance, worst);
    violations->clear();
    if (mult >= 1.0) violations->push_back("the multiplier is " + std::to_string(mult) + " (no stable fixed point)");
    if (!text.empty()) violations->push_back(text);
  }
  return second.orbit;
}

PeriodicGaitDesign optimizeGait(const RobotDescription& robot, const GaitDesignRequest& request,
                                const DesignProgress& progress) {
  const auto start = std::chrono::steady_clock::now();
  if (!(request.step_length_m > 0))
    throw GaitDesignError("gait design: step_length " + std::to_string(request.step_length_m) +
                          " m is not valid; valid: > 0");
  const DesignContext ctx = makeContext(robot, request, request.grid_intervals);
  const int nv = ctx.variables();
  if (nv > kMaxVariables)
    throw GaitDesignError("gait design: " + std::to_string(nv) + " variables (degree " + std::to_string(ctx.m) +
                          ") exceed the " + std::to_string(kMaxVariables) + " the optimiser is built for; lower degree");

  std::vector<double> lower(nv), upper(nv);
  for (int k = 2; k <= ctx.m; ++k)
    for (int r = 0; r < ctx.na; ++r) {
      const JointData& jd = robot.joints[r + 1];
      lower[(k - 2) * ctx.na + r] = std::isfinite(jd.lower_rad) ? jd.lower_rad : -2.0 * M_PI;
      upper[(k - 2) * ctx.na + r] = std::isfinite(jd.upper_rad) ? jd.upper_rad : 2.0 * M_PI;
    }
  lower[nv - 1] = 1e-4;
  upper[nv - 1] = 1e3;

  PeriodicGaitDesign design;
  design.solver.name = "NLopt " + std::to_string(nlopt::version_major()) + "." + std::to_string(nlopt::version_minor()) +
                       "." + std::to_string(nlopt::version_bugfix()) + " LD_SLSQP";
  Problem problem{&ctx, {}, {}, 0, progress};
  // Starts (deterministic, in this order; the first that ends feasible is kept, else the least
  // violated): the hip midway between the feet and the reference kinetic energy first, then the
  // hip a little behind or ahead and more or less kinetic energy.
  const Start starts[] = {{0.5, 1.0}, {0.5, 2.0}, {0.4, 1.0}, {0.6, 1.0}, {0.5, 0.5}, {0.4, 2.0}, {0.6, 2.0}};
  std::vector<double> x, best_x;
  double best_violation = std::numeric_limits<double>::infinity();
  int starts_tried = 0;
  for (const Start& st : starts) {
    ++starts_tried;
    x = initialGuess(ctx, st);
    lower[nv - 2] = x[nv - 2] - 1.5;
    upper[nv - 2] = x[nv - 2] + 1.5;
    for (int j = 0; j < nv; ++j) x[j] = std::clamp(x[j], lower[j], upper[j]);
    // A continuation (deterministic). SLSQP can stop on its cost tolerance at a point that is not
    // yet feasible, so each stage has rounds: the first stage's first round solves a relaxed problem
    // (friction coefficient x1.5, half the normal-force margin, three times the joint speed limit),
    // the next round the true constraints, both with the cost weighed by 1e-3 (feasibility first),
    // the rest the true problem, each from where the last stopped, until one ends feasible. A fine
    // grid is reached through the default one (24 intervals): the coarse solution is a near-feasible
    // start on the fine grid. Only the true problem's result on the requested grid is returned.
    constexpr int kRounds = 6, kCoarseGrid = 24;
    std::vector<int> grids;
    if (request.grid_intervals > kCoarseGrid) grids.push_back(kCoarseGrid);
    grids.push_back(request.grid_intervals);
    const auto violation = [&]() {
      double v = 0.0;
      for (const AD& c : problem.last.inequality) v = std::max(v, c.value());
      for (const AD& c : problem.last.equality) v = std::max(v, std::abs(c.value()));
      return v;
    };
    for (std::size_t stage = 0; stage < grids.size(); ++stage) {
      const DesignContext staged = grids[stage] == ctx.grid ? ctx : makeContext(robot, request, grids[stage]);
      DesignContext relaxed = staged;
      relaxed.request.friction_coefficient *= 1.5;
      relaxed.request.min_normal_force_fraction *= 0.5;
      relaxed.request.max_joint_speed_radps *= 3.0;
      const int first_true_round = stage == 0 ? 2 : 0;
      for (int round = 0; round < kRounds; ++round) {
        const bool relax = stage == 0 && round == 0;
        design.solver.status = solveOnce(problem, relax ? relaxed : staged, x, lower, upper,
                                         round < first_true_round ? 1e-3 : 1.0);
        problem.at(x.data());
        if (round >= first_true_round && violation() <= 10 * request.constraint_tolerance) break;
        if (problem.evaluations >= request.max_evaluations) break;
      }
    }
    const double v = violation();
    if (v < best_violation) {
      best_violation = v;
      best_x = x;
    }
    if (v <= 10 * request.constraint_tolerance || problem.evaluations >= request.max_evaluations) break;
  }
  x = best_x;
  design.solver.starts = starts_tried;
  problem.ctx = &ctx;
  // The design at the solver's point, with names for the report.
  Evaluation<double> final_eval;
  ConstraintNames names;
  evaluate<double>(ctx, x, final_eval, &names);
  double worst = 0.0;
  const std::string violated =
      violatedConstraints(final_eval.inequality, final_eval.equality, names, 10 * request.constraint_tolerance, worst);
  design.solver.max_violation = worst;
  design.solver.active_constraint =
      violated.empty() ? activeConstraints(final_eval.inequality, names, 1e-5) : "violated: " + violated;
  design.solver.evaluations = problem.evaluations;
  design.solver.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  design.robot_name = robot.name;
  design.robot_path = robot.source;
  design.phase.assign(ctx.phase.data(), ctx.phase.data() + ctx.n);
  design.theta_plus_rad = final_eval.theta_plus;
  design.theta_minus_rad = final_eval.theta_minus;
  design.alpha.resize(ctx.na, ctx.m + 1);
  for (int k = 0; k <= ctx.m; ++k) design.alpha.col(k) = final_eval.alpha[k];
  design.request = request;
  // The record: the orbit recomputed on a fine grid (the design grid's quadratures are coarse).
  std::vector<std::string> excess;
  design.orbit = checkOrbit(robot, design, 200, &excess);
  for (const std::string& e : excess) design.orbit.between_grid_excess += (design.orbit.between_grid_excess.empty() ? "" : "; ") + e;
  return design;
}

}  // namespace biped::gaits

// The AD matrices of a design (up to 18 x 18 entries, each with up to kMaxVariables derivatives)
// live on the stack, beyond Eigen's default per-object check (they are a few hundred kB each,
// a few MB in all, inside the main thread's stack). No layout changes with this limit.
#define EIGEN_STACK_ALLOCATION_LIMIT 0
#include "gaits/gait_optimizer.hpp"

#include "gaits/design_autodiff.hpp"
#include "gaits/gait_design_limits.hpp"

#include "biped/support/number_text.hpp"

#include "biped/model/chain_geometry.hpp"

#include <nlopt.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>

namespace biped::gaits {

namespace {

constexpr int kMaxVariables = 64;
using Gradient = DesignGradient<kMaxVariables>;
using AD = DesignAD<kMaxVariables>;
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

// What a constraint is, so that a report can say which is active or violated ("the torque limit
// of stance_knee"). An evaluation records only the kind and the joint, and only when a report
// asks; constraintName makes the words, for the constraints the report shows.
enum class ConstraintKind {
  PoincareFixedPoint,
  MultiplierBound,
  NormalForce,
  FrictionForward,
  FrictionBackward,
  PhaseRateMargin,
  KappaPositive,
  TorsoLean,
  SwingClearance,
  JointAboveGround,
  UpperLimit,
  LowerLimit,
  TorqueLimit,
  SpeedLimit,
  Landing,
  Speed,
};

struct ConstraintLabel {
  ConstraintKind kind;
  int joint;  // the joint of the per-joint kinds, else -1
  LandingConstraint landing = LandingConstraint::SwingOnGround;  // which, of kind Landing
};

struct ConstraintLabels {
  std::vector<ConstraintLabel> inequality, equality;
};

std::string constraintName(const DesignContext& ctx, const ConstraintLabel& label) {
  const auto joint = [&]() { return ctx.robot->joints[label.joint].name; };
  switch (label.kind) {
    case ConstraintKind::PoincareFixedPoint: return "the Poincare fixed point";
    case ConstraintKind::MultiplierBound: return "the multiplier bound";
    case ConstraintKind::NormalForce: return "the normal force";
    case ConstraintKind::FrictionForward: return "the friction cone (forward)";
    case ConstraintKind::FrictionBackward: return "the friction cone (backward)";
    case ConstraintKind::PhaseRateMargin: return "the phase rate margin";
    case ConstraintKind::KappaPositive: return "kappa > 0";
    case ConstraintKind::TorsoLean: return "the torso lean";
    case ConstraintKind::SwingClearance: return "the swing clearance";
    case ConstraintKind::JointAboveGround: return "joint " + joint() + " above the ground";
    case ConstraintKind::UpperLimit: return "the upper limit of " + joint();
    case ConstraintKind::LowerLimit: return "the lower limit of " + joint();
    case ConstraintKind::TorqueLimit: return "the torque limit of " + joint();
    case ConstraintKind::SpeedLimit: return "the speed limit of " + joint();
    case ConstraintKind::Landing: return landingConstraintName(label.landing);
    case ConstraintKind::Speed: return "the speed";
  }
  return "an unnamed constraint";  // every kind is named above
}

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

// Where an evaluation puts its constraints' values and, when `labels` is given, what each is.
template <class S>
class ConstraintSink {
 public:
  ConstraintSink(Evaluation<S>& out, ConstraintLabels* labels) : out_(out), labels_(labels) {
    out_.inequality.clear();
    out_.equality.clear();
    if (labels_) *labels_ = {};
  }
  void inequality(const S& value, ConstraintKind kind, int joint = -1) {
    out_.inequality.push_back(value);
    if (labels_) labels_->inequality.push_back({kind, joint});
  }
  void equality(const S& value, ConstraintKind kind) {
    out_.equality.push_back(value);
    if (labels_) labels_->equality.push_back({kind, -1});
  }
  void inequality(const S& value, LandingConstraint which) {
    out_.inequality.push_back(value);
    if (labels_) labels_->inequality.push_back({ConstraintKind::Landing, -1, which});
  }
  void equality(const S& value, LandingConstraint which) {
    out_.equality.push_back(value);
    if (labels_) labels_->equality.push_back({ConstraintKind::Landing, -1, which});
  }

 private:
  Evaluation<S>& out_;
  ConstraintLabels* labels_;  // null on the solver's path
};


// The variables (alpha_2..alpha_M, theta-, zeta+ scaled) and what impact invariance
// (hybrid_zero_dynamics.hpp) makes of them: q- from alpha_M and theta-, the impact, alpha_0 and
// alpha_1.
template <class S>
struct ImpactInvariance {
  std::vector<SVec<S>> alpha;         // alpha_0..alpha_M, one entry per actuated joint
  S theta_minus, theta_plus, span;    // rad; span = theta- - theta+
  S zeta_plus;                        // kg^2 m^4 / s^2
  SVec<S> lam_minus;                  // Lambda = dq/dtheta just before the impact
  generic::Trig<S> trig_minus;        // of q-
  generic::Impact<S> impact;          // for thetadot- = 1
  SVec<S> qdot_plus;                  // for thetadot- = 1, in the new stance's labels
  S thetadot_plus_unit;               // thetadot+ for thetadot- = 1
};

template <class S>
ImpactInvariance<S> impactInvariance(const DesignContext& ctx, const std::vector<S>& x) {
  const int na = ctx.na, m = ctx.m;
  ImpactInvariance<S> d;
  d.alpha.assign(m + 1, SVec<S>(na));
  for (int k = 2; k <= m; ++k)
    for (int r = 0; r < na; ++r) d.alpha[k][r] = x[(k - 2) * na + r];
  d.theta_minus = x[na * (m - 1)];
  d.zeta_plus = x[na * (m - 1) + 1] * ctx.zeta_scale;
  SVec<S> q_minus(ctx.n);
  S ca = S(0.0);
  for (int r = 0; r < na; ++r) {
    q_minus[r + 1] = d.alpha[m][r];
    ca += ctx.phase[r + 1] * d.alpha[m][r];
  }
  q_minus[0] = (d.theta_minus - ca) / ctx.phase[0];
  const SVec<S> q_plus = generic::exchangeConfiguration<S>(ctx.chain, q_minus);
  d.theta_plus = phaseOf<S>(ctx.phase, q_plus);
  d.span = d.theta_minus - d.theta_plus;
  d.lam_minus.resize(ctx.n);
  S cl = S(0.0);
  for (int r = 0; r < na; ++r) {
    d.lam_minus[r + 1] = double(m) * (d.alpha[m][r] - d.alpha[m - 1][r]) / d.span;
    cl += ctx.phase[r + 1] * d.lam_minus[r + 1];
  }
  d.lam_minus[0] = (1.0 - cl) / ctx.phase[0];
  d.trig_minus = generic::trig<S>(ctx.chain, q_minus);
  d.impact = generic::touchdown<S>(ctx.chain, ctx.md, ctx.total_mass_kg, d.trig_minus, d.lam_minus);
  d.qdot_plus = generic::exchangeVelocity<S>(ctx.chain, d.impact.qdot_plus);
  d.thetadot_plus_unit = phaseOf<S>(ctx.phase, d.qdot_plus);
  for (int r = 0; r < na; ++r) {
    d.alpha[0][r] = q_plus[r + 1];
    d.alpha[1][r] = d.alpha[0][r] + (d.span / double(m)) * d.qdot_plus[r + 1] / d.thetadot_plus_unit;
  }
  return d;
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

// V_Z(s), the integral of dV_Z/ds from s = 0 on the grid, by a third-order cumulative rule (the
// parabola through three neighbours on each interval).
template <class S>
std::vector<S> cumulativeIntegral(const std::vector<S>& integrand, int grid) {
  const double h = 1.0 / grid;
  std::vector<S> integral(grid + 1);
  integral[0] = S(0.0);
  integral[1] = (h / 12.0) * (5.0 * integrand[0] + 8.0 * integrand[1] - integrand[2]);
  for (int i = 1; i < grid; ++i)
    integral[i + 1] = integral[i] + (h / 12.0) * (-integrand[i - 1] + 8.0 * integrand[i] + 5.0 * integrand[i + 1]);
  return integral;
}

// The surface at the grid points of the step, and what the zero dynamics take from it.
template <class S>
struct StepSurface {
  std::vector<SVec<S>> q, lam, dlam;     // q, Lambda = dq/dtheta, dLambda/dtheta
  std::vector<generic::Trig<S>> trig;
  std::vector<generic::Terms<S>> terms;  // M, C(q, Lambda), G
  std::vector<S> kappa;                  // row 0 of M times Lambda, kg m^2
  std::vector<S> v_z;                    // V_Z, the zero dynamics' potential, kg^2 m^4 / s^2
};

template <class S>
StepSurface<S> surfaceOnGrid(const DesignContext& ctx, const ImpactInvariance<S>& d) {
  const int g = ctx.grid;
  StepSurface<S> surface;
  surface.q.resize(g + 1);
  surface.lam.resize(g + 1);
  surface.dlam.resize(g + 1);
  surface.kappa.resize(g + 1);
  // Appended, not resized: a value-initialized Terms or Trig (plain structs of Eigen storage) is
  // zero-filled whole, some 190 kB per Terms of AD scalars, which took a third of the optimizer's
  // instructions.
  surface.trig.reserve(g + 1);
  surface.terms.reserve(g + 1);
  std::vector<S> integrand(g + 1);  // dV_Z / ds
  for (int i = 0; i <= g; ++i) {
    const S theta = d.theta_plus + ctx.s[i] * d.span;
    surfaceAt<S>(ctx, d.alpha, i, theta, d.span, surface.q[i], surface.lam[i], surface.dlam[i]);
    surface.trig.push_back(generic::trig<S>(ctx.chain, surface.q[i]));
    surface.terms.push_back(generic::dynamicsTerms<S>(ctx.chain, ctx.md, ctx.gravity, surface.trig[i], surface.lam[i]));
    surface.kappa[i] = S(0.0);
    for (int k = 0; k < ctx.n; ++k) surface.kappa[i] += surface.terms[i].M(0, k) * surface.lam[i][k];
    integrand[i] = surface.kappa[i] * surface.terms[i].G[0] * d.span;
  }
  surface.v_z = cumulativeIntegral(integrand, g);
  return surface;
}

template <class S>
struct PoincareMap {
  S delta;       // sigma+ / sigma- across the impact
  S multiplier;  // delta^2, the map's slope
};

// The impact on the surface and the Poincare map: zeta+ its fixed point, the multiplier bounded.
template <class S>
PoincareMap<S> poincareConstraints(const DesignContext& ctx, const ImpactInvariance<S>& d, const StepSurface<S>& surface,
                                   ConstraintSink<S>& sink) {
  S sigma_plus = S(0.0);
  for (int k = 0; k < ctx.n; ++k) sigma_plus += surface.terms[0].M(0, k) * d.qdot_plus[k];
  PoincareMap<S> map;
  map.delta = sigma_plus / surface.kappa[ctx.grid];
  map.multiplier = map.delta * map.delta;
  sink.equality((d.zeta_plus * (1.0 - map.multiplier) + map.multiplier * surface.v_z[ctx.grid]) / ctx.zeta_scale,
                ConstraintKind::PoincareFixedPoint);
  sink.inequality(map.multiplier - ctx.request.multiplier_bound, ConstraintKind::MultiplierBound);
  return map;
}

template <class S>
S floorPositive(const S& x, double floor) {
  // The floor keeps a zero derivative of the right size (AD expressions need coherent sizes).
  return generic::valueOf(x) > floor ? x : S(x * 0.0 + floor);
}

// The periodic motion at one grid point.
template <class S>
struct OrbitPoint {
  S zeta;                  // sigma^2 / 2, kg^2 m^4 / s^2
  S thd2;                  // thetadot^2, rad^2/s^2
  S thetadot;              // rad/s, floored above zero
  SVec<S> tau;             // joint torques, N m
  S fx, fy;                // the contact force, N
  generic::Vec2<S> swing;  // the swing contact's position, m
};

// Along the orbit thetadot^2 = 2 zeta / kappa^2 and thetaddot comes from row 0 of the dynamics
// with tau_0 = 0; the torques and the contact force follow.
template <class S>
OrbitPoint<S> orbitAt(const DesignContext& ctx, const StepSurface<S>& surface, const S& zeta_plus, int i) {
  const int n = ctx.n;
  const generic::Terms<S>& terms = surface.terms[i];
  const SVec<S>& lam = surface.lam[i];
  const SVec<S>& dlam = surface.dlam[i];
  OrbitPoint<S> p;
  p.zeta = zeta_plus - surface.v_z[i];
  p.thd2 = 2.0 * p.zeta / (surface.kappa[i] * surface.kappa[i]);
  S m0_dlam = S(0.0);
  for (int k = 0; k < n; ++k) m0_dlam += terms.M(0, k) * dlam[k];
  const S thdd = -((m0_dlam + terms.C[0]) * p.thd2 + terms.G[0]) / surface.kappa[i];
  SVec<S> qdd(n);
  for (int k = 0; k < n; ++k) qdd[k] = lam[k] * thdd + dlam[k] * p.thd2;
  p.tau.resize(n);
  for (int j = 0; j < n; ++j) {
    S sum = terms.C[j] * p.thd2 + terms.G[j];
    for (int k = 0; k < n; ++k) sum += terms.M(j, k) * qdd[k];
    p.tau[j] = sum;
  }
  // The contact force: the velocity part scales with thetadot^2 (no square root needed).
  const SVec<S> w_unit = generic::angleMapApply<S>(ctx.chain, lam);
  const SVec<S> wdot = generic::angleMapApply<S>(ctx.chain, qdd);
  const RowN h_row = ctx.md.h.transpose();
  const RowN h_across = ctx.chain.has_across ? RowN(ctx.md.h_across.transpose()) : RowN::Zero(n);
  const SVec<S> zero = SVec<S>::Zero(n);
  const generic::Vec2<S> f_velocity = generic::pointAcceleration<S>(surface.trig[i], h_row, h_across, w_unit, zero);
  const generic::Vec2<S> f_accel = generic::pointAcceleration<S>(surface.trig[i], h_row, h_across, zero, wdot);
  p.fx = f_velocity[0] * p.thd2 + f_accel[0];
  p.fy = f_velocity[1] * p.thd2 + f_accel[1] + ctx.weight;
  p.swing = generic::point<S>(surface.trig[i], ctx.chain.swing_contact.along, ctx.chain.swing_contact.across);
  p.thetadot = sqrt(floorPositive<S>(p.thd2, 1e-8));
  return p;
}

// The stance at grid point i: the contact force above its margin and in the friction cone,
// thetadot away from zero, kappa > 0, the torso upright, the swing contact above the clearance.
template <class S>
void stanceConstraints(const DesignContext& ctx, const StepSurface<S>& surface, const OrbitPoint<S>& p, const S& zeta_plus,
                       int i, ConstraintSink<S>& sink) {
  const GaitDesignRequest& rq = ctx.request;
  const double min_force = minNormalForce(rq, ctx.weight);
  sink.inequality((min_force - p.fy) / ctx.weight, ConstraintKind::NormalForce);
  sink.inequality((p.fx - rq.max_friction_ratio * p.fy) / ctx.weight, ConstraintKind::FrictionForward);
  sink.inequality((-p.fx - rq.max_friction_ratio * p.fy) / ctx.weight, ConstraintKind::FrictionBackward);
  sink.inequality((rq.min_phase_rate_fraction * rq.min_phase_rate_fraction * zeta_plus - p.zeta) / ctx.zeta_scale,
                  ConstraintKind::PhaseRateMargin);
  sink.inequality((0.05 * ctx.kappa_scale - surface.kappa[i]) / ctx.kappa_scale, ConstraintKind::KappaPositive);
  // The torso upright within the lean bound: its direction's vertical part at least cos(bound).
  sink.inequality(std::cos(rq.max_torso_lean_rad) - surface.trig[i].s[ctx.torso], ConstraintKind::TorsoLean);
  if (i > 0 && i < ctx.grid)
    sink.inequality((swingClearanceFloor(rq, ctx.s[i]) - p.swing[1]) / ctx.ell,
                    ConstraintKind::SwingClearance);
}

// The joints at grid point i: above the ground, within their angle limits, and their torques and
// speeds within the robot file's and the request's limits.
template <class S>
void jointConstraints(const DesignContext& ctx, const StepSurface<S>& surface, const OrbitPoint<S>& p, int i,
                      ConstraintSink<S>& sink) {
  const GaitDesignRequest& rq = ctx.request;
  const ChainModel& chain = ctx.chain;
  for (int j = 1; j < ctx.n; ++j) {
    const generic::Vec2<S> joint = generic::point<S>(surface.trig[i], chain.joint_along.row(j), chain.joint_across.row(j));
    sink.inequality(-joint[1] / ctx.ell, ConstraintKind::JointAboveGround, j);
    const JointData& jd = ctx.robot->joints[j];
    // Joint limits at the grid points (alpha_2..alpha_M are also bounded by them; bounding
    // alpha_0, alpha_1 too, which would hold the limits everywhere by the convex hull property,
    // is too strict: alpha_1 carries the post-impact velocity and leaves the range when a joint
    // is fast after the impact).
    const JointRange range = designJointRange(jd, ctx.request);
    if (std::isfinite(range.upper)) sink.inequality(surface.q[i][j] - range.upper, ConstraintKind::UpperLimit, j);
    if (std::isfinite(range.lower)) sink.inequality(range.lower - surface.q[i][j], ConstraintKind::LowerLimit, j);
    const double torque_limit = jointTorqueLimit(jd, rq);
    if (std::isfinite(torque_limit)) {
      sink.inequality((p.tau[j] - torque_limit) / torque_limit, ConstraintKind::TorqueLimit, j);
      sink.inequality((-p.tau[j] - torque_limit) / torque_limit, ConstraintKind::TorqueLimit, j);
    }
  }
  for (int j = 0; j < ctx.n; ++j) {  // the passive contact too: a flipping toe is no walk
    const S speed = surface.lam[i][j] * p.thetadot;
    sink.inequality((speed - rq.max_joint_speed_radps) / rq.max_joint_speed_radps, ConstraintKind::SpeedLimit, j);
    sink.inequality((-speed - rq.max_joint_speed_radps) / rq.max_joint_speed_radps, ConstraintKind::SpeedLimit, j);
  }
}

// Simpson's rule weights on the grid (even number of intervals), times the interval.
double simpsonWeight(int i, int grid) {
  const double h = 1.0 / grid;
  if (i == 0 || i == grid) return h / 3.0;
  return (i % 2 ? 4.0 : 2.0) * h / 3.0;
}

// The step's integrals over the grid points (Simpson's rule) and the orbit's extremes in plain numbers.
template <class S>
struct StepTotals {
  S period = S(0.0);  // s
  S cost = S(0.0);    // integral of |tau|^2 dt, N^2 m^2 s
  double positive_work = 0.0;  // J: every actuated joint's positive work over the step
  double min_fy = std::numeric_limits<double>::infinity();         // N
  double peak_friction_ratio = 0.0;                                // |F_x| / F_y
  double min_clearance = std::numeric_limits<double>::infinity();  // m, s in [0.1, 0.9]
  std::vector<double> peak_torque;                                 // N m, per joint

  explicit StepTotals(int n) : peak_torque(n, 0.0) {}

  // `lam`: dq/dtheta at the point. Joint j's power tau_j lam_j thetadot over dt = |dtheta / thetadot|
  // is tau_j lam_j dtheta, with dtheta = span ds along the step.
  void add(const DesignContext& ctx, const S& span, const OrbitPoint<S>& p, const SVec<S>& lam, int i) {
    const double w = simpsonWeight(i, ctx.grid);
    period += w * abs(span) / p.thetadot;
    S tau_sq = S(0.0);
    for (int j = 1; j < ctx.n; ++j) tau_sq += p.tau[j] * p.tau[j];
    for (int j = 1; j < ctx.n; ++j)
      positive_work += w * std::max(0.0, generic::valueOf(p.tau[j] * lam[j] * span));
    cost += w * tau_sq * abs(span) / p.thetadot;
    const double fy = generic::valueOf(p.fy);
    min_fy = std::min(min_fy, fy);
    if (fy > 0) peak_friction_ratio = std::max(peak_friction_ratio, std::abs(generic::valueOf(p.fx)) / fy);
    if (ctx.s[i] >= 0.1 - 1e-12 && ctx.s[i] <= 0.9 + 1e-12)
      min_clearance = std::min(min_clearance, generic::valueOf(p.swing[1]));
    for (int j = 0; j < ctx.n; ++j) peak_torque[j] = std::max(peak_torque[j], std::abs(generic::valueOf(p.tau[j])));
  }
};

// The landing. Velocities at the impact scale with thetadot-.
template <class S>
struct Landing {
  generic::Vec2<S> swing_minus;  // the swing contact at the impact, m
  S thetadot_minus;              // rad/s
  S px, py;                      // the impulse on the new contact, N s
  S lift;                        // the old stance contact's upward speed after the impact, m/s
};

// The landing: on the ground at the step length, moving down; the old contact lifts; the
// impulse in the friction cone and pointing up.
template <class S>
Landing<S> landingConstraints(const DesignContext& ctx, const ImpactInvariance<S>& d, const StepSurface<S>& surface,
                              ConstraintSink<S>& sink) {
  const GaitDesignRequest& rq = ctx.request;
  const ChainModel& chain = ctx.chain;
  Landing<S> l;
  l.swing_minus = generic::point<S>(d.trig_minus, chain.swing_contact.along, chain.swing_contact.across);
  sink.equality(l.swing_minus[1] / ctx.ell, LandingConstraint::SwingOnGround);
  sink.equality((l.swing_minus[0] - rq.step_length_m) / ctx.ell, LandingConstraint::StepLength);
  const auto j_swing = generic::pointJacobian<S>(chain, d.trig_minus, chain.swing_contact.along, chain.swing_contact.across);
  S dy_ds = S(0.0);
  for (int k = 0; k < ctx.n; ++k) dy_ds += j_swing(1, k) * d.lam_minus[k] * d.span;
  sink.inequality((dy_ds + 0.02 * ctx.ell) / ctx.ell, LandingConstraint::SwingMovingDown);
  const S zeta_minus = d.zeta_plus - surface.v_z[ctx.grid];
  const double span_sign = generic::valueOf(d.span) > 0 ? 1.0 : -1.0;
  l.thetadot_minus = span_sign * sqrt(floorPositive<S>(2.0 * zeta_minus, 1e-8)) / surface.kappa[ctx.grid];
  l.px = d.impact.impulse[0] * l.thetadot_minus;
  l.py = d.impact.impulse[1] * l.thetadot_minus;
  const double impulse_scale = ctx.total_mass_kg * ctx.velocity_scale;
  sink.inequality(-l.py / impulse_scale, LandingConstraint::ImpulseUp);
  sink.inequality((l.px - rq.max_friction_ratio * l.py) / impulse_scale, LandingConstraint::ImpulseFrictionForward);
  sink.inequality((-l.px - rq.max_friction_ratio * l.py) / impulse_scale, LandingConstraint::ImpulseFrictionBackward);
  l.lift = d.impact.base_velocity[1] * l.thetadot_minus;
  sink.inequality((ctx.request.min_lift_speed_fraction * ctx.velocity_scale - l.lift) / ctx.velocity_scale,
                  LandingConstraint::OldContactLifting);
  return l;
}

// The design and its orbit in plain numbers, into `out`.
template <class S>
void recordDesign(const DesignContext& ctx, const ImpactInvariance<S>& d, const StepSurface<S>& surface,
                  const PoincareMap<S>& map, const StepTotals<S>& totals, const Landing<S>& landing, Evaluation<S>& out) {
  out.alpha.assign(ctx.m + 1, VectorN(ctx.na));
  for (int k = 0; k <= ctx.m; ++k)
    for (int r = 0; r < ctx.na; ++r) out.alpha[k][r] = generic::valueOf(d.alpha[k][r]);
  out.theta_plus = generic::valueOf(d.theta_plus);
  out.theta_minus = generic::valueOf(d.theta_minus);
  out.zeta_plus = generic::valueOf(d.zeta_plus);
  out.v_z_max = 0.0;
  out.kappa_mean = 0.0;
  for (int i = 0; i <= ctx.grid; ++i) {
    out.v_z_max = std::max(out.v_z_max, generic::valueOf(surface.v_z[i]));
    out.kappa_mean += generic::valueOf(surface.kappa[i]) / (ctx.grid + 1);
  }
  out.v_z_minus = generic::valueOf(surface.v_z[ctx.grid]);
  OrbitSummary& o = out.orbit;
  o.delta = generic::valueOf(map.delta);
  o.multiplier = generic::valueOf(map.multiplier);
  o.zeta_plus = out.zeta_plus;
  o.thetadot_plus_radps = generic::valueOf(d.thetadot_plus_unit * landing.thetadot_minus);
  o.step_period_s = generic::valueOf(totals.period);
  o.step_length_m = generic::valueOf(landing.swing_minus[0]);
  o.speed_mps = o.step_length_m / o.step_period_s;
  o.min_normal_force_N = totals.min_fy;
  o.peak_friction_ratio = totals.peak_friction_ratio;
  const double py = generic::valueOf(landing.py);
  o.impulse_friction_ratio = py > 0 ? std::abs(generic::valueOf(landing.px)) / py : std::numeric_limits<double>::infinity();
  o.old_contact_lift_mps = generic::valueOf(landing.lift);
  o.min_swing_clearance_m = totals.min_clearance;
  o.cost = generic::valueOf(totals.cost) / ctx.request.step_length_m;
  o.cost_of_transport = totals.positive_work / (ctx.weight * o.step_length_m);
  o.peak_torque_Nm = totals.peak_torque;
}

// The whole nonlinear program at one point: the cost and every constraint's value into `out`,
// and what each constraint is into `labels` when a report asks (null on the solver's path, where
// the evaluation runs with AD for every SLSQP iterate).
template <class S>
void evaluate(const DesignContext& ctx, const std::vector<S>& x, Evaluation<S>& out, ConstraintLabels* labels) {
  ConstraintSink<S> sink(out, labels);
  const ImpactInvariance<S> d = impactInvariance(ctx, x);
  const StepSurface<S> surface = surfaceOnGrid(ctx, d);
  const PoincareMap<S> map = poincareConstraints(ctx, d, surface, sink);
  StepTotals<S> totals(ctx.n);
  for (int i = 0; i <= ctx.grid; ++i) {
    const OrbitPoint<S> point = orbitAt(ctx, surface, d.zeta_plus, i);
    stanceConstraints(ctx, surface, point, d.zeta_plus, i, sink);
    jointConstraints(ctx, surface, point, i, sink);
    totals.add(ctx, d.span, point, surface.lam[i], i);
  }
  const Landing<S> landing = landingConstraints(ctx, d, surface, sink);
  const GaitDesignRequest& rq = ctx.request;
  if (rq.speed_mps > 0)
    sink.equality((rq.step_length_m / totals.period - rq.speed_mps) / ctx.velocity_scale, ConstraintKind::Speed);
  out.cost = totals.cost / (rq.step_length_m * ctx.cost_scale);
  recordDesign(ctx, d, surface, map, totals, landing, out);
}

DesignContext makeContext(const RobotDescription& robot, const GaitDesignRequest& rq, int grid) {
  checkDesignableRobot(robot, rq.degree);
  if (grid < 4 || grid % 2) throw GaitDesignError("gait design: grid_intervals " + std::to_string(grid) +
                                                  " is not valid; valid: an even number >= 4");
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
  ctx.ell = standingHipHeight(robot, ctx.chain);
  ctx.weight = ctx.total_mass_kg * ctx.gravity;
  ctx.kappa_scale = ctx.total_mass_kg * ctx.ell * ctx.ell;
  ctx.zeta_scale = 0.5 * ctx.kappa_scale * ctx.kappa_scale;
  ctx.velocity_scale = std::sqrt(ctx.gravity * ctx.ell);
  ctx.cost_scale = ctx.weight * ctx.weight * ctx.ell * ctx.ell * std::sqrt(ctx.ell / ctx.gravity) / ctx.ell;
  return ctx;
}


// The constraints whose value exceeds `tol`, grouped by kind with the largest value of each
// ("the normal force (0.0272); the step length (0.00586)"); `worst` receives the largest value.
std::string violatedConstraints(const DesignContext& ctx, const std::vector<double>& ineq, const std::vector<double>& eq,
                                const ConstraintLabels& labels, double tol, double& worst) {
  std::map<std::string, double> kinds;
  worst = 0.0;
  const auto add = [&](const ConstraintLabel& label, double v) {
    worst = std::max(worst, v);
    if (v <= tol) return;
    const std::string kind = constraintName(ctx, label);
    kinds[kind] = std::max(kinds[kind], v);
  };
  for (std::size_t i = 0; i < ineq.size(); ++i) add(labels.inequality[i], ineq[i]);
  for (std::size_t i = 0; i < eq.size(); ++i) add(labels.equality[i], std::abs(eq[i]));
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
std::string activeConstraints(const DesignContext& ctx, const std::vector<double>& ineq, const ConstraintLabels& labels,
                              double band) {
  std::map<std::string, int> kinds;
  for (std::size_t i = 0; i < ineq.size(); ++i)
    if (ineq[i] > -band) ++kinds[constraintName(ctx, labels.inequality[i])];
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

namespace {

// The [constraints] of a design (robot, phase, theta+, theta-, coefficients) and its request.
template <class Alpha>
void setConstraints(const DesignContext& ctx, const std::vector<Alpha>& alpha, double theta_plus, double theta_minus,
                    PeriodicGaitDesign& design) {
  design.robot_name = ctx.robot->name;
  design.robot_path = ctx.robot->source;
  design.phase.assign(ctx.phase.data(), ctx.phase.data() + ctx.n);
  design.theta_plus_rad = theta_plus;
  design.theta_minus_rad = theta_minus;
  design.alpha.resize(ctx.na, ctx.m + 1);
  for (int k = 0; k <= ctx.m; ++k) design.alpha.col(k) = alpha[k];
  design.request = ctx.request;
}

}  // namespace

PeriodicGaitDesign straightStepDesign(const RobotDescription& robot, const GaitDesignRequest& request,
                                      double hip_fraction) {
  checkDesignRequest(request);
  const DesignContext ctx = makeContext(robot, request, request.grid_intervals);
  // Only the ends of the SLSQP start: its alpha_1, impact-invariant for a straight step's landing
  // velocity, can lie far outside the joint limits (the collocation imposes the impact itself).
  const ImpactInvariance<double> ends = impactInvariance<double>(ctx, initialGuess(ctx, Start{hip_fraction, 1.0}));
  std::vector<VectorN> line(ctx.m + 1);
  for (int k = 0; k <= ctx.m; ++k) line[k] = ends.alpha[0] + (double(k) / ctx.m) * (ends.alpha[ctx.m] - ends.alpha[0]);
  PeriodicGaitDesign design;
  setConstraints(ctx, line, ends.theta_plus, ends.theta_minus, design);
  return design;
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
  ConstraintLabels labels;
  evaluate<double>(ctx, packVariables(ctx, alpha, design.theta_minus_rad, zeta_star), second, &labels);
  double worst = 0.0;
  const std::string text = violatedConstraints(ctx, second.inequality, second.equality, labels, tolerance, worst);
  if (violations) {
    violations->clear();
    if (mult >= 1.0) violations->push_back("the multiplier is " + std::to_string(mult) + " (no stable fixed point)");
    if (!text.empty()) violations->push_back(text);
  }
  second.orbit.check_intervals = ctx.grid;
  second.orbit.max_between_grid_excess = worst;
  return second.orbit;
}

PeriodicGaitDesign optimizeGait(const RobotDescription& robot, const GaitDesignRequest& request,
                                const DesignProgress& progress) {
  const auto start = std::chrono::steady_clock::now();
  checkDesignRequest(request);
  if (request.objective != GaitObjective::TorqueSquared)
    throw GaitDesignError(std::string("gait design: objective ") + objectiveName(request.objective) +
                          " is for --method collocation; slsqp minimises torque-squared only");
  if (request.robust_alpha > 0)
    throw GaitDesignError("gait design: robust_alpha is for --method collocation; slsqp designs for the nominal "
                          "model only");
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
    // (friction ratio x1.5, half the normal-force margin, three times the joint speed limit),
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
      relaxed.request.max_friction_ratio *= 1.5;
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
  // The design at the solver's point, with the constraints' labels for the report.
  Evaluation<double> final_eval;
  ConstraintLabels labels;
  evaluate<double>(ctx, x, final_eval, &labels);
  double worst = 0.0;
  const std::string violated =
      violatedConstraints(ctx, final_eval.inequality, final_eval.equality, labels, 10 * request.constraint_tolerance, worst);
  design.solver.max_violation = worst;
  design.solver.active_constraint =
      violated.empty() ? activeConstraints(ctx, final_eval.inequality, labels, 1e-5) : "violated: " + violated;
  design.solver.evaluations = problem.evaluations;
  design.solver.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  design.solver.mesh_intervals = request.grid_intervals;
  setConstraints(ctx, final_eval.alpha, final_eval.theta_plus, final_eval.theta_minus, design);
  // The record: the orbit recomputed on the verification grid (the design grid's quadratures are coarse).
  std::vector<std::string> excess;
  design.orbit = checkOrbit(robot, design, verificationIntervals(request.grid_intervals), &excess);
  for (const std::string& e : excess) design.orbit.between_grid_excess += (design.orbit.between_grid_excess.empty() ? "" : "; ") + e;
  return design;
}

}  // namespace biped::gaits

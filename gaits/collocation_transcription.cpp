// The AD scalars carry up to kMaxLocal derivatives and the scalar-generic dynamics keep their
// matrices at a fixed maximum size on the stack, beyond Eigen's default per-object check (a few
// hundred kB each, a few MB at most inside the main thread's stack).
#define EIGEN_STACK_ALLOCATION_LIMIT 0
#include "gaits/collocation_transcription.hpp"

#include "biped/dynamics/biped_dynamics.hpp"
#include "biped/model/chain_geometry.hpp"
#include "gaits/design_autodiff.hpp"
#include "gaits/gait_design_limits.hpp"
#include "gaits/gait_optimizer.hpp"


#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>

namespace biped::gaits {

namespace {

// The widest block: the output constraints of a nine-link point at degree 12, 2 x 9 states, 3
// shared numbers and 8 x 13 coefficients.
constexpr int kMaxLocal = 160;
using AD = DesignAD<kMaxLocal>;

constexpr double kInfinity = 1e20;  // IPOPT's default reads |bound| >= 1e19 as none
constexpr double kMinPhaseSpan_rad = 0.05;
constexpr double kMinDownSpeedFraction = 0.02;  // of sqrt(g l): the swing contact's touchdown speed

enum class BlockKind { Point, Surface, Interval, Boundary, Objective };

enum class RowKind {
  Dynamics,
  NormalForce,
  FrictionForward,
  FrictionBackward,
  TorsoLean,
  JointAboveGround,
  MomentumMargin,
  Output,
  OutputRate,
  OutputAcceleration,
  PhaseRate,
  SwingClearance,
  MidpointDefect,
  SimpsonDefect,
  ThetaPlus,
  ThetaMinus,
  PhaseSpan,
  PeriodicConfiguration,
  PeriodicVelocity,
  SigmaPlus,
  MultiplierBound,
  Landing,
  Speed,
  PositiveWork,
  PeakTorque,
  // The same motion with mass set `mass_set` of the robust design (request.robust_alpha).
  RobustImpulse,
  RobustLift,
};

struct Row {
  RowKind kind;
  int joint;  // the coordinate of the per-joint kinds, else -1
  int where;  // the point, the interval, or -1 for the boundary
  bool equality;
  LandingConstraint landing = LandingConstraint::SwingOnGround;  // which, of kind Landing
  int mass_set = -1;  // of the Robust kinds
};

struct Block {
  BlockKind kind;
  int index = 0;  // the point or the interval
  std::vector<int> variables;
  int first_row = 0, rows = 0, first_nonzero = 0;
  // The Hessian of the block's rows: the local variables it is differenced in (every other one
  // enters the block linearly and is multiplied by differenced ones only: tau, sigma+ and qddot
  // in a point, the coefficients in the surface, the states in an interval), and for each local
  // pair (i, j <= i), row-major, the Lagrangian Hessian's entry it adds to (-1: zero by that).
  std::vector<int> differenced{};
  std::vector<int> hessian_slots{};
};

// Where a block's evaluation puts its values and, when `rows` is given, what each is.
template <class S>
struct Sink {
  std::vector<S> values;
  std::vector<Row>* rows = nullptr;
  int where = -1;
  void equal(const S& value, RowKind kind, int joint = -1) { add(value, kind, joint, true); }
  void atMost(const S& value, RowKind kind, int joint = -1) { add(value, kind, joint, false); }
  void equal(const S& value, LandingConstraint which) { add(value, RowKind::Landing, -1, true, which); }
  void atMost(const S& value, LandingConstraint which) { add(value, RowKind::Landing, -1, false, which); }
  void add(const S& value, RowKind kind, int joint, bool equality,
           LandingConstraint which = LandingConstraint::SwingOnGround) {
    values.push_back(value);
    if (rows) rows->push_back({kind, joint, where, equality, which, mass_set});
  }
  int mass_set = -1;  // set while a robust mass set's rows are added
};

template <class S>
generic::Vec<S> take(const std::vector<S>& v, int offset, int size) {
  generic::Vec<S> out(size);
  for (int i = 0; i < size; ++i) out[i] = v[offset + i];
  return out;
}


}  // namespace

struct CollocationTranscription::Model {
  RobotDescription robot;
  GaitDesignRequest request;
  ChainModel chain;
  MassDistribution md;
  // The robust design's mass sets (request.robust_alpha > 0): the distribution and total of the
  // reference tree's masses, and the instant and stance they are the actual masses of.
  struct MassSet {
    MassDistribution md;
    double total_mass_kg = 0.0;
    double t_s = 0.0;
    Stance stance = Stance::Right;
  };
  std::vector<MassSet> mass_sets;
  RowN phase;
  double direction = 1.0;
  int n = 0, na = 0, m = 0, intervals = 0, points = 0, torso = 0;
  double total_mass_kg = 0.0, gravity = 9.81, weight = 1.0, ell = 1.0, velocity_scale = 1.0;
  double momentum_scale = 1.0;  // kg m^2/s: the whole robot turning at 1 rad/s about the contact
  double cost_scale = 1.0;      // N^2 m s per m
  double torque_unit = 1.0;     // N m: the torque that costs one unit of |tau|^2 (and of the peak)
  double power_scale = 1.0;     // W: the weight times sqrt(g l)
  // The scaled objective: squared_weight (T / (N L cost_scale)) sum_p w_p |tau_p|^2
  //   + work_weight (T / (N m g L)) sum_p w_p sum_j work_jp + peak_weight peak / torque_unit,
  // work_jp >= max(tau_j qdot_j, 0) and peak >= |tau_jp| the objective's own variables (slack and
  // epigraph) held by the Objective blocks. The |tau|^2 term is kept, small, under the other two
  // objectives: it makes the torques that do not set the objective unique.
  double squared_weight = 1.0, work_weight = 0.0, peak_weight = 0.0;
  std::vector<double> binomial[3];  // C(M - d, k) for d = 0, 1, 2
  std::vector<Block> blocks;
  std::vector<Row> rows;
  int nonzeros = 0;
  std::vector<int> hessian_rows, hessian_columns;  // the Lagrangian Hessian's lower triangle, no duplicates
  std::vector<int> cost_tau_slots, cost_tau_duration_slots;  // the cost's entries, per tau variable
  std::vector<int> cost_work_duration_slots;                  // per work variable
  std::vector<double> typical;                     // 1 / the solver's scale of each variable

  int pointStride() const { return 3 * n + na; }
  int shared() const { return points * pointStride(); }  // T, theta+, theta-, sigma+, alpha
  int objectiveBase() const { return shared() + 4 + na * (m + 1); }  // the objective's variables
  int objectiveVariables() const {
    return request.objective == GaitObjective::CostOfTransport ? points * na
           : request.objective == GaitObjective::PeakTorque    ? 1
                                                               : 0;
  }
  int variables() const { return objectiveBase() + objectiveVariables(); }
  int alpha(int r, int k) const { return shared() + 4 + k * na + r; }
  int work(int p, int r) const { return objectiveBase() + p * na + r; }  // J/s: joint r + 1's positive power
  int peak() const { return objectiveBase(); }                             // N m
};

namespace {

using Model = CollocationTranscription::Model;

// Simpson's weight of point p for the integral over the step, in units of h = T / N.
double simpsonWeight(const Model& md, int p) {
  if (p % 2) return 4.0 / 6.0;
  return (p == 0 || p == md.points - 1) ? 1.0 / 6.0 : 2.0 / 6.0;
}

// The dynamics, the contact force, the posture and the momentum margin at one point. Local
// variables: q, qdot, qddot, tau, sigma+.
template <class S>
void pointConstraints(const Model& md, const std::vector<S>& v, Sink<S>& sink) {
  const int n = md.n;
  const generic::Vec<S> q = take(v, 0, n), qdot = take(v, n, n), qddot = take(v, 2 * n, n);
  const S sigma_plus = v[3 * n + md.na];
  const generic::Trig<S> t = generic::trig<S>(md.chain, q);
  const generic::Terms<S> terms = generic::dynamicsTerms<S>(md.chain, md.md, md.gravity, t, qdot);
  const double torque_scale = md.weight * md.ell;
  for (int j = 0; j < n; ++j) {
    S residual = terms.C[j] + terms.G[j];
    for (int k = 0; k < n; ++k) residual += terms.M(j, k) * qddot[k];
    if (j > 0) residual -= v[3 * n + j - 1];
    sink.equal(residual / torque_scale, RowKind::Dynamics, j);
  }
  const GaitDesignRequest& rq = md.request;
  const generic::Vec2<S> f = generic::contactForce<S>(md.chain, md.md, md.total_mass_kg, md.gravity, t, qdot, qddot);
  sink.atMost((minNormalForce(rq, md.weight) - f[1]) / md.weight, RowKind::NormalForce);
  sink.atMost((f[0] - rq.max_friction_ratio * f[1]) / md.weight, RowKind::FrictionForward);
  sink.atMost((-f[0] - rq.max_friction_ratio * f[1]) / md.weight, RowKind::FrictionBackward);
  // The torso upright within the lean bound: its direction's vertical part at least cos(bound).
  sink.atMost(std::cos(rq.max_torso_lean_rad) - t.s[md.torso], RowKind::TorsoLean);
  for (int j = 1; j < n; ++j) {
    const generic::Vec2<S> joint = generic::point<S>(t, md.chain.joint_along.row(j), md.chain.joint_across.row(j));
    sink.atMost(-joint[1] / md.ell, RowKind::JointAboveGround, j);
  }
  // sigma = (M qdot)_0 keeps the sign of the phase rate (kappa > 0 on the surface); its size at
  // least a fraction of sigma+ is zeta >= fraction^2 zeta+ of the SLSQP design.
  S sigma = S(0.0);
  for (int k = 0; k < n; ++k) sigma += terms.M(0, k) * qdot[k];
  sink.atMost(md.direction * (rq.min_phase_rate_fraction * sigma_plus - sigma) / md.momentum_scale,
              RowKind::MomentumMargin);
}

// The outputs of the virtual constraints, their rates and accelerations, and the phase at one
// point. Local variables: q, qdot, qddot, T, theta+, theta-, alpha (k-major).
template <class S>
void surfaceConstraints(const Model& md, int point, const std::vector<S>& v, Sink<S>& sink) {
  const int n = md.n, na = md.na, m = md.m;
  const generic::Vec<S> q = take(v, 0, n), qdot = take(v, n, n), qddot = take(v, 2 * n, n);
  const S duration = v[3 * n], theta_plus = v[3 * n + 1], theta_minus = v[3 * n + 2];
  const int alpha0 = 3 * n + 3;
  const auto alpha = [&](int k, int r) -> const S& { return v[alpha0 + k * na + r]; };
  const S span = theta_minus - theta_plus;
  const S thetadot = phaseOf<S>(md.phase, qdot), thetaddot = phaseOf<S>(md.phase, qddot);
  const S s = (phaseOf<S>(md.phase, q) - theta_plus) / span;
  // Powers of s and 1 - s for the Bernstein polynomials of degrees M, M - 1, M - 2.
  std::vector<S> s_pow(m + 1), r_pow(m + 1);
  s_pow[0] = r_pow[0] = S(1.0);
  for (int k = 1; k <= m; ++k) {
    s_pow[k] = s_pow[k - 1] * s;
    r_pow[k] = r_pow[k - 1] * (1.0 - s);
  }
  for (int r = 0; r < na; ++r) {
    S b = S(0.0), db = S(0.0), ddb = S(0.0);
    for (int k = 0; k <= m; ++k) b += md.binomial[0][k] * s_pow[k] * r_pow[m - k] * alpha(k, r);
    for (int k = 0; k < m; ++k)
      db += (double(m) * md.binomial[1][k]) * s_pow[k] * r_pow[m - 1 - k] * (alpha(k + 1, r) - alpha(k, r));
    for (int k = 0; k < m - 1; ++k)
      ddb += (double(m * (m - 1)) * md.binomial[2][k]) * s_pow[k] * r_pow[m - 2 - k] *
             (alpha(k + 2, r) - 2.0 * alpha(k + 1, r) + alpha(k, r));
    sink.equal(q[r + 1] - b, RowKind::Output, r + 1);
    sink.equal(qdot[r + 1] - db * thetadot / span, RowKind::OutputRate, r + 1);
    sink.equal((qddot[r + 1] - ddb * thetadot * thetadot / (span * span) - db * thetaddot / span) * duration * duration,
               RowKind::OutputAcceleration, r + 1);
  }
  const GaitDesignRequest& rq = md.request;
  sink.atMost(md.direction * (rq.min_phase_rate_fraction * span - thetadot * duration), RowKind::PhaseRate);
  if (point > 0 && point < md.points - 1) {
    const generic::Trig<S> t = generic::trig<S>(md.chain, q);
    const generic::Vec2<S> swing = generic::point<S>(t, md.chain.swing_contact.along, md.chain.swing_contact.across);
    sink.atMost((swingClearanceFloor(rq, s) - swing[1]) / md.ell, RowKind::SwingClearance);
  }
}

// The Hermite-Simpson defects of one interval along the phase, x = (theta, thetadot) with
// xdot = (thetadot, thetaddot), theta = c q: the other n - 1 directions of the state are the
// virtual constraints' at every point, so their defects would only repeat these (and, counted
// with them, give more equalities than variables). Local variables: q, qdot, qddot at the
// interval's start, midpoint and end, then T.
template <class S>
void intervalConstraints(const Model& md, const std::vector<S>& v, Sink<S>& sink) {
  const int n = md.n;
  const S h = v[9 * n] / double(md.intervals);
  const auto along = [&](int point, int part) { return phaseOf<S>(md.phase, take(v, 3 * n * point + part * n, n)); };
  for (int part = 0; part < 2; ++part) {  // x = theta, then x = thetadot
    const S x_a = along(0, part), x_m = along(1, part), x_b = along(2, part);
    const S f_a = along(0, part + 1), f_m = along(1, part + 1), f_b = along(2, part + 1);
    sink.equal(x_m - 0.5 * (x_a + x_b) - (h / 8.0) * (f_a - f_b), RowKind::MidpointDefect, part);
    sink.equal(x_b - x_a - (h / 6.0) * (f_a + 4.0 * f_m + f_b), RowKind::SimpsonDefect, part);
  }
}

// The two ends of the step: the phase's ends, the impact and the stance exchange from node N to
// node 0, the landing. Local variables: q_0, qdot_0, q_N, qdot_N, T, theta+, theta-, sigma+.
template <class S>
void boundaryConstraints(const Model& md, const std::vector<S>& v, Sink<S>& sink) {
  const int n = md.n;
  const GaitDesignRequest& rq = md.request;
  const ChainModel& chain = md.chain;
  const generic::Vec<S> q0 = take(v, 0, n), qdot0 = take(v, n, n), qN = take(v, 2 * n, n), qdotN = take(v, 3 * n, n);
  const S duration = v[4 * n], theta_plus = v[4 * n + 1], theta_minus = v[4 * n + 2], sigma_plus = v[4 * n + 3];
  sink.equal(theta_plus - phaseOf<S>(md.phase, q0), RowKind::ThetaPlus);
  sink.equal(theta_minus - phaseOf<S>(md.phase, qN), RowKind::ThetaMinus);
  sink.atMost(kMinPhaseSpan_rad - md.direction * (theta_minus - theta_plus), RowKind::PhaseSpan);
  const generic::Vec<S> q_exchanged = generic::exchangeConfiguration<S>(chain, qN);
  for (int j = 0; j < n; ++j) sink.equal(q0[j] - q_exchanged[j], RowKind::PeriodicConfiguration, j);
  const generic::Trig<S> t_minus = generic::trig<S>(chain, qN);
  const generic::Impact<S> impact = generic::touchdown<S>(chain, md.md, md.total_mass_kg, t_minus, qdotN);
  const generic::Vec<S> qdot_exchanged = generic::exchangeVelocity<S>(chain, impact.qdot_plus);
  for (int j = 0; j < n; ++j) sink.equal(qdot0[j] - qdot_exchanged[j], RowKind::PeriodicVelocity, j);
  // sigma+ and sigma- from row 0 of M (gravity and velocity play no part in it).
  const generic::Vec<S> zero = generic::Vec<S>::Zero(n);
  const generic::Terms<S> terms0 = generic::dynamicsTerms<S>(chain, md.md, 0.0, generic::trig<S>(chain, q0), zero);
  const generic::Terms<S> termsN = generic::dynamicsTerms<S>(chain, md.md, 0.0, t_minus, zero);
  S sigma0 = S(0.0), sigma_minus = S(0.0);
  for (int k = 0; k < n; ++k) {
    sigma0 += terms0.M(0, k) * qdot0[k];
    sigma_minus += termsN.M(0, k) * qdotN[k];
  }
  sink.equal((sigma_plus - sigma0) / md.momentum_scale, RowKind::SigmaPlus);
  sink.atMost((sigma_plus * sigma_plus - rq.multiplier_bound * sigma_minus * sigma_minus) /
                  (md.momentum_scale * md.momentum_scale),
              RowKind::MultiplierBound);
  const generic::Vec2<S> swing = generic::point<S>(t_minus, chain.swing_contact.along, chain.swing_contact.across);
  sink.equal(swing[1] / md.ell, LandingConstraint::SwingOnGround);
  sink.equal((swing[0] - rq.step_length_m) / md.ell, LandingConstraint::StepLength);
  const generic::Mat<S> j_swing = generic::pointJacobian<S>(chain, t_minus, chain.swing_contact.along,
                                                            chain.swing_contact.across);
  S swing_vy = S(0.0);
  for (int k = 0; k < n; ++k) swing_vy += j_swing(1, k) * qdotN[k];
  sink.atMost(swing_vy / md.velocity_scale + kMinDownSpeedFraction, LandingConstraint::SwingMovingDown);
  const double impulse_scale = md.total_mass_kg * md.velocity_scale;
  const S px = impact.impulse[0], py = impact.impulse[1];
  sink.atMost(-py / impulse_scale, LandingConstraint::ImpulseUp);
  sink.atMost((px - rq.max_friction_ratio * py) / impulse_scale, LandingConstraint::ImpulseFrictionForward);
  sink.atMost((-px - rq.max_friction_ratio * py) / impulse_scale, LandingConstraint::ImpulseFrictionBackward);
  sink.atMost(rq.min_lift_speed_fraction - impact.base_velocity[1] / md.velocity_scale,
              LandingConstraint::OldContactLifting);
  // The robust design's impact: with each mass set, the impulse inside the floor's cone and the old
  // stance contact lifting. Exact for that model's orbit, whatever its speed: the pre-impact
  // configuration is the surface's at theta-, the velocity is along the surface (qdot = q'
  // thetadot), and the impact map is linear in the velocity, so the signs and the cone hold for
  // every thetadot- once they hold for one. (The stance phase is not held for other models: their
  // orbits pass through other states, `biped gait check` measures them.)
  for (std::size_t k = 0; k < md.mass_sets.size(); ++k) {
    const Model::MassSet& set = md.mass_sets[k];
    sink.mass_set = static_cast<int>(k);
    const generic::Impact<S> other = generic::touchdown<S>(chain, set.md, set.total_mass_kg, t_minus, qdotN);
    const double mu = rq.ground.friction_coefficient;
    sink.atMost((other.impulse[0] - mu * other.impulse[1]) / impulse_scale, RowKind::RobustImpulse);
    sink.atMost((-other.impulse[0] - mu * other.impulse[1]) / impulse_scale, RowKind::RobustImpulse);
    sink.atMost(rq.min_lift_speed_fraction - other.base_velocity[1] / md.velocity_scale, RowKind::RobustLift);
  }
  sink.mass_set = -1;
  if (rq.speed_mps > 0)
    sink.equal((rq.step_length_m / duration - rq.speed_mps) / md.velocity_scale, RowKind::Speed);
}

// The objective's own constraints at one point: each joint's positive power under its slack
// (cost of transport; local variables tau, the actuated joints' qdot, the slacks), or each torque
// under the epigraph variable (peak torque; local variables tau, the peak).
template <class S>
void objectiveConstraints(const Model& md, const std::vector<S>& v, Sink<S>& sink) {
  const int na = md.na;
  if (md.request.objective == GaitObjective::CostOfTransport) {
    for (int r = 0; r < na; ++r)
      sink.atMost((v[r] * v[na + r] - v[2 * na + r]) / md.power_scale, RowKind::PositiveWork, r + 1);
  } else {
    const S& peak = v[na];
    for (int r = 0; r < na; ++r) {
      sink.atMost((v[r] - peak) / md.torque_unit, RowKind::PeakTorque, r + 1);
      sink.atMost((-v[r] - peak) / md.torque_unit, RowKind::PeakTorque, r + 1);
    }
  }
}

template <class S>
void evaluateBlock(const Model& md, const Block& block, const std::vector<S>& local, Sink<S>& sink) {
  sink.where = block.kind == BlockKind::Boundary ? -1 : block.index;
  switch (block.kind) {
    case BlockKind::Point: pointConstraints(md, local, sink); break;
    case BlockKind::Surface: surfaceConstraints(md, block.index, local, sink); break;
    case BlockKind::Interval: intervalConstraints(md, local, sink); break;
    case BlockKind::Boundary: boundaryConstraints(md, local, sink); break;
    case BlockKind::Objective: objectiveConstraints(md, local, sink); break;
  }
}

void appendRange(std::vector<int>& v, int first, int count) {
  for (int i = 0; i < count; ++i) v.push_back(first + i);
}

// The Lagrangian Hessian's structure: each block's local pairs touched by a differenced variable,
// and the cost's (tau_j^2 T: tau-tau on the diagonal, tau-T), merged into one list without
// duplicates (lower triangle, row >= column).
void layOutHessian(Model& md) {
  std::map<std::pair<int, int>, int> slots;
  const auto slot = [&](int a, int b) {
    const std::pair<int, int> key{std::max(a, b), std::min(a, b)};
    const auto [it, inserted] = slots.emplace(key, static_cast<int>(md.hessian_rows.size()));
    if (inserted) {
      md.hessian_rows.push_back(key.first);
      md.hessian_columns.push_back(key.second);
    }
    return it->second;
  };
  for (Block& b : md.blocks) {
    const int nv = static_cast<int>(b.variables.size());
    std::vector<bool> in(nv, false);
    for (int i : b.differenced) in[i] = true;
    for (int i = 0; i < nv; ++i)
      for (int j = 0; j <= i; ++j) b.hessian_slots.push_back(in[i] || in[j] ? slot(b.variables[i], b.variables[j]) : -1);
  }
  const int duration = md.shared();
  for (int p = 0; p < md.points; ++p)
    for (int j = 0; j < md.na; ++j) {
      const int tau = p * md.pointStride() + 3 * md.n + j;
      md.cost_tau_slots.push_back(slot(tau, tau));
      md.cost_tau_duration_slots.push_back(slot(tau, duration));
      if (md.work_weight > 0) md.cost_work_duration_slots.push_back(slot(md.work(p, j), duration));
    }
}

// The blocks and their variables; then each block evaluated once to learn its rows (their number
// and kinds never depend on the values).
void layOutBlocks(Model& md) {
  const int n = md.n, stride = md.pointStride(), shared = md.shared();
  const int node_n = (md.points - 1) * stride;
  for (int p = 0; p < md.points; ++p) {
    Block point{BlockKind::Point, p, {}};
    appendRange(point.variables, p * stride, stride);
    point.variables.push_back(shared + 3);
    appendRange(point.differenced, 0, 2 * n);  // q, qdot
    md.blocks.push_back(point);
    Block surface{BlockKind::Surface, p, {}};
    appendRange(surface.variables, p * stride, 3 * n);
    appendRange(surface.variables, shared, 3);
    appendRange(surface.variables, shared + 4, md.na * (md.m + 1));
    appendRange(surface.differenced, 0, 3 * n + 3);  // q, qdot, qddot (b'(s) thetaddot), T, theta+, theta-
    md.blocks.push_back(surface);
  }
  for (int k = 0; k < md.intervals; ++k) {
    Block interval{BlockKind::Interval, k, {}};
    for (int p = 2 * k; p <= 2 * k + 2; ++p) appendRange(interval.variables, p * stride, 3 * n);
    interval.variables.push_back(shared);
    interval.differenced.push_back(9 * n);  // T: h times the rates
    md.blocks.push_back(interval);
  }
  if (md.request.objective != GaitObjective::TorqueSquared)
    for (int p = 0; p < md.points; ++p) {
      Block objective{BlockKind::Objective, p, {}};
      appendRange(objective.variables, p * stride + 3 * n, md.na);  // tau
      if (md.request.objective == GaitObjective::CostOfTransport) {
        appendRange(objective.variables, p * stride + n + 1, md.na);  // the actuated joints' qdot
        appendRange(objective.variables, md.work(p, 0), md.na);
        appendRange(objective.differenced, md.na, md.na);  // tau qdot: qdot times tau
      } else {
        objective.variables.push_back(md.peak());  // linear rows: nothing differenced
      }
      md.blocks.push_back(objective);
    }
  Block boundary{BlockKind::Boundary, -1, {}};
  appendRange(boundary.variables, 0, 2 * n);
  appendRange(boundary.variables, node_n, 2 * n);
  appendRange(boundary.variables, shared, 4);
  appendRange(boundary.differenced, 0, static_cast<int>(boundary.variables.size()));
  md.blocks.push_back(boundary);
  for (Block& b : md.blocks) {
    Sink<double> sink;
    sink.rows = &md.rows;
    std::vector<double> local(b.variables.size());
    for (std::size_t i = 0; i < local.size(); ++i) local[i] = 0.1 * double(i + 1);  // any point with span != 0
    b.first_row = static_cast<int>(md.rows.size());
    evaluateBlock(md, b, local, sink);
    b.rows = static_cast<int>(md.rows.size()) - b.first_row;
    b.first_nonzero = md.nonzeros;
    md.nonzeros += b.rows * static_cast<int>(b.variables.size());
  }
  layOutHessian(md);
}

std::string rowKindName(const Row& row) {
  switch (row.kind) {
    case RowKind::Landing: return landingConstraintName(row.landing);
    case RowKind::Dynamics: return "the dynamics";
    case RowKind::NormalForce: return "the normal force";
    case RowKind::FrictionForward: return "the friction cone (forward)";
    case RowKind::FrictionBackward: return "the friction cone (backward)";
    case RowKind::TorsoLean: return "the torso lean";
    case RowKind::JointAboveGround: return "above the ground";
    case RowKind::MomentumMargin: return "the phase rate margin (sigma)";
    case RowKind::Output: return "the output";
    case RowKind::OutputRate: return "the output rate";
    case RowKind::OutputAcceleration: return "the output acceleration";
    case RowKind::PhaseRate: return "the phase rate";
    case RowKind::SwingClearance: return "the swing clearance";
    case RowKind::MidpointDefect: return "the Hermite midpoint defect";
    case RowKind::SimpsonDefect: return "the Simpson defect";
    case RowKind::ThetaPlus: return "theta+ = c q at node 0";
    case RowKind::ThetaMinus: return "theta- = c q at node N";
    case RowKind::PhaseSpan: return "the phase span";
    case RowKind::PeriodicConfiguration: return "the periodic configuration";
    case RowKind::PeriodicVelocity: return "the periodic velocity";
    case RowKind::SigmaPlus: return "sigma+ at node 0";
    case RowKind::MultiplierBound: return "the multiplier bound";
    case RowKind::Speed: return "the speed";
    case RowKind::PositiveWork: return "the positive work's slack";
    case RowKind::PeakTorque: return "the least peak torque";
    case RowKind::RobustImpulse: return "the robust impulse cone";
    case RowKind::RobustLift: return "the robust old stance contact lifting";
  }
  return "an unnamed constraint";  // every kind is named above
}

}  // namespace

CollocationTranscription::CollocationTranscription(const RobotDescription& robot, const GaitDesignRequest& request,
                                                   double phase_direction)
    : model_(std::make_unique<Model>()) {
  checkDesignableRobot(robot, request.degree);
  checkDesignRequest(request);
  if (request.grid_intervals < 2)
    throw GaitDesignError("gait design: grid_intervals " + std::to_string(request.grid_intervals) +
                          " is not valid for collocation; valid: >= 2");
  Model& md = *model_;
  md.robot = robot;
  md.request = request;
  md.chain = buildChainModel(robot, robot.reference_stance);
  md.md = massDistribution(md.chain, md.chain.mass_nominal_kg);
  if (request.robust_alpha > 0) {
    RobotDescription clamped = robot;
    clamped.mass_policy = MassPolicy::Clamp;
    for (Stance stance : {robot.reference_stance, otherStance(robot.reference_stance)}) {
      const BipedDynamics dynamics(clamped, stance, {request.robust_alpha, 0.0});
      for (int k = 0; k < request.robust_instants; ++k) {
        Model::MassSet set;
        set.t_s = 2.0 * M_PI * k / request.robust_instants;
        set.stance = stance;
        // Tree order of that stance: the reference tree's places.
        const VectorN kg = dynamics.actualMasses(set.t_s).kg;
        set.md = massDistribution(md.chain, kg);
        set.total_mass_kg = kg.sum();
        md.mass_sets.push_back(std::move(set));
      }
    }
  }
  const std::vector<double> c = hipLinePhase(robot);
  md.phase = Eigen::Map<const RowN>(c.data(), static_cast<Eigen::Index>(c.size()));
  md.direction = phase_direction >= 0 ? 1.0 : -1.0;
  md.n = md.chain.n;
  md.na = md.n - 1;
  md.m = request.degree;
  md.intervals = request.grid_intervals;
  md.points = 2 * md.intervals + 1;
  md.torso = hipTreeIndex(md.chain);
  md.total_mass_kg = md.chain.mass_nominal_kg.sum();
  md.gravity = robot.gravity_mps2;
  md.weight = md.total_mass_kg * md.gravity;
  md.ell = standingHipHeight(robot, md.chain);
  md.velocity_scale = std::sqrt(md.gravity * md.ell);
  md.momentum_scale = md.total_mass_kg * md.ell * md.ell;
  // A twentieth of the weight's moment over the hip height as the torque that costs one unit,
  // so that the cost is of order one to ten at a walking gait, like the scaled constraints.
  md.torque_unit = 0.05 * md.weight * md.ell;
  md.cost_scale = md.torque_unit * md.torque_unit * std::sqrt(md.ell / md.gravity) / md.ell;
  md.power_scale = md.weight * md.velocity_scale;
  // The other objectives weighed to order one to ten like the |tau|^2 cost (a cost of transport of
  // 0.1-1 times 10), which stays at a thousandth of its weight.
  if (request.objective != GaitObjective::TorqueSquared) md.squared_weight = 1e-3;
  if (request.objective == GaitObjective::CostOfTransport) md.work_weight = 10.0;
  if (request.objective == GaitObjective::PeakTorque) md.peak_weight = 1.0;
  for (int d = 0; d < 3; ++d)
    for (int k = 0; k <= md.m - d; ++k)
      md.binomial[d].push_back(std::tgamma(md.m - d + 1.0) / (std::tgamma(k + 1.0) * std::tgamma(md.m - d - k + 1.0)));
  layOutBlocks(md);
  md.typical.resize(md.variables());
  variableScales(md.typical.data());
  for (double& t : md.typical) t = 1.0 / t;
}

CollocationTranscription::~CollocationTranscription() = default;

int CollocationTranscription::dof() const { return model_->n; }
int CollocationTranscription::intervals() const { return model_->intervals; }
int CollocationTranscription::degree() const { return model_->m; }
const RowN& CollocationTranscription::phase() const { return model_->phase; }
double CollocationTranscription::phaseDirection() const { return model_->direction; }
int CollocationTranscription::variables() const { return model_->variables(); }
int CollocationTranscription::qVariable(int point) const { return point * model_->pointStride(); }
int CollocationTranscription::tauVariable(int point) const { return point * model_->pointStride() + 3 * model_->n; }
int CollocationTranscription::durationVariable() const { return model_->shared(); }
int CollocationTranscription::thetaPlusVariable() const { return model_->shared() + 1; }
int CollocationTranscription::thetaMinusVariable() const { return model_->shared() + 2; }
int CollocationTranscription::sigmaPlusVariable() const { return model_->shared() + 3; }
int CollocationTranscription::alphaVariable(int actuated_joint, int k) const { return model_->alpha(actuated_joint, k); }
int CollocationTranscription::constraints() const { return static_cast<int>(model_->rows.size()); }
int CollocationTranscription::jacobianNonzeros() const { return model_->nonzeros; }

void CollocationTranscription::variableBounds(double* lower, double* upper) const {
  const Model& md = *model_;
  std::fill(lower, lower + md.variables(), -kInfinity);
  std::fill(upper, upper + md.variables(), kInfinity);
  for (int p = 0; p < md.points; ++p) {
    const int q = qVariable(p);
    for (int j = 0; j < md.n; ++j) {
      const JointRange range = designJointRange(md.robot.joints[j], md.request);
      lower[q + j] = j > 0 && std::isfinite(range.lower) ? range.lower : -2.0 * M_PI;
      upper[q + j] = j > 0 && std::isfinite(range.upper) ? range.upper : 2.0 * M_PI;
      lower[q + md.n + j] = -md.request.max_joint_speed_radps;  // the contact too: a flipping toe is no walk
      upper[q + md.n + j] = md.request.max_joint_speed_radps;
    }
    for (int j = 1; j < md.n; ++j) {
      const double limit = jointTorqueLimit(md.robot.joints[j], md.request);
      if (std::isfinite(limit)) {
        lower[tauVariable(p) + j - 1] = -limit;
        upper[tauVariable(p) + j - 1] = limit;
      }
    }
  }
  for (int i = md.objectiveBase(); i < md.variables(); ++i) lower[i] = 0.0;  // slacks and the peak
  lower[durationVariable()] = 0.05;
  upper[durationVariable()] = 10.0;
  for (int k = 0; k <= md.m; ++k)
    for (int r = 0; r < md.na; ++r) {
      lower[md.alpha(r, k)] = -2.0 * M_PI;
      upper[md.alpha(r, k)] = 2.0 * M_PI;
    }
}

void CollocationTranscription::variableScales(double* scale) const {
  const Model& md = *model_;
  const double rate = std::sqrt(md.gravity / md.ell), torque = md.weight * md.ell;
  std::fill(scale, scale + md.variables(), 1.0);
  for (int p = 0; p < md.points; ++p) {
    const int q = qVariable(p);
    for (int j = 0; j < md.n; ++j) {
      scale[q + md.n + j] = 1.0 / rate;
      scale[q + 2 * md.n + j] = 1.0 / (rate * rate);
    }
    for (int j = 1; j < md.n; ++j) scale[tauVariable(p) + j - 1] = 1.0 / torque;
  }
  scale[durationVariable()] = rate;
  scale[sigmaPlusVariable()] = 1.0 / md.momentum_scale;
  const double objective_scale =
      md.request.objective == GaitObjective::CostOfTransport ? 1.0 / md.power_scale : 1.0 / torque;
  for (int i = md.objectiveBase(); i < md.variables(); ++i) scale[i] = objective_scale;
}

void CollocationTranscription::constraintBounds(double* lower, double* upper) const {
  for (std::size_t i = 0; i < model_->rows.size(); ++i) {
    lower[i] = model_->rows[i].equality ? 0.0 : -kInfinity;
    upper[i] = 0.0;
  }
}

double CollocationTranscription::costPerMetre(const double* x) const {
  const Model& md = *model_;
  const double h = x[durationVariable()] / md.intervals;
  double sum = 0.0;
  for (int p = 0; p < md.points; ++p) {
    double tau_sq = 0.0;
    for (int j = 0; j < md.na; ++j) tau_sq += x[tauVariable(p) + j] * x[tauVariable(p) + j];
    sum += simpsonWeight(md, p) * tau_sq;
  }
  return sum * h / md.request.step_length_m;
}

double CollocationTranscription::costOfTransport(const double* x) const {
  const Model& md = *model_;
  double work = 0.0;
  for (int p = 0; p < md.points; ++p)
    for (int j = 0; j < md.na; ++j)
      work += simpsonWeight(md, p) * std::max(0.0, x[tauVariable(p) + j] * x[qVariable(p) + md.n + j + 1]);
  return work * x[durationVariable()] / (md.intervals * md.weight * md.request.step_length_m);
}

namespace {

// The objective's work term without T: sum_p w_p sum_j work_jp / (N m g L), over the slacks.
double slackWorkPerDuration(const Model& md, const double* x) {
  double sum = 0.0;
  for (int p = 0; p < md.points; ++p)
    for (int j = 0; j < md.na; ++j) sum += simpsonWeight(md, p) * x[md.work(p, j)];
  return sum / (md.intervals * md.weight * md.request.step_length_m);
}

}  // namespace

double CollocationTranscription::objective(const double* x) const {
  const Model& md = *model_;
  double value = md.squared_weight * costPerMetre(x) / md.cost_scale;
  if (md.work_weight > 0) value += md.work_weight * x[durationVariable()] * slackWorkPerDuration(md, x);
  if (md.peak_weight > 0) value += md.peak_weight * x[md.peak()] / md.torque_unit;
  return value;
}

void CollocationTranscription::objectiveGradient(const double* x, double* gradient) const {
  const Model& md = *model_;
  std::fill(gradient, gradient + md.variables(), 0.0);
  const double duration = x[durationVariable()];
  const double scale = md.squared_weight * duration / (md.intervals * md.request.step_length_m * md.cost_scale);
  for (int p = 0; p < md.points; ++p)
    for (int j = 0; j < md.na; ++j) gradient[tauVariable(p) + j] = 2.0 * simpsonWeight(md, p) * x[tauVariable(p) + j] * scale;
  // Both integrals are linear in T.
  gradient[durationVariable()] = md.squared_weight * costPerMetre(x) / md.cost_scale / duration;
  if (md.work_weight > 0) {
    gradient[durationVariable()] += md.work_weight * slackWorkPerDuration(md, x);
    const double k = md.work_weight * duration / (md.intervals * md.weight * md.request.step_length_m);
    for (int p = 0; p < md.points; ++p)
      for (int j = 0; j < md.na; ++j) gradient[md.work(p, j)] = simpsonWeight(md, p) * k;
  }
  if (md.peak_weight > 0) gradient[md.peak()] = md.peak_weight / md.torque_unit;
}

void CollocationTranscription::setObjectiveVariables(double* x) const {
  const Model& md = *model_;
  if (md.request.objective == GaitObjective::CostOfTransport)
    for (int p = 0; p < md.points; ++p)
      for (int j = 0; j < md.na; ++j)
        x[md.work(p, j)] = std::max(0.0, x[tauVariable(p) + j] * x[qVariable(p) + md.n + j + 1]);
  if (md.request.objective == GaitObjective::PeakTorque) {
    double peak = 0.0;
    for (int p = 0; p < md.points; ++p)
      for (int j = 0; j < md.na; ++j) peak = std::max(peak, std::abs(x[tauVariable(p) + j]));
    x[md.peak()] = peak;
  }
}

void CollocationTranscription::evaluateConstraints(const double* x, double* g) const {
  const Model& md = *model_;
  for (const Block& b : md.blocks) {
    std::vector<double> local(b.variables.size());
    for (std::size_t i = 0; i < local.size(); ++i) local[i] = x[b.variables[i]];
    Sink<double> sink;
    evaluateBlock(md, b, local, sink);
    std::copy(sink.values.begin(), sink.values.end(), g + b.first_row);
  }
}

void CollocationTranscription::jacobianStructure(int* rows, int* columns) const {
  for (const Block& b : model_->blocks) {
    int at = b.first_nonzero;
    for (int r = 0; r < b.rows; ++r)
      for (int v : b.variables) {
        rows[at] = b.first_row + r;
        columns[at] = v;
        ++at;
      }
  }
}

namespace {

// One block's rows with their derivatives in the block's local variables, at `local`.
Sink<AD> differentiateBlock(const Model& md, const Block& b, const std::vector<double>& local) {
  const int nv = static_cast<int>(local.size());
  std::vector<AD> ad(nv);
  for (int i = 0; i < nv; ++i) ad[i] = AD(local[i], nv, i);
  Sink<AD> sink;
  evaluateBlock(md, b, ad, sink);
  return sink;
}

}  // namespace

void CollocationTranscription::jacobianValues(const double* x, double* values) const {
  const Model& md = *model_;
  std::vector<double> local;
  for (const Block& b : md.blocks) {
    const int nv = static_cast<int>(b.variables.size());
    local.resize(nv);
    for (int i = 0; i < nv; ++i) local[i] = x[b.variables[i]];
    const Sink<AD> sink = differentiateBlock(md, b, local);
    int at = b.first_nonzero;
    for (const AD& value : sink.values) {
      const DesignGradient<kMaxLocal>& d = value.derivatives();
      for (int i = 0; i < nv; ++i) values[at++] = d.size() ? d[i] : 0.0;
    }
  }
}

int CollocationTranscription::hessianNonzeros() const { return static_cast<int>(model_->hessian_rows.size()); }

void CollocationTranscription::hessianStructure(int* rows, int* columns) const {
  std::copy(model_->hessian_rows.begin(), model_->hessian_rows.end(), rows);
  std::copy(model_->hessian_columns.begin(), model_->hessian_columns.end(), columns);
}

namespace {

// The gradient of sum_r lambda_r g_r over one block's rows, in its local variables.
void weightedBlockGradient(const Model& md, const Block& b, const std::vector<double>& local, const double* lambda,
                           std::vector<double>& gradient) {
  const int nv = static_cast<int>(local.size());
  const Sink<AD> sink = differentiateBlock(md, b, local);
  gradient.assign(nv, 0.0);
  for (std::size_t r = 0; r < sink.values.size(); ++r) {
    const DesignGradient<kMaxLocal>& d = sink.values[r].derivatives();
    if (lambda[r] == 0.0 || d.size() == 0) continue;
    for (int i = 0; i < nv; ++i) gradient[i] += lambda[r] * d[i];
  }
}

}  // namespace

void CollocationTranscription::hessianValues(const double* x, double cost_factor, const double* lambda,
                                             double* values) const {
  const Model& md = *model_;
  std::fill(values, values + md.hessian_rows.size(), 0.0);
  std::vector<double> local, plus, minus;
  std::vector<std::vector<double>> column;
  for (const Block& b : md.blocks) {
    const int nv = static_cast<int>(b.variables.size());
    local.resize(nv);
    for (int i = 0; i < nv; ++i) local[i] = x[b.variables[i]];
    // Central differences of the exact (automatic) gradient: second order in the step, a step of
    // 1e-5 of the variable's size.
    column.assign(nv, {});
    for (int j : b.differenced) {
      const double step = 1e-5 * (std::abs(local[j]) + md.typical[b.variables[j]]);
      const double saved = local[j];
      local[j] = saved + step;
      weightedBlockGradient(md, b, local, lambda + b.first_row, plus);
      local[j] = saved - step;
      weightedBlockGradient(md, b, local, lambda + b.first_row, minus);
      local[j] = saved;
      column[j].resize(nv);
      for (int i = 0; i < nv; ++i) column[j][i] = (plus[i] - minus[i]) / (2.0 * step);
    }
    int at = 0;
    for (int i = 0; i < nv; ++i)
      for (int j = 0; j <= i; ++j, ++at) {
        const int slot = b.hessian_slots[at];
        if (slot < 0) continue;
        const bool has_i = !column[i].empty(), has_j = !column[j].empty();
        values[slot] += has_i && has_j ? 0.5 * (column[j][i] + column[i][j]) : has_j ? column[j][i] : column[i][j];
      }
  }
  // The cost: K T sum_p w_p |tau_p|^2 with K = squared_weight / (N L cost_scale), and
  // K' T sum_p w_p sum_j work_jp with K' = work_weight / (N m g L) (the peak is linear).
  const double k = md.squared_weight / (md.intervals * md.request.step_length_m * md.cost_scale);
  const double k_work = md.work_weight / (md.intervals * md.weight * md.request.step_length_m);
  const double duration = x[durationVariable()];
  for (int p = 0, at = 0; p < md.points; ++p)
    for (int j = 0; j < md.na; ++j, ++at) {
      const double w = simpsonWeight(md, p);
      values[md.cost_tau_slots[at]] += cost_factor * 2.0 * k * w * duration;
      values[md.cost_tau_duration_slots[at]] += cost_factor * 2.0 * k * w * x[tauVariable(p) + j];
      if (md.work_weight > 0) values[md.cost_work_duration_slots[at]] += cost_factor * k_work * w;
    }
}

std::string CollocationTranscription::constraintName(int row) const {
  const Model& md = *model_;
  const Row& r = md.rows.at(row);
  const bool defect = r.kind == RowKind::MidpointDefect || r.kind == RowKind::SimpsonDefect;
  std::string name = rowKindName(r);
  if (defect) name += r.joint == 0 ? " of theta" : " of thetadot";
  else if (r.joint >= 0) name += " of " + md.robot.joints[r.joint].name;
  if (r.where >= 0) name += (defect ? " on interval " : " at point ") + std::to_string(r.where);
  if (r.mass_set >= 0) {
    const Model::MassSet& set = md.mass_sets[static_cast<std::size_t>(r.mass_set)];
    char text[96];
    std::snprintf(text, sizeof text, " with the masses of t = %.3g s, %s stance", set.t_s, toString(set.stance).c_str());
    name += text;
  }
  return name;
}

double CollocationTranscription::maxViolation(const double* x, std::string* worst) const {
  const Model& md = *model_;
  std::vector<double> g(md.rows.size()), g_lower(g.size()), g_upper(g.size());
  evaluateConstraints(x, g.data());
  constraintBounds(g_lower.data(), g_upper.data());
  double largest = 0.0;
  for (std::size_t i = 0; i < g.size(); ++i) {
    const double excess = std::max(g[i] - g_upper[i], g_lower[i] - g[i]);
    if (excess > largest || std::isnan(g[i])) {
      largest = std::isnan(g[i]) ? std::numeric_limits<double>::infinity() : excess;
      if (worst) *worst = constraintName(static_cast<int>(i));
    }
  }
  std::vector<double> x_lower(md.variables()), x_upper(md.variables());
  variableBounds(x_lower.data(), x_upper.data());
  for (int i = 0; i < md.variables(); ++i) {
    // Scaled like the constraints: by the variable's typical size (a torque on its limit to IPOPT's
    // bound relaxation of 1e-8 is 1e-6 N m over it, a billionth of the weight times the hip height).
    const double excess = std::max(x[i] - x_upper[i], x_lower[i] - x[i]) / md.typical[i];
    if (excess > largest) {
      largest = excess;
      if (worst) *worst = "the bound of variable " + std::to_string(i);
    }
  }
  return largest;
}

std::string CollocationTranscription::activeConstraints(const double* x, double band) const {
  const Model& md = *model_;
  std::vector<double> g(md.rows.size());
  evaluateConstraints(x, g.data());
  std::map<std::string, int> kinds;
  for (std::size_t i = 0; i < g.size(); ++i) {
    const Row& r = md.rows[i];
    // The slacks sit on their rows wherever a joint does positive work: not a limit.
    if (r.equality || g[i] <= -band || r.kind == RowKind::PositiveWork) continue;
    ++kinds[rowKindName(r) + (r.joint >= 0 ? " of " + md.robot.joints[r.joint].name : "")];
  }
  // The bounds that are limits of the robot or the request (the others only keep IPOPT in range).
  for (int p = 0; p < md.points; ++p)
    for (int j = 0; j < md.n; ++j) {
      const JointData& jd = md.robot.joints[j];
      const double q = x[qVariable(p) + j], qdot = x[qVariable(p) + md.n + j];
      const JointRange range = designJointRange(jd, md.request);
      if (j > 0 && ((std::isfinite(range.upper) && q > range.upper - band) ||
                    (std::isfinite(range.lower) && q < range.lower + band)))
        ++kinds["the joint limit of " + jd.name];
      if (std::abs(qdot) > md.request.max_joint_speed_radps * (1 - band)) ++kinds["the speed limit of " + jd.name];
      const double limit = j > 0 ? jointTorqueLimit(jd, md.request) : 0.0;
      if (j > 0 && std::isfinite(limit) && std::abs(x[tauVariable(p) + j - 1]) > limit * (1 - band))
        ++kinds["the torque limit of " + jd.name];
    }
  std::string text;
  for (const auto& [kind, count] : kinds)
    text += (text.empty() ? "" : "; ") + kind + (count > 1 ? " (" + std::to_string(count) + " points)" : "");
  return text.empty() ? "none" : text;
}

}  // namespace biped::gaits

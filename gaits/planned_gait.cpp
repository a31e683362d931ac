// The Cartesian walking plan, its closed-form inverse kinematics with exact derivatives, and the
// checks that turn unreachable requests into errors naming the parameter and the limit.

#include "gaits/planned_gait.hpp"

#include "biped/support/parameters.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace biped::gaits {

namespace {

constexpr double kPi = 3.14159265358979323846;

std::string fmt(double v) {
  std::ostringstream os;
  os.precision(4);
  os << v;
  return os.str();
}

// Knee flexion theta from d = 1 - cos(theta) >= 0. Written as 2 asin(sqrt(d/2)) rather than
// acos(1 - d) so that a knee near straight (d -> 0) keeps full precision.
Jet flexionFromDeficit(Jet deficit) {
  if (deficit.value > 1.999999) deficit.value = 1.999999;  // folded leg: checkPlan() rejects it
  return 2.0 * asin(sqrt(0.5 * deficit));
}

Jet wrapped(Jet a) { return {wrapAngle(a.value), a.rate, a.accel}; }

Point2 unitVector(double phi) { return {std::cos(phi), std::sin(phi)}; }

// Longest hip-to-ankle distance with the knee bent by `flexion`.
double legReach(double shank, double thigh, double flexion) {
  return std::sqrt(shank * shank + thigh * thigh + 2.0 * shank * thigh * std::cos(flexion));
}

}  // namespace

void requireNineLinkStructure(const RobotDescription& robot, const std::string& gait) {
  // The tree of docs/model.md, "Conventions": a chain from the stance toe tip, the swing thigh on
  // the hip (the torso's proximal end), every other joint at the distal end of its parent, points
  // on the axes.
  constexpr std::array<double, kPlannedDof> sign = {1, -1, -1, 1, 1, 1, 1, 1, 1};
  constexpr std::array<double, kPlannedDof> offset = {0, kPi, 0, 0, 0, -kPi, 0, 0, -kPi};
  const auto refuse = [&](const std::string& what) {
    throw ParameterError("gait '" + gait + "' plans for the toe-ball-ankle legs of the nine-link robot "
                         "(biped/robots/nine_link.toml, docs/gaits.md); robot '" + robot.name + "' (" + robot.source +
                         ") " + what);
  };
  if (robot.dof() != kPlannedDof)
    refuse("has " + std::to_string(robot.dof()) + " joints, not " + std::to_string(kPlannedDof));
  for (int j = 0; j < kPlannedDof; ++j) {
    const JointData& joint = robot.joints[j];
    const std::string which = "joint " + std::to_string(j) + " ('" + joint.name + "')";
    if (joint.parent != j - 1) refuse("has " + which + " on another parent than link " + std::to_string(j - 1));
    if (joint.sign != sign[j] || std::abs(joint.offset_rad - offset[j]) > 1e-12)
      refuse("has another angle convention at " + which);
    const Point2 expected = j == 0 || j == 5 ? Point2::Zero() : Point2(robot.links[j - 1].length_m, 0.0);
    if ((joint.attach_m - expected).norm() > 1e-12) refuse("attaches " + which + " elsewhere");
    if (robot.links[j].com_m.y() != 0.0) refuse("has link '" + robot.links[j].name + "''s centre of mass off its axis");
  }
}

const JointLimits& planningJointLimits() {
  static const JointLimits limits = [] {
    JointLimits l;
    //         q0    q1   q2   q3    q4    q5    q6    q7   q8
    l.lower << 0.9, 1.0, 0.5, 0.0, -1.6, -1.6, -2.2, 0.5, 1.0;
    l.upper << 2.7, 2.8, 2.6, 2.2, 1.6, 1.6, 0.0, 2.6, 2.8;
    return l;
  }();
  return limits;
}

PlannedGait::PlannedGait(const RobotDescription& robot, const GaitSettings& settings, PivotLayout layout)
    : PlannedGait(buildChainModel(robot, Stance::Right), buildChainModel(robot, Stance::Left), settings, layout,
                  Unchecked{}) {
  checkReachable();
  checkPlan();
}

PlannedGait::PlannedGait(const ChainModel& right, const ChainModel& left, const GaitSettings& settings,
                         PivotLayout layout, Unchecked)
    : settings_(settings), layout_(layout), pivot_x_(layout(settings.steps, settings.step_length_m)),
      right_chain_(right), left_chain_(left) {
  const int n = settings.steps;
  const std::vector<double>& pivot_x = pivot_x_;
  if (static_cast<int>(pivot_x.size()) != n + 1) throw std::invalid_argument("PlannedGait: need steps + 1 pivots");
  const double step_time = settings.step_time_s;

  // The initial posture fixes where everything starts.
  const ChainModel& first = chain(settings.first_stance);
  const PlannedVector& q_init = settings.initial_posture;
  const Posture start = forwardKinematics(first, q_init);
  const Point2 swing_toe_init = start.swing_contact;
  if (std::abs(swing_toe_init.y()) > 1e-6)
    throw ParameterError("initial_posture puts the swing toe tip at y = " + fmt(swing_toe_init.y()) +
                         " m; both toe tips must start on the ground (|y| <= 1e-6 m)");
  if (q_init[3] < 0.0 || q_init[6] > 0.0)
    throw ParameterError("initial_posture hyperextends a knee (q3 must be >= 0 and q6 <= 0)");
  const VectorN phi_init = absoluteAngles(first, q_init);
  const Point2 hip_init = start.joint[4];

  // Walking foot postures: the stance foot as planned; the swing foot its mirror image (the same
  // physical shape read from the other end), so it lands ready to be the next stance foot.
  const double stance_toe_walk = settings.stance_toe_angle_rad;
  const double stance_foot_walk = settings.stance_toe_angle_rad + kPi - settings.stance_ball_angle_rad;
  const double swing_toe_walk = stance_toe_walk - kPi;
  const double swing_foot_walk = stance_foot_walk - kPi;


  // Knots at the step boundaries (world frame).
  std::vector<double> swing_start_x(n), hip_x(n + 1), hip_y(n + 1), torso(n + 1), hip_vx(n + 1, 0.0);
  for (int k = 0; k < n; ++k) swing_start_x[k] = k == 0 ? swing_toe_init.x() : pivot_x[k - 1];
  const double hip_offset_x = hip_init.x() - 0.5 * (pivot_x[0] + swing_toe_init.x());
  for (int k = 0; k <= n; ++k) {
    const double other_toe = k < n ? swing_start_x[k] : pivot_x[n - 1];
    const double this_toe = k < n ? pivot_x[k] : pivot_x[n];
    hip_x[k] = k == 0 ? hip_init.x() : 0.5 * (this_toe + other_toe) + hip_offset_x;
    hip_y[k] = k == 0 ? hip_init.y() : settings.hip_height_m;
    torso[k] = k == 0 ? phi_init[4] : 0.5 * kPi - settings.torso_pitch_rad;
  }
  // Catmull-Rom velocities: the hip keeps moving through the step boundaries; rest at both ends.
  for (int k = 1; k < n; ++k) hip_vx[k] = (hip_x[k + 1] - hip_x[k - 1]) / (2.0 * step_time);

  steps_.resize(n);
  Stance stance = settings.first_stance;
  for (int k = 0; k < n; ++k, stance = otherStance(stance)) {
    StepPlan& p = steps_[k];
    p.stance = stance;
    p.duration_s = step_time;
    p.pivot_x = pivot_x[k];
    // Step 0 leaves the initial posture with five vanishing derivatives (see the file comment).
    const std::vector<double> rest(k == 0 ? 5 : 2, 0.0);
    auto restToRest = [&](double displacement) {
      return PolynomialSegment::hermite(rest, {displacement, 0.0, 0.0});
    };
    const int bump_power = k == 0 ? 6 : 3;

    std::vector<double> hip_start = rest;
    if (k > 0) hip_start[0] = hip_vx[k] * step_time;  // d/dtau = T d/dt
    p.hip_x = {hip_x[k], PolynomialSegment::hermite(hip_start, {hip_x[k + 1] - hip_x[k], hip_vx[k + 1] * step_time, 0.0})};
    // The first step only lowers the hip: a bob there would stretch the straight start legs.
    p.hip_y = {hip_y[k], restToRest(hip_y[k + 1] - hip_y[k]) +
                             (k > 0 ? PolynomialSegment::bump(settings.hip_bob_m, 3) : PolynomialSegment())};
    p.torso = {torso[k], restToRest(torso[k + 1] - torso[k])};

    const double st_toe0 = k == 0 ? phi_init[0] : stance_toe_walk;
    const double st_foot0 = k == 0 ? phi_init[1] : stance_foot_walk;
    const double sw_foot0 = k == 0 ? phi_init[7] : swing_foot_walk;
    const double sw_toe0 = k == 0 ? phi_init[8] : swing_toe_walk;
    p.stance_toe = {st_toe0, restToRest(wrapAngle(stance_toe_walk - st_toe0))};
    p.stance_foot = {st_foot0, restToRest(wrapAngle(stance_foot_walk - st_foot0))};
    p.swing_foot = {sw_foot0, restToRest(wrapAngle(swing_foot_walk - sw_foot0))};
    p.swing_toe = {sw_toe0, restToRest(wrapAngle(swing_toe_walk - sw_toe0))};

    const double toe_y0 = k == 0 ? swing_toe_init.y() : 0.0;
    p.toe_x = {swing_start_x[k], restToRest(pivot_x[k + 1] - swing_start_x[k])};
    // Lands at y = 0 moving down at landing_speed (d/dtau = T d/dt), acceleration zero.
    p.toe_y = {toe_y0, PolynomialSegment::hermite(rest, {-toe_y0, -settings.landing_speed_mps * step_time, 0.0}) +
                           PolynomialSegment::bump(settings.swing_clearance_m, bump_power)};

    // Leg vectors at the step's start.
    const ChainModel& c = chain(stance);
    const Point2 pivot(pivot_x[k], 0.0);
    const Point2 hip0(hip_x[k], hip_y[k]);
    const Point2 stance_ankle0 = pivot + c.length_m[0] * unitVector(st_toe0) + c.length_m[1] * unitVector(st_foot0);
    const Point2 swing_ankle0 = Point2(swing_start_x[k], toe_y0) - c.length_m[8] * unitVector(sw_toe0) -
                                c.length_m[7] * unitVector(sw_foot0);
    p.stance_leg_start = hip0 - stance_ankle0;
    p.swing_leg_start = swing_ankle0 - hip0;
    if (k == 0) {
      // Exact, not from |leg|: the start knees may be exactly straight (the paper's posture).
      p.stance_deficit_start = 1.0 - std::cos(q_init[3]);
      p.swing_deficit_start = 1.0 - std::cos(q_init[6]);
    } else {
      const double l3 = c.length_m[2], l4 = c.length_m[3], l6 = c.length_m[5], l7 = c.length_m[6];
      p.stance_deficit_start = ((l3 + l4) * (l3 + l4) - p.stance_leg_start.squaredNorm()) / (2.0 * l3 * l4);
      p.swing_deficit_start = ((l6 + l7) * (l6 + l7) - p.swing_leg_start.squaredNorm()) / (2.0 * l6 * l7);
    }
  }
}

void PlannedGait::checkReachable() const {
  const GaitSettings& s = settings_;
  const std::vector<double>& pivot_x = pivot_x_;
  const double stance_foot_walk = s.stance_toe_angle_rad + kPi - s.stance_ball_angle_rad;
  // Both physical legs must reach; with a symmetric robot the two chains give the same numbers.
  double hip_height_max = 1e300, step_length_max = 1e300;
  for (const ChainModel* c : {&right_chain_, &left_chain_}) {
    const Point2 ankle = c->length_m[0] * unitVector(s.stance_toe_angle_rad) + c->length_m[1] * unitVector(stance_foot_walk);
    const double reach = legReach(c->length_m[2], c->length_m[3], s.min_knee_flexion_rad);
    // Mid stance: the hip at most straight above the ankle, plus the bob.
    hip_height_max = std::min(hip_height_max, ankle.y() + reach - s.hip_bob_m);
    // Touchdown: the hip midway between the toe tips, half a step from each ankle (plus the
    // initial posture's small hip offset, which the plan keeps).
    const Posture p0 = forwardKinematics(chain(s.first_stance), s.initial_posture);
    const double hip_offset = std::abs(p0.joint[4].x() - 0.5 * p0.swing_contact.x() - ankle.x());
    const double height = s.hip_height_m - ankle.y();
    if (height < reach) step_length_max = std::min(step_length_max, 2.0 * (std::sqrt(reach * reach - height * height) - hip_offset));
  }
  // The bounds above are necessary, not sufficient (between touchdowns the swing foot reaches
  // ahead of the hip): report the largest value the whole plan accepts, found by bisection.
  auto refined = [&](double GaitSettings::*field, double low, double bound) {
    const double limit = overStretchLimit(field, low, bound);
    return std::isnan(limit) ? bound : limit;
  };
  if (s.hip_height_m > hip_height_max)
    throw ParameterError("hip_height = " + fmt(s.hip_height_m) + " m is higher than the legs reach: at most " +
                         fmt(refined(&GaitSettings::hip_height_m, 0.3, hip_height_max)) +
                         " m (knees bent by min_knee_flexion = " + fmt(s.min_knee_flexion_rad) +
                         " rad, hip_bob = " + fmt(s.hip_bob_m) + " m, step_length = " + fmt(s.step_length_m) + " m)");
  double spacing = 0.0;
  for (std::size_t k = 1; k < pivot_x.size(); ++k) spacing = std::max(spacing, std::abs(pivot_x[k] - pivot_x[k - 1]));
  if (spacing > step_length_max)
    throw ParameterError("step_length = " + fmt(s.step_length_m) + " m is longer than the legs allow at hip_height = " +
                         fmt(s.hip_height_m) + " m: at most " +
                         fmt(refined(&GaitSettings::step_length_m, 0.0, step_length_max)) +
                         " m (every leg within reach over the whole step, knees bent by at least min_knee_flexion = " +
                         fmt(s.min_knee_flexion_rad) + " rad at touchdown)");
}

std::string PlannedGait::findOverStretch() const {
  // The deficits are computed with full relative precision, so a negative value is a real
  // over-stretch even when it is tiny (the first instants of step 0).
  constexpr int kSamples = 400;
  for (int k = 0; k < stepCount(); ++k)
    for (int i = 0; i <= kSamples; ++i) {
      const double tau = static_cast<double>(i) / kSamples;
      const Evaluation e = evaluate(steps_[k], tau);
      if (e.stance_deficit.value < 0.0 || e.swing_deficit.value < 0.0)
        return std::string(e.stance_deficit.value < 0.0 ? "stance" : "swing") + " leg in step " + std::to_string(k) +
               " at phase " + fmt(tau);
    }
  return "";
}

double PlannedGait::overStretchLimit(double GaitSettings::*field, double feasible, double infeasible) const {
  GaitSettings check = settings_;
  check.*field = feasible;
  if (!PlannedGait(right_chain_, left_chain_, check, layout_, Unchecked{}).findOverStretch().empty())
    return std::numeric_limits<double>::quiet_NaN();  // nothing in the range works
  for (int i = 0; i < 30; ++i) {
    GaitSettings trial = settings_;
    trial.*field = 0.5 * (feasible + infeasible);
    const PlannedGait plan(right_chain_, left_chain_, trial, layout_, Unchecked{});
    (plan.findOverStretch().empty() ? feasible : infeasible) = trial.*field;
  }
  return feasible;
}

void PlannedGait::checkPlan() const {
  const std::string stretched = findOverStretch();
  if (!stretched.empty()) {
    // Say how far each of the two culprits may go, the other held fixed. Between touchdowns the
    // swing foot reaches ahead of the hip, so these limits are below the touchdown ones.
    const double length_limit = overStretchLimit(&GaitSettings::step_length_m, 0.0, settings_.step_length_m);
    const double height_limit = overStretchLimit(&GaitSettings::hip_height_m, 0.3, settings_.hip_height_m);
    auto text = [](double limit) { return std::isnan(limit) ? std::string("(none found)") : fmt(limit); };
    throw ParameterError("the plan over-stretches the " + stretched + ": at hip_height = " + fmt(settings_.hip_height_m) +
                         " m, step_length is at most " + text(length_limit) + " m; at step_length = " +
                         fmt(settings_.step_length_m) + " m, hip_height is at most " + text(height_limit) + " m");
  }
  constexpr int kSamples = 400;
  const JointLimits& limits = planningJointLimits();
  const std::string advice = " (hip_height = " + fmt(settings_.hip_height_m) + " m, step_length = " +
                             fmt(settings_.step_length_m) + " m, swing_clearance = " + fmt(settings_.swing_clearance_m) + " m)";
  for (int k = 0; k < stepCount(); ++k) {
    for (int i = 0; i <= kSamples; ++i) {
      const double tau = static_cast<double>(i) / kSamples;
      const Evaluation e = evaluate(steps_[k], tau);
      const std::string where = "step " + std::to_string(k) + " at phase " + fmt(tau);
      if (e.stance_deficit.value > 1.999 || e.swing_deficit.value > 1.999)
        throw ParameterError("the plan folds a leg completely in " + where + ": raise hip_height or lower swing_clearance" + advice);
      for (int j = 0; j < kPlannedDof; ++j)
        if (e.q[j].value < limits.lower[j] - 1e-12 || e.q[j].value > limits.upper[j] + 1e-12)
          throw ParameterError("the plan takes q" + std::to_string(j) + " to " + fmt(e.q[j].value) + " rad in " + where +
                               ", outside the planning limits [" + fmt(limits.lower[j]) + ", " + fmt(limits.upper[j]) +
                               "] rad" + advice);
    }
  }
}

PlannedGait::Evaluation PlannedGait::evaluate(const StepPlan& p, double tau, double after_end_s) const {
  const double T = p.duration_s;
  // Past the planned end the posture is held (every displacement frozen at its final value) and
  // only the swing toe tip keeps descending at landing_speed.
  const bool hold = after_end_s > 0.0;
  auto displacement = [&](const Coordinate& c) {
    const Jet d = c.displacement.evaluate(tau, T);
    return hold ? Jet::constant(d.value) : d;
  };
  const ChainModel& c = chain(p.stance);
  const double l1 = c.length_m[0], l2 = c.length_m[1], l3 = c.length_m[2], l4 = c.length_m[3];
  const double l6 = c.length_m[5], l7 = c.length_m[6], l8 = c.length_m[7], l9 = c.length_m[8];

  // Displacements since the step's start, then absolute values.
  const Jet2 d_hip{displacement(p.hip_x), displacement(p.hip_y)};
  const Jet d_toe = displacement(p.stance_toe);
  const Jet d_foot = displacement(p.stance_foot);
  const Jet d_swing_foot = displacement(p.swing_foot);
  const Jet d_swing_toe = displacement(p.swing_toe);
  const double v_land = settings_.landing_speed_mps;
  const Jet2 d_tip{displacement(p.toe_x), displacement(p.toe_y) + Jet{-v_land * after_end_s, hold ? -v_land : 0.0, 0.0}};

  const Jet phi1 = d_toe + p.stance_toe.start;
  const Jet phi2 = d_foot + p.stance_foot.start;
  const Jet phi5 = displacement(p.torso) + p.torso.start;
  const Jet phi8 = d_swing_foot + p.swing_foot.start;
  const Jet phi9 = d_swing_toe + p.swing_toe.start;

  // Ankles move only through the foot rotations (stance) or with the toe tip (swing).
  const Jet2 d_stance_ankle = l1 * unitChange(p.stance_toe.start, d_toe) + l2 * unitChange(p.stance_foot.start, d_foot);
  const Jet2 d_swing_ankle =
      d_tip - l9 * unitChange(p.swing_toe.start, d_swing_toe) - l8 * unitChange(p.swing_foot.start, d_swing_foot);

  // Leg vectors and the deficits 1 - cos(knee flexion) from the law of cosines,
  // |leg|^2 = l_a^2 + l_b^2 + 2 l_a l_b cos(theta), expanded about the step's start.
  const Jet2 v0{Jet::constant(p.stance_leg_start.x()), Jet::constant(p.stance_leg_start.y())};
  const Jet2 w0{Jet::constant(p.swing_leg_start.x()), Jet::constant(p.swing_leg_start.y())};
  const Jet2 dv = d_hip - d_stance_ankle;
  const Jet2 dw = d_swing_ankle - d_hip;
  Evaluation e;
  e.stance_deficit = p.stance_deficit_start - (1.0 / (2.0 * l3 * l4)) * (2.0 * dot(v0, dv) + dot(dv, dv));
  e.swing_deficit = p.swing_deficit_start - (1.0 / (2.0 * l6 * l7)) * (2.0 * dot(w0, dw) + dot(dw, dw));
  const Jet2 v = v0 + dv;  // stance ankle -> hip
  const Jet2 w = w0 + dw;  // hip -> swing ankle

  // Stance leg: the knee is forward, so the shank is turned clockwise from the ankle-hip line by
  // the triangle's ankle angle and the thigh counter-clockwise from the shank by the flexion.
  const Jet knee = flexionFromDeficit(e.stance_deficit);
  const Jet ankle_angle = atan2(l4 * sin(knee), (1.0 - e.stance_deficit) * l4 + l3);
  const Jet phi3 = atan2(v.y, v.x) - ankle_angle;
  const Jet phi4 = phi3 + knee;
  // Swing leg, read from the hip: the thigh is turned counter-clockwise from the hip-ankle line,
  // the shank clockwise from the thigh by the flexion.
  const Jet swing_knee = flexionFromDeficit(e.swing_deficit);
  const Jet hip_angle = atan2(l7 * sin(swing_knee), (1.0 - e.swing_deficit) * l7 + l6);
  const Jet phi6 = atan2(w.y, w.x) + hip_angle;
  const Jet phi7 = phi6 - swing_knee;

  // Relative angles (docs/model.md, "Conventions"), inverting phi = A q + b.
  e.q[0] = wrapped(phi1);
  e.q[1] = wrapped(phi1 - phi2 + kPi);
  e.q[2] = wrapped(phi2 - phi3);
  e.q[3] = knee;
  e.q[4] = wrapped(phi5 - phi4);
  e.q[5] = wrapped(phi6 - phi5 + kPi);
  e.q[6] = -swing_knee;
  e.q[7] = wrapped(phi8 - phi7);
  e.q[8] = wrapped(phi9 - phi8 + kPi);

  e.hip = Jet2{d_hip.x + p.hip_x.start, d_hip.y + p.hip_y.start};
  e.stance_ankle = e.hip - v;
  e.swing_ankle = e.hip + w;
  e.swing_toe_tip = Jet2{d_tip.x + p.toe_x.start, d_tip.y + p.toe_y.start};
  e.torso = phi5;
  return e;
}

Point2 PlannedGait::pivot(int step) const {
  return {pivot_x_.at(step), 0.0};
}

GaitSample PlannedGait::sample(int step, double s) const {
  const StepPlan& p = steps_.at(step);
  const double tau = std::clamp(s / p.duration_s, 0.0, 1.0);
  const Evaluation e = evaluate(p, tau, std::max(0.0, s - p.duration_s));
  GaitSample out;
  out.q_d.resize(kPlannedDof);
  out.qdot_d.resize(kPlannedDof);
  out.qddot_d.resize(kPlannedDof);
  for (int j = 0; j < kPlannedDof; ++j) {
    out.q_d[j] = e.q[j].value;
    out.qdot_d[j] = e.q[j].rate;
    out.qddot_d[j] = e.q[j].accel;
  }
  out.stance = p.stance;
  out.step = step;
  out.phase = tau;
  return out;
}

CartesianSample PlannedGait::cartesian(int step, double s) const {
  const StepPlan& p = steps_.at(step);
  const double tau = std::clamp(s / p.duration_s, 0.0, 1.0);
  const Evaluation e = evaluate(p, tau, std::max(0.0, s - p.duration_s));
  auto value = [](const Jet2& j) { return Point2(j.x.value, j.y.value); };
  auto rate = [](const Jet2& j) { return Point2(j.x.rate, j.y.rate); };
  CartesianSample out;
  out.pivot = {p.pivot_x, 0.0};
  out.stance_ankle = value(e.stance_ankle);
  out.hip = value(e.hip);
  out.swing_ankle = value(e.swing_ankle);
  out.swing_toe_tip = value(e.swing_toe_tip);
  out.hip_velocity = rate(e.hip);
  out.swing_toe_tip_velocity = rate(e.swing_toe_tip);
  out.torso_angle = e.torso.value;
  return out;
}

}  // namespace biped::gaits

#include "experiments/engine/monitors.hpp"

#include "biped/support/number_text.hpp"
#include "gaits/gait.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace biped {

std::string atTime(double t) {
  std::ostringstream os;
  os.precision(6);
  os << " at t = " << t << " s";
  return os.str();
}

Verdict WallTimeMonitor::measured(const ClosedLoopSample& s) {
  if (deadline_ == std::chrono::steady_clock::time_point::max() || std::chrono::steady_clock::now() <= deadline_)
    return Verdict::proceed();
  std::ostringstream os;
  os << "the run took more than max_wall_time = " << limit_s_ << " s of wall-clock time" << atTime(s.t);
  return Verdict::stop(RunStatus::WallTimeLimit, os.str());
}

Verdict StopRequestMonitor::controlled(const ClosedLoopSample& s) {
  if (!request_.requested()) return Verdict::proceed();
  // The sample is completed and recorded first: the time series ends where the summary does.
  return Verdict::stopAfterThisSample(RunStatus::Interrupted,
                                      std::string("interrupted by ") + stopSignalName(request_.signal()) + atTime(s.t));
}

Verdict JointStateMonitor::measured(const ClosedLoopSample& s) {
  const ControlInput& in = s.input;
  if (!in.q.allFinite() || !in.qdot.allFinite()) return Verdict::stop(RunStatus::Error, "state is not finite" + atTime(s.t));
  int fastest = 0;
  if (in.qdot.cwiseAbs().maxCoeff(&fastest) <= max_speed_) return Verdict::proceed();
  std::ostringstream os;
  os << "joint " << fastest << " speed " << in.qdot[fastest] << " rad/s exceeds max_joint_speed " << max_speed_ << " rad/s"
     << atTime(s.t);
  return Verdict::stop(RunStatus::Error, os.str());
}

double SwingContactHeight::value(const IntervalState& s) {
  const ChainModel& chain = s.dynamics.chain();
  return pointPosition(chain, chain.swing_contact, s.q).y();
}

double LowestPointHeight::value(const IntervalState& s) {
  const Posture p = s.dynamics.posture(s.q, PostureParts::JointsAndContact);
  double lowest = p.swing_contact.y();
  for (int j = 1; j < p.n; ++j) lowest = std::min(lowest, p.joint[j].y());
  return lowest + tolerance_m_;
}

double ContactForceMargin::value(const IntervalState& s) {
  s.dynamics.actualInstant(s.t, instant_);
  s.dynamics.actualAcceleration(instant_, s.q, s.qdot, s.tau, qdd_);
  const Point2 f = s.dynamics.contactForce(instant_.masses, s.q, s.qdot, qdd_, contact_scratch_);
  return std::min(f.y() - ground_.min_normal_force_N, ground_.friction_coefficient * f.y() - std::abs(f.x()));
}

TouchdownMonitor::TouchdownMonitor(const gaits::Gait& gait, double touchdown_grace_s, std::string swing_point)
    : gait_(gait), grace_s_(touchdown_grace_s), swing_point_(std::move(swing_point)) {
  touchdowns_.reserve(static_cast<std::size_t>(gait.stepCount()));
}

Verdict TouchdownMonitor::referenced(const ClosedLoopSample& s) {
  // The guard: the swing contact at or below the ground past mid-step, moving down.
  const Point2& tip = s.posture.swing_contact;
  if (s.phase > 0.5 && tip.y() <= 0.0) {
    const Point2 tip_velocity = pointJacobian(*s.chain, s.chain->swing_contact, s.input.q) * s.input.qdot;
    if (tip_velocity.y() < 0.0) return Verdict::locate(height_);
  }
  // Late: past the planned end by touchdown_grace (a time-based gait), or touchdown_grace after
  // the phase reached the step's end (a state-following gait, whose steps have no planned time).
  const bool state_gait = gait_.stateDependent();
  if (state_gait && s.phase >= 1.0 && phase_end_time_ < 0.0) phase_end_time_ = s.t;
  const bool late = state_gait ? phase_end_time_ >= 0.0 && s.t - phase_end_time_ > grace_s_
                               : s.t - s.step_start > gait_.stepDuration(s.step) + grace_s_;
  if (!late) return Verdict::proceed();
  std::ostringstream os;
  os << "step " << s.step << " did not touch down within touchdown_grace " << grace_s_ << " s of "
     << (state_gait ? "its phase reaching the step's end" : "its planned end") << " (" << swing_point_ << " " << tip.y()
     << " m above ground)" << atTime(s.t);
  return Verdict::stop(RunStatus::NoTouchdown, os.str());
}

Verdict TouchdownMonitor::touchedDown(const TouchdownRecord& record, const ImpactResult&) {
  touchdowns_.push_back(record);  // the toe did land: the touchdown counts even if the impact stops the run
  phase_end_time_ = -1.0;
  return Verdict::proceed();
}

void TouchdownMonitor::report(SimulationResult& result) {
  result.steps_completed = static_cast<int>(touchdowns_.size());
  result.touchdowns = std::move(touchdowns_);
}

Verdict FallMonitor::referenced(const ClosedLoopSample& s) {
  // Every joint but the pivot, then the swing contact point.
  const int n = s.posture.n;
  for (int j = 1; j <= n; ++j) {
    const Point2& point = j < n ? s.posture.joint[j] : s.posture.swing_contact;
    if (point.y() < -tolerance_m_) return Verdict::locate(lowest_);
  }
  return Verdict::proceed();
}

Verdict FallMonitor::located(const ClosedLoopSample& s) {
  // The lowest point fell: at the located instant it is at -fall_tolerance (within 1e-10 m).
  const int n = s.posture.n;
  int lowest = n;
  for (int j = 1; j < n; ++j)
    if (s.posture.joint[j].y() < (lowest == n ? s.posture.swing_contact : s.posture.joint[lowest]).y()) lowest = j;
  fell_ = true;
  fall_time_ = s.t;
  fall_point_ = lowest == n ? swing_point_ : "joint " + std::to_string(lowest);
  // Kept: the last record is the instant of the fall.
  return Verdict::stopAfterThisSample(RunStatus::Fell, fall_point_ + " below the ground" + atTime(s.t));
}

void FallMonitor::report(SimulationResult& result) {
  result.fell = fell_;
  result.fall_time = fall_time_;
  result.fall_point = fall_point_;
}

namespace {

// rad: the smallest of q_j - lower_j and upper_j - q_j over the joints (infinite: no limits), and
// the joint it belongs to.
double rangeMargin(const RobotDescription& robot, const VectorN& q, int* joint = nullptr) {
  double margin = std::numeric_limits<double>::infinity();
  for (int j = 0; j < robot.dof(); ++j) {
    const double m = std::min(q[j] - robot.joints[j].lower_rad, robot.joints[j].upper_rad - q[j]);
    if (m < margin) {
      margin = m;
      if (joint) *joint = j;
    }
  }
  return margin;
}

}  // namespace

double JointRangeMargin::value(const IntervalState& s) { return rangeMargin(robot_, s.q) + tolerance_rad_; }

JointLimitMonitor::JointLimitMonitor(const RobotDescription& robot, SimulationSettings::JointLimits mode,
                                     double tolerance_rad)
    : robot_(robot), mode_(mode), tolerance_rad_(tolerance_rad), margin_(robot, tolerance_rad) {
  m_.max_excursion_rad = VectorN::Zero(robot.dof());
  m_.max_excursion_time_s = VectorN::Constant(robot.dof(), -1.0);
}

void JointLimitMonitor::observe(const ClosedLoopSample& s) {
  for (int j = 0; j < robot_.dof(); ++j) {
    const JointData& joint = robot_.joints[j];
    const double q = s.input.q[j];
    const double excursion = std::max(joint.lower_rad - q, q - joint.upper_rad);
    if (!(excursion > 0.0)) continue;
    if (excursion > m_.max_excursion_rad[j]) {
      m_.max_excursion_rad[j] = excursion;
      m_.max_excursion_time_s[j] = s.t;
    }
    if (m_.first_exit_joint < 0) {
      m_.first_exit_joint = j;
      m_.first_exit_time_s = s.t;
      m_.first_exit_value_rad = q;
    }
  }
}

Verdict JointLimitMonitor::referenced(const ClosedLoopSample& s) {
  if (mode_ != SimulationSettings::JointLimits::Stop || !(rangeMargin(robot_, s.input.q) < -tolerance_rad_)) {
    observe(s);
    return Verdict::proceed();
  }
  // Where a joint went past the tolerance decides the status: that instant is located inside the
  // interval (this sample, past it, is not kept).
  return s.kind == ClosedLoopSample::Kind::Control ? Verdict::locate(margin_) : located(s);
}

Verdict JointLimitMonitor::located(const ClosedLoopSample& s) {
  observe(s);
  int joint = 0;  // the furthest past its range (at the located instant: by the tolerance, within 1e-10 rad)
  rangeMargin(robot_, s.input.q, &joint);
  const JointData& j = robot_.joints[joint];
  std::ostringstream os;
  os << "joint " << j.name << " left its range [" << j.lower_rad << ", " << j.upper_rad << "] rad by joint_limit_tolerance "
     << tolerance_rad_ << " rad: q = " << s.input.q[joint] << " rad in step " << s.step << atTime(s.t);
  return Verdict::stopAfterThisSample(RunStatus::JointLimit, os.str());
}

ActuatorLimitMonitor::ActuatorLimitMonitor(const RobotDescription& robot, SimulationSettings::ActuatorLimits mode)
    : robot_(robot), mode_(mode) {
  m_.torque_limit_Nm.resize(robot.dof());
  for (int j = 0; j < robot.dof(); ++j) m_.torque_limit_Nm[j] = robot.joints[j].torque_limit_Nm;
  m_.saturated_samples = Eigen::VectorXi::Zero(robot.dof());
  m_.peak_abs_commanded_Nm = VectorN::Zero(robot.dof());
}

Verdict ActuatorLimitMonitor::controlled(const ClosedLoopSample& s) {
  if (s.kind != ClosedLoopSample::Kind::Control) return Verdict::proceed();  // held, counted at its sample
  int first_beyond = -1;
  for (int j = 0; j < robot_.dof(); ++j) {
    const double command = std::abs(s.tau_commanded[j]);
    m_.peak_abs_commanded_Nm[j] = std::max(m_.peak_abs_commanded_Nm[j], command);
    if (!(command > m_.torque_limit_Nm[j])) continue;
    ++m_.saturated_samples[j];
    if (first_beyond < 0) first_beyond = j;
  }
  if (first_beyond < 0 || mode_ != SimulationSettings::ActuatorLimits::Stop) return Verdict::proceed();
  std::ostringstream os;
  os << "joint " << robot_.joints[first_beyond].name << " was commanded " << s.tau_commanded[first_beyond]
     << " N m, beyond its torque_limit " << m_.torque_limit_Nm[first_beyond] << " N m, in step " << s.step
     << atTime(s.t);
  return Verdict::stopAfterThisSample(RunStatus::ActuatorLimit, os.str());
}

template <class Describe>
Verdict ContactMonitor::violation(RunStatus kind, double t, bool keep_sample, Describe describe) {
  if (!m_.first_violation) {
    std::ostringstream os;
    describe(os);
    os << atTime(t);
    m_.first_violation = kind;
    m_.first_violation_time = t;
    m_.first_violation_text = os.str();
  }
  if (limits_ != SimulationSettings::ContactLimits::Stop) return Verdict::proceed();
  return keep_sample ? Verdict::stopAfterThisSample(kind, m_.first_violation_text)
                     : Verdict::stop(kind, m_.first_violation_text);
}

void ContactMonitor::observe(const ClosedLoopSample& s) {
  const Point2& f = s.contact_force_N;
  if (!sampled_ || f.y() < m_.min_normal_force_N) {
    m_.min_normal_force_N = f.y();
    m_.min_normal_force_time = s.t;
  }
  sampled_ = true;
  if (f.y() > 0.0 && std::abs(f.x()) / f.y() > m_.peak_friction_ratio) {
    m_.peak_friction_ratio = std::abs(f.x()) / f.y();
    m_.peak_friction_ratio_time = s.t;
  }
}

Verdict ContactMonitor::controlled(const ClosedLoopSample& s) {
  observe(s);
  const Point2& f = s.contact_force_N;
  const bool violated = f.y() < ground_.min_normal_force_N || std::abs(f.x()) > ground_.friction_coefficient * f.y();
  // Where the violation decides the run's status, its instant is located inside the interval.
  if (violated && limits_ == SimulationSettings::ContactLimits::Stop && s.kind == ClosedLoopSample::Kind::Control)
    return Verdict::locate(margin_);
  return check(s, false);
}

Verdict ContactMonitor::located(const ClosedLoopSample& s) {
  observe(s);
  return check(s, s.kind == ClosedLoopSample::Kind::Event);
}

Verdict ContactMonitor::check(const ClosedLoopSample& s, bool at_located_limit) {
  const Point2& f = s.contact_force_N;
  const double mu = ground_.friction_coefficient, floor = ground_.min_normal_force_N;
  // At a located instant the force is on a limit (within the witness's tolerance, on the far side
  // or on it): the nearer limit is the one crossed.
  const double lift_margin = f.y() - floor, slip_margin = mu * f.y() - std::abs(f.x());
  const bool lifts = at_located_limit ? lift_margin <= slip_margin : lift_margin < 0.0;
  const bool slips = at_located_limit ? !lifts : slip_margin < 0.0;
  if (lifts) {
    ++m_.violating_samples;
    return violation(RunStatus::LiftOff, s.t, true, [&](std::ostream& os) {
      os << "stance contact would lift off in step " << s.step << ": normal force F_y = " << f.y()
         << " N is below min_normal_force " << floor << " N (F_x = " << f.x() << " N)";
    });
  }
  if (slips) {
    ++m_.violating_samples;
    return violation(RunStatus::Slip, s.t, true, [&](std::ostream& os) {
      os << "stance contact would slip in step " << s.step << ": friction ratio |F_x|/F_y = " << std::abs(f.x()) / f.y()
         << " exceeds friction_coefficient " << mu << " (F_x = " << f.x() << " N, F_y = " << f.y() << " N)";
    });
  }
  return Verdict::proceed();
}

Verdict ContactMonitor::touchedDown(const TouchdownRecord& td, const ImpactResult&) {
  const Point2& p = td.impulse_Ns;
  const double mu = ground_.friction_coefficient;
  if (!td.impulse_in_friction_cone) {
    ++m_.violating_touchdowns;
    return violation(RunStatus::ImpactSlip, td.t, false, [&](std::ostream& os) {
      os << "touchdown of step " << td.step << ": the impulse on the new contact (" << p.x() << ", " << p.y()
         << ") N s is outside the friction cone: ";
      if (p.y() > 0.0)
        os << "|L_x|/L_y = " << std::abs(p.x()) / p.y() << " exceeds friction_coefficient " << mu;
      else
        os << "its normal part L_y = " << p.y() << " N s is not positive";
    });
  }
  if (td.old_contact_velocity_y <= 0.0) {
    ++m_.violating_touchdowns;
    return violation(RunStatus::NoLiftOff, td.t, false, [&](std::ostream& os) {
      os << "touchdown of step " << td.step << ": the old stance contact does not leave the ground: its vertical "
         << "velocity after the impact is " << td.old_contact_velocity_y << " m/s (must be > 0)";
    });
  }
  return Verdict::proceed();
}

TrackingMonitor::TrackingMonitor(int dof, const ControlOutputs& outputs, bool clamp_policy)
    : outputs_(outputs),
      clamp_policy_(clamp_policy),
      sum_sq_error_(VectorN::Zero(dof)),
      max_error_(VectorN::Zero(dof)),
      peak_torque_(VectorN::Zero(dof)),
      sum_sq_gamma_(VectorN::Zero(dof)),
      sum_sq_gamma_error_(VectorN::Zero(dof)),
      max_weight_norm_(VectorN::Zero(dof)),
      positive_work_(VectorN::Zero(dof)),
      held_power_(VectorN::Zero(dof)) {}

Verdict TrackingMonitor::controlled(const ClosedLoopSample& s) {
  // The metrics are over the controller's grid: an event's instant is not a sample of it.
  if (s.kind != ClosedLoopSample::Kind::Control) return Verdict::proceed();
  const int n = static_cast<int>(s.input.q.size());
  if (clamp_policy_)
    for (int p = 0; p < n; ++p)
      if (s.masses.clamped_mask & (1u << p)) clamped_links_mask_ |= static_cast<std::uint16_t>(1u << s.chain->physical_link[p]);
  // One pass over the joints, without temporaries (std::max(a, b) is Eigen's cwiseMax(a, b), NaN
  // included: the same bits as the vector expressions this replaced).
  for (int j = 0; j < n; ++j) {
    const double error = s.input.q[j] - s.input.reference.q[j];
    sum_sq_error_[j] += error * error;
    max_error_[j] = std::max(max_error_[j], std::abs(error));
    const double tau = s.output.tau[j];
    peak_torque_[j] = std::max(peak_torque_[j], std::abs(tau));
    // The previous sample's power over the interval since (its torque was held; dt = 0 at the first).
    positive_work_[j] += std::max(held_power_[j], 0.0) * s.input.dt;
    held_power_[j] = tau * s.input.qdot[j];
    // Joint 0 has no observer: its Gamma and estimate count as 0.
    const double gamma = j == 0 ? 0.0 : s.uncertainty.Gamma[j];
    const double gamma_hat = j == 0 || !outputs_.uncertainty_estimate ? 0.0 : s.output.gamma_hat[j];
    sum_sq_gamma_[j] += gamma * gamma;
    sum_sq_gamma_error_[j] += (gamma - gamma_hat) * (gamma - gamma_hat);
  }
  if (outputs_.weight_norms)
    for (int j = 1; j < n; ++j) {
      // NaN propagates: a diverged network shows as NaN, not as a bound.
      const double norm = s.output.weight_norm[j];
      if (!(norm <= max_weight_norm_[j])) max_weight_norm_[j] = norm;
    }
  ++samples_;
  return Verdict::proceed();
}

void TrackingMonitor::report(SimulationResult& result) {
  JointMetrics& m = result.metrics;
  result.samples = static_cast<int>(samples_);
  result.clamped_links_mask = clamped_links_mask_;
  m.max_weight_norm = max_weight_norm_;
  m.positive_work = positive_work_;
  if (samples_ == 0) {
    m.rms_error = m.max_error = m.peak_torque = m.rms_gamma = m.rms_gamma_error = VectorN::Zero(sum_sq_error_.size());
    return;
  }
  const double count = static_cast<double>(samples_);
  m.rms_error = (sum_sq_error_ / count).cwiseSqrt();
  m.max_error = max_error_;
  m.peak_torque = peak_torque_;
  m.rms_gamma = (sum_sq_gamma_ / count).cwiseSqrt();
  m.rms_gamma_error = (sum_sq_gamma_error_ / count).cwiseSqrt();
}

TimeseriesRecorder::TimeseriesRecorder(const SimulationSettings& settings, double planned_end_s,
                                       std::size_t reserve_records)
    : record_every_(std::max(1, settings.record_every)),
      max_records_(settings.keep_samples ? settings.max_records : 0),
      planned_end_s_(planned_end_s) {
  records_.reserve(reserve_records);
}

Verdict TimeseriesRecorder::controlled(const ClosedLoopSample& s) {
  // Every record_every-th control sample, the first of each step (the post-impact state, for the
  // Poincare iterates), the last when the run reaches its duration, a sample that ends it at a
  // limit, and every event (the instants before and after a located impact, a located stop).
  if (s.kind == ClosedLoopSample::Kind::Control && samples_in_step_++ % record_every_ != 0 && !s.last)
    return Verdict::proceed();
  if (max_records_ > 0 && static_cast<long>(records_.size()) >= max_records_)
    return Verdict::stop(RunStatus::TimeseriesLimit,
                         "the time series reached its limit of " + std::to_string(max_records_) +
                             " rows (max_timeseries_bytes)" + atTime(s.t) + ", past the planned end " +
                             shortestText(planned_end_s_) + " s; raise record_every or max_timeseries_bytes");
  static const std::vector<double> kNoDiagnostics;
  records_.append(s.t, s.step, s.stance, s.output.toe_moment_required, s.pivot_world, s.contact_force_N,
                  {&s.input.q, &s.input.reference.q, &s.input.qdot, &s.input.reference.qdot, &s.output.tau,
                   &s.tau_commanded, &s.uncertainty.Gamma, &s.output.gamma_hat, &s.output.weight_norm},
                  diagnostics_ ? *diagnostics_ : kNoDiagnostics);
  return Verdict::proceed();
}

Verdict TimeseriesRecorder::touchedDown(const TouchdownRecord&, const ImpactResult&) {
  samples_in_step_ = 0;
  return Verdict::proceed();
}

RunMonitors standardMonitors(const SimulationSettings& settings, const gaits::Gait& gait, const RobotDescription& robot,
                             const ControlOutputs& outputs, std::chrono::steady_clock::time_point wall_deadline,
                             double planned_end_s, double latest_end_s) {
  RunMonitors m;
  const std::string swing_point = "swing " + robot.contact(otherStance(robot.reference_stance)).point;
  m.all.push_back(std::make_unique<WallTimeMonitor>(wall_deadline, settings.max_wall_time_s));
  if (settings.stop_request) m.all.push_back(std::make_unique<StopRequestMonitor>(*settings.stop_request));
  m.all.push_back(std::make_unique<JointStateMonitor>(settings.max_joint_speed_radps));
  if (settings.mode == SimulationSettings::Mode::Walk)
    m.all.push_back(std::make_unique<TouchdownMonitor>(gait, settings.touchdown_grace_s, swing_point));
  m.all.push_back(std::make_unique<FallMonitor>(settings.fall_tolerance_m, swing_point));
  if (settings.joint_limits != SimulationSettings::JointLimits::None)
    m.all.push_back(
        std::make_unique<JointLimitMonitor>(robot, settings.joint_limits, settings.joint_limit_tolerance_rad));
  m.all.push_back(std::make_unique<ContactMonitor>(settings.ground, settings.contact_limits));
  m.all.push_back(std::make_unique<ActuatorLimitMonitor>(robot, settings.actuator_limits));
  m.all.push_back(std::make_unique<TrackingMonitor>(robot.dof(), outputs, robot.mass_policy == MassPolicy::Clamp));
  if (settings.keep_samples) {
    // One allocation up front rather than a growing vector copied and paged in during the run.
    const double samples = latest_end_s / settings.sample_period_s / std::max(1, settings.record_every);
    auto recorder = std::make_unique<TimeseriesRecorder>(settings, planned_end_s,
                                                         static_cast<std::size_t>(std::min(1e6, samples)) + 2);
    m.recorder = recorder.get();
    m.all.push_back(std::move(recorder));
  }
  return m;
}

}  // namespace biped

// The monitors of every run (monitor.hpp), in the order the core loop asks them:
//   WallTimeMonitor     measured    past max_wall_time: status wall-time-limit
//   StopRequestMonitor  controlled  with a stop_request, once it is made (SIGINT/SIGTERM): interrupted
//                                   after this sample (recorded, the time series' last row)
//   JointStateMonitor   measured    a state that is not finite, a joint faster than max_joint_speed: error
//   TouchdownMonitor    referenced  walk: the swing contact reaching the ground moving down past
//                                   mid-step (a Touchdown event, located where the contact's height
//                                   is 0; it records every touchdown), or a step later than
//                                   touchdown_grace: no-touchdown
//   FallMonitor         referenced  a joint or the swing contact below the ground by fall_tolerance
//                                   (located where the lowest reaches it, the last record): fell
//   ContactMonitor      controlled  the stance contact against the ground (every sample's force,
//                       touchedDown every touchdown's impulse and lift-off): lift-off, slip,
//                                   impact-slip, no-lift-off with contact_limits "stop" (lift-off
//                                   and slip located where the force leaves the limits);
//                                   ContactMetrics. "record" reports them at the samples.
//   JointLimitMonitor   referenced  a joint outside its range: joint-limit with joint_limits "stop"
//                                   (located where it leaves it, the last record); JointLimitMetrics
//   ActuatorLimitMonitor controlled the commands beyond torque_limit per joint (ActuatorMetrics):
//                                   actuator-limit with actuator_limits "stop"
//   TrackingMonitor     controlled  the run's JointMetrics, the clamped links, the sample count
//                                   (over the control samples)
//   TimeseriesRecorder  controlled  keep_samples: the records (every record_every-th sample, the
//                                   first of every step, the last, every event sample: the instant
//                                   before and after a located impact, a located stop);
//                                   max_records: timeseries-limit
#pragma once

#include "experiments/engine/event_location.hpp"
#include "experiments/engine/monitor.hpp"
#include "experiments/engine/simulation_settings.hpp"

#include <chrono>
#include <memory>
#include <vector>

namespace biped {

namespace gaits {
class Gait;
}

class WallTimeMonitor final : public Monitor {
 public:
  // deadline: time_point::max() for no limit.
  WallTimeMonitor(std::chrono::steady_clock::time_point deadline, double limit_s) : deadline_(deadline), limit_s_(limit_s) {}
  Verdict measured(const ClosedLoopSample& s) override;

 private:
  std::chrono::steady_clock::time_point deadline_;
  double limit_s_;
};

class StopRequestMonitor final : public Monitor {
 public:
  explicit StopRequestMonitor(const StopRequest& request) : request_(request) {}
  Verdict controlled(const ClosedLoopSample& s) override;

 private:
  const StopRequest& request_;
};

class JointStateMonitor final : public Monitor {
 public:
  explicit JointStateMonitor(double max_joint_speed_radps) : max_speed_(max_joint_speed_radps) {}
  Verdict measured(const ClosedLoopSample& s) override;

 private:
  double max_speed_;
};

// The swing contact's height above the ground (m): the touchdown's witness.
class SwingContactHeight final : public EventWitness {
 public:
  double value(const IntervalState& s) override;
  double tolerance() const override { return 1e-10; }  // m
};

// The lowest joint or swing contact's height above -fall_tolerance (m): a fall's witness.
class LowestPointHeight final : public EventWitness {
 public:
  explicit LowestPointHeight(double fall_tolerance_m) : tolerance_m_(fall_tolerance_m) {}
  double value(const IntervalState& s) override;
  double tolerance() const override { return 1e-10; }  // m

 private:
  double tolerance_m_;
};

// How far the stance contact's force is inside the ground's limits (N): the smaller of
// F_y - min_normal_force and mu F_y - |F_x|, with the actual plant's acceleration at the held torque.
class ContactForceMargin final : public EventWitness {
 public:
  explicit ContactForceMargin(const Ground& ground) : ground_(ground) {}
  double value(const IntervalState& s) override;
  double tolerance() const override { return 1e-6; }  // N: 1e-9 of a weight of the order of 1 kN

 private:
  Ground ground_;
  ActualInstant instant_;  // scratch: the actual model at the witness's instant
  VectorN qdd_;
  BipedDynamics::ContactScratch contact_scratch_;
};

class TouchdownMonitor final : public Monitor {
 public:
  TouchdownMonitor(const gaits::Gait& gait, double touchdown_grace_s, std::string swing_point);
  Verdict referenced(const ClosedLoopSample& s) override;
  Verdict located(const ClosedLoopSample&) override { return Verdict::touchdown(); }
  Verdict touchedDown(const TouchdownRecord& record, const ImpactResult& impact) override;
  void report(SimulationResult& result) override;

 private:
  const gaits::Gait& gait_;
  double grace_s_;
  SwingContactHeight height_;
  std::string swing_point_;       // "swing toe tip", for messages
  double phase_end_time_ = -1.0;  // a state-following gait: when this step's phase reached 1
  std::vector<TouchdownRecord> touchdowns_;
};

class FallMonitor final : public Monitor {
 public:
  FallMonitor(double fall_tolerance_m, std::string swing_point)
      : tolerance_m_(fall_tolerance_m), lowest_(fall_tolerance_m), swing_point_(std::move(swing_point)) {}
  Verdict referenced(const ClosedLoopSample& s) override;
  Verdict located(const ClosedLoopSample& s) override;
  void report(SimulationResult& result) override;

 private:
  double tolerance_m_;
  LowestPointHeight lowest_;
  std::string swing_point_;
  bool fell_ = false;
  double fall_time_ = -1.0;
  std::string fall_point_;
};

// How far the joints are inside their ranges (rad), plus joint_limit_tolerance: the smallest of
// q_j - lower_j and upper_j - q_j over the joints with limits. A joint limit's witness.
class JointRangeMargin final : public EventWitness {
 public:
  JointRangeMargin(const RobotDescription& robot, double tolerance_rad) : robot_(robot), tolerance_rad_(tolerance_rad) {}
  double value(const IntervalState& s) override;
  double tolerance() const override { return 1e-10; }  // rad

 private:
  const RobotDescription& robot_;
  double tolerance_rad_;
};

// The joints against their ranges: every sample's excursions past them (JointLimitMetrics); with
// "stop", a joint past its range by joint_limit_tolerance ends the run with joint-limit, located
// and kept as the last record.
class JointLimitMonitor final : public Monitor {
 public:
  JointLimitMonitor(const RobotDescription& robot, SimulationSettings::JointLimits mode, double tolerance_rad);
  Verdict referenced(const ClosedLoopSample& s) override;
  Verdict located(const ClosedLoopSample& s) override;
  void report(SimulationResult& result) override { result.joint_limits = m_; }

 private:
  void observe(const ClosedLoopSample& s);  // the metrics

  const RobotDescription& robot_;
  SimulationSettings::JointLimits mode_;
  double tolerance_rad_;
  JointRangeMargin margin_;
  JointLimitMetrics m_;
};

// The commands against the actuators' torque_limit (ActuatorMetrics, over the control samples);
// with "stop", the first command beyond a limit ends the run with actuator-limit after its sample.
class ActuatorLimitMonitor final : public Monitor {
 public:
  ActuatorLimitMonitor(const RobotDescription& robot, SimulationSettings::ActuatorLimits mode);
  Verdict controlled(const ClosedLoopSample& s) override;
  void report(SimulationResult& result) override { result.actuators = m_; }

 private:
  const RobotDescription& robot_;
  SimulationSettings::ActuatorLimits mode_;
  ActuatorMetrics m_;
};

class ContactMonitor final : public Monitor {
 public:
  ContactMonitor(const Ground& ground, SimulationSettings::ContactLimits limits)
      : ground_(ground), limits_(limits), margin_(ground) {}
  Verdict controlled(const ClosedLoopSample& s) override;
  Verdict located(const ClosedLoopSample& s) override;
  Verdict touchedDown(const TouchdownRecord& record, const ImpactResult& impact) override;
  void report(SimulationResult& result) override { result.contact = m_; }

 private:
  // The verdict of a violation of `kind`: composes its text at the first violation only.
  template <class Describe>
  Verdict violation(RunStatus kind, double t, bool keep_sample, Describe describe);
  void observe(const ClosedLoopSample& s);  // the metrics' extremes
  // The sample's force against the limits: the violation's verdict, or Proceed. At a located
  // limit the force is on it, and the nearer limit is the one violated.
  Verdict check(const ClosedLoopSample& s, bool at_located_limit);

  Ground ground_;
  SimulationSettings::ContactLimits limits_;
  ContactForceMargin margin_;
  ContactMetrics m_;
  bool sampled_ = false;
};

class TrackingMonitor final : public Monitor {
 public:
  TrackingMonitor(int dof, const ControlOutputs& outputs, bool clamp_policy);
  Verdict controlled(const ClosedLoopSample& s) override;
  void report(SimulationResult& result) override;

 private:
  ControlOutputs outputs_;
  bool clamp_policy_;  // the robot's mass policy can clamp (only then is the mask read)
  VectorN sum_sq_error_, max_error_, peak_torque_, sum_sq_gamma_, sum_sq_gamma_error_, max_weight_norm_;
  VectorN positive_work_, held_power_;
  long samples_ = 0;
  std::uint16_t clamped_links_mask_ = 0;
};

class TimeseriesRecorder final : public Monitor {
 public:
  // planned_end_s: for the message of timeseries-limit; reserve_records: allocated up front.
  TimeseriesRecorder(const SimulationSettings& settings, double planned_end_s, std::size_t reserve_records);
  Verdict controlled(const ClosedLoopSample& s) override;
  Verdict touchedDown(const TouchdownRecord&, const ImpactResult&) override;
  void report(SimulationResult& result) override { result.records = std::move(records_); }
  // Set before the run: the controller's further diagnostics, copied into every record.
  void setDiagnostics(const std::vector<double>* values) { diagnostics_ = values; }

 private:
  int record_every_;
  long max_records_;
  double planned_end_s_;
  long samples_in_step_ = 0;  // since this step's first sample: record_every keeps that one always
  const std::vector<double>* diagnostics_ = nullptr;
  Timeseries records_;
};

// The monitors of a run with `settings`, in the order above (TouchdownMonitor only when walking).
struct RunMonitors {
  std::vector<std::unique_ptr<Monitor>> all;
  TimeseriesRecorder* recorder = nullptr;  // among `all`
};
RunMonitors standardMonitors(const SimulationSettings& settings, const gaits::Gait& gait, const RobotDescription& robot,
                             const ControlOutputs& outputs, std::chrono::steady_clock::time_point wall_deadline,
                             double planned_end_s, double latest_end_s);

}  // namespace biped

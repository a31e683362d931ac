// What one closed-loop run produces (closed_loop.hpp): how it ended, its records (per sample and
// per touchdown) and its metrics. The monitors of the core loop (monitors.hpp) fill it; the run
// outputs (run_outputs.hpp), the reports, the sweeps and the Python module read it.
#pragma once

#include "biped/model/types.hpp"
#include "biped/support/enum_names.hpp"
#include "controllers/controller.hpp"
#include "experiments/engine/timeseries.hpp"

#include <cstdint>
#include <ostream>
#include <optional>
#include <string>
#include <vector>

namespace biped {

// How a run ended. Ok: it reached its end (the last touchdown of a walk, or its duration).
// Fell .. JointLimit: the robot did something the model cannot continue from (a point below the
// ground, a late touchdown, a stance contact beyond the ground's limits), or its controller asked
// for a torque beyond an actuator's limit, or a joint left its range (with those limits "stop"). WallTimeLimit,
// TimeseriesLimit, Interrupted (SIGINT/SIGTERM, stop_request.hpp), Error: the run stopped short of a result for a reason of the software or the
// numbers, not of the robot (stoppedShortOfResult).
enum class RunStatus {
  Ok,
  Fell,
  NoTouchdown,
  LiftOff,
  Slip,
  ImpactSlip,
  NoLiftOff,
  ActuatorLimit,
  JointLimit,
  WallTimeLimit,
  TimeseriesLimit,
  Interrupted,
  Error
};
inline constexpr std::array<EnumName<RunStatus>, 13> kRunStatusNames{{{RunStatus::Ok, "ok"},
                                                                     {RunStatus::Fell, "fell"},
                                                                     {RunStatus::NoTouchdown, "no-touchdown"},
                                                                     {RunStatus::LiftOff, "lift-off"},
                                                                     {RunStatus::Slip, "slip"},
                                                                     {RunStatus::ImpactSlip, "impact-slip"},
                                                                     {RunStatus::NoLiftOff, "no-lift-off"},
                                                                     {RunStatus::ActuatorLimit, "actuator-limit"},
                                                                     {RunStatus::JointLimit, "joint-limit"},
                                                                     {RunStatus::WallTimeLimit, "wall-time-limit"},
                                                                     {RunStatus::TimeseriesLimit, "timeseries-limit"},
                                                                     {RunStatus::Interrupted, "interrupted"},
                                                                     {RunStatus::Error, "error"}}};
inline std::string toString(RunStatus s) { return enumName(kRunStatusNames, s); }
inline std::ostream& operator<<(std::ostream& os, RunStatus s) { return os << enumName(kRunStatusNames, s); }

struct TouchdownRecord {
  int step = 0;            // the step that ended
  double t = 0.0;          // s, actual
  double planned_t = 0.0;  // s, when the plan (started at the step's actual start) lands
  double x_world = 0.0;    // m, where the toe tip landed
  double planned_x = 0.0;  // m
  // m, how far the swing contact was below the ground when the impact was applied (0 above it):
  // within the located event's tolerance (1e-10 m), or one sample's travel when found at a sample.
  double penetration_m = 0.0;
  Point2 impulse_Ns = Point2::Zero();  // on the new contact, world frame
  // The old stance contact's vertical velocity right after the impact (m/s; > 0: it leaves the
  // ground, as the impact map assumes), and whether the impulse lies in the friction cone
  // (impulse_Ns.y() > 0 and |impulse_Ns.x()| <= mu impulse_Ns.y()).
  double old_contact_velocity_y = 0.0;
  bool impulse_in_friction_cone = true;
};

// The stance contact over a run (every sample, every touchdown; in "stop" and "record" alike).
struct ContactMetrics {
  double min_normal_force_N = 0.0;       // smallest F_y over the samples (N); 0 when no sample
  double min_normal_force_time = -1.0;   // s
  // Largest |F_x| / F_y over the samples with F_y > 0 (-); -1 when there is none.
  double peak_friction_ratio = -1.0;
  double peak_friction_ratio_time = -1.0;  // s
  long violating_samples = 0;              // samples with F_y < min_normal_force or |F_x| > mu F_y
  int violating_touchdowns = 0;            // impulse outside the cone or old contact not lifting
  // The first violation (LiftOff, Slip, ImpactSlip or NoLiftOff; none: nothing violated), its
  // time and what it was (the text of the stop status's error).
  std::optional<RunStatus> first_violation;
  double first_violation_time = -1.0;
  std::string first_violation_text;
};

struct JointMetrics {
  VectorN rms_error;        // rad (entry 0: stance-contact angle, actual - planned)
  VectorN max_error;        // rad
  VectorN peak_torque;      // N m
  VectorN rms_gamma_error;  // RMS(Gamma - Gamma_hat) (with an uncertainty estimate; else RMS Gamma)
  VectorN rms_gamma;
  VectorN max_weight_norm;  // max over the samples of ||W_hat_l|| (0 without weight norms)
  // J: each coordinate's positive mechanical work, the sum over the control intervals of
  // max(tau_j qdot_j, 0) dt at the interval's start (its torque held); the cost of transport's numerator.
  VectorN positive_work;
};

// The actuators against the robot file's torque_limit, per joint (coordinate) over the control
// samples: how many commanded more than the limit (saturated with actuator_limits "saturate"),
// and the largest command. Joints without a limit: torque_limit infinite, count 0.
struct ActuatorMetrics {
  VectorN torque_limit_Nm;
  Eigen::VectorXi saturated_samples;
  VectorN peak_abs_commanded_Nm;
};

// The joints against their ranges (the robot file's limits), per joint: the largest excursion
// beyond the range (rad, 0: inside throughout) and when; the first exit (joint -1: none).
struct JointLimitMetrics {
  VectorN max_excursion_rad;
  VectorN max_excursion_time_s;
  int first_exit_joint = -1;
  double first_exit_time_s = -1.0;
  double first_exit_value_rad = 0.0;
};

struct SimulationResult {
  RunStatus status = RunStatus::Ok;
  std::string error;  // what and when, for every status but ok
  bool fell = false;
  double fall_time = -1.0;
  std::string fall_point;
  double end_time = 0.0;
  int samples = 0;
  int steps_completed = 0;
  std::vector<TouchdownRecord> touchdowns;
  std::uint16_t clamped_links_mask = 0;  // physical links that were ever clamped
  std::vector<std::string> link_names;   // the robot's links, by physical index (for the mask)
  std::vector<std::string> joint_names;  // the robot's coordinates, by index
  JointMetrics metrics;
  ContactMetrics contact;
  ActuatorMetrics actuators;
  JointLimitMetrics joint_limits;
  double wall_time_s = 0.0;
  ControlOutputs control_outputs;             // what the controller reported besides tau
  std::vector<std::string> diagnostic_names;  // its further diagnostics
  Timeseries records;                        // when keep_samples
};

// The run stopped short of a result, for a reason of the software, not of the robot: status error,
// wall-time-limit, timeseries-limit or interrupted. `biped simulate` exits 2 for it (128 + the
// signal when interrupted), Python's check= raises.
inline bool stoppedShortOfResult(const SimulationResult& r) {
  return r.status == RunStatus::Error || r.status == RunStatus::WallTimeLimit || r.status == RunStatus::TimeseriesLimit ||
         r.status == RunStatus::Interrupted;
}

}  // namespace biped

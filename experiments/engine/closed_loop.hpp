// The closed loop: the actual plant (biped/plants/plant_backend.hpp: Simbody with ActualPlantForce, or
// the closed form with fixed-step RK4), a gait, and a controller
// sampled with a zero-order hold, over several steps with touchdown, impact and stance exchange.
//
// Per control sample at t_k: read the measured state, check it (finite, speeds bounded, no
// fall), detect touchdown, ask the gait for the reference of the current step at t_k - (its
// actual start), ask the controller for tau, log, hold tau and integrate to t_k + h. A step ends
// at touchdown: the swing toe tip reaching the ground moving down past mid-swing. Then the impact
// map (biped/dynamics/impact_map.hpp) gives the post-impact velocities, the coordinates are relabelled
// (biped::exchangeStance), the plant continues on the tree of the other stance, the controller is
// told (it keeps what it learned) and the reference continues with the next step from the
// touchdown instant. A touchdown earlier or later than planned is recorded; beyond the planned end
// the gait holds the landing posture for at most `touchdown_grace_s`.
//
// The stance contact (joint 0, a pin at the stance toe tip or point foot) is checked every sample
// against what the ground can supply: the ground's force on it, F = sum_i m_i a_com_i + m g y^ of
// the actual plant at the sample (actual masses at t, the actual acceleration with tau held), must
// have F_y >= min_normal_force and |F_x| <= mu F_y; at a touchdown the impulse on the new contact
// must lie in the friction cone and the old contact must leave the ground (its vertical velocity
// after the impact > 0). contact_limits "stop" ends the run at the first violation with status
// lift-off, slip, impact-slip or no-lift-off; "record" only reports them (ContactMetrics).
#pragma once

#include "biped/dynamics/biped_dynamics.hpp"
#include "biped/plants/plant_backend.hpp"
#include "biped/model/robot_description.hpp"
#include "controllers/controller.hpp"
#include "gaits/gait.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace biped {

struct SimulationSettings {
  enum class Mode { Walk, SingleSupport };
  Mode mode = Mode::Walk;
  double sample_period_s = 2.5e-4;     // controller period (zero-order hold)
  PlantKind plant = PlantKind::Simbody;
  double integrator_accuracy = 1e-7;   // plant simbody: RK-Merson, relative, within each sample
  int plant_substeps = 1;              // plant closed-form: RK4 steps per sample
  double duration_s = -1.0;            // < 0: the gait's duration plus touchdown grace
  double max_joint_speed_radps = 50.0; // beyond: the run stops with an error
  double touchdown_grace_s = 0.1;      // a late touchdown may come this long after the plan
  double fall_tolerance_m = 1e-3;      // a point this far below the ground is a fall
  bool keep_samples = true;            // false: metrics only (sweeps)
  int record_every = 1;                // keep_samples: every N-th sample and the first of each step
  // keep_samples: the largest time series (bytes of timeseries.csv, bounded from above) a run may
  // record; a run that could record more by its planned end is refused before it starts
  // (runScenario). 0: no limit.
  double max_timeseries_bytes = 2e9;
  // keep_samples: the records a run may keep (0: no limit), which runScenario derives from
  // max_timeseries_bytes; a run that reaches it (a gait that follows the state, past its plan) ends
  // with status timeseries-limit and the records so far.
  long max_records = 0;
  StanceToe stance_toe = StanceToe::Passive;  // told to the controller by NominalModel (stance_toe.hpp)
  // The stance contact's limits (see above). stop: a violation ends the run; record: it is only reported.
  enum class ContactLimits { Stop, Record };
  double friction_coefficient = 0.6;  // mu (-), Coulomb friction of the ground at the stance contact
  double min_normal_force_N = 0.0;    // N, the normal force F_y below which the contact lifts off
  ContactLimits contact_limits = ContactLimits::Stop;
  // s of wall-clock time a run may take (0: no limit); past it the run ends with status
  // wall-time-limit and what was recorded up to then (also inside one slow Simbody sample).
  double max_wall_time_s = 3600.0;
};

// When a run ends (s). planned_s: duration_s when set, else the gait's duration (one step in single
// support) plus touchdown_grace_s. latest_s: the same, except for a gait that follows the state,
// whose run ends at its last touchdown, ten times its duration at the latest.
struct RunEnd {
  double planned_s = 0.0, latest_s = 0.0;
};
RunEnd runEnd(const gaits::Gait& gait, const SimulationSettings& settings);

std::string toString(SimulationSettings::Mode m);
SimulationSettings::Mode simulationModeFromString(const std::string& text);  // throws std::invalid_argument
std::string toString(SimulationSettings::ContactLimits c);  // "stop" | "record"
SimulationSettings::ContactLimits contactLimitsFromString(const std::string& text);  // throws std::invalid_argument

struct SampleRecord {
  double t = 0.0;
  int step = 0;
  Stance stance = Stance::Right;
  VectorN q, q_d, qdot, qdot_d, tau, gamma;  // gamma: the true Gamma = -M^{-1} Pi at the sample
  std::vector<double> diagnostics;           // the controller's, named by diagnostic_names
  Point2 pivot_world = Point2::Zero();
  // The ground's force on the stance contact at the sample (N, world frame: x forward, y up), from
  // the actual plant with tau held: F = sum_i m_i a_com_i + m g y^.
  Point2 contact_force_N = Point2::Zero();
};

struct TouchdownRecord {
  int step = 0;            // the step that ended
  double t = 0.0;          // s, actual
  double planned_t = 0.0;  // s, when the plan (started at the step's actual start) lands
  double x_world = 0.0;    // m, where the toe tip landed
  double planned_x = 0.0;  // m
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
  // The first violation: "" when none, else lift-off | slip | impact-slip | no-lift-off, its time
  // and what it was (the text of the stop status's error).
  std::string first_violation;
  double first_violation_time = -1.0;
  std::string first_violation_text;
};

struct JointMetrics {
  VectorN rms_error;        // rad (entry 0: stance-contact angle, actual - planned)
  VectorN max_error;        // rad
  VectorN peak_torque;      // N m
  VectorN rms_gamma_error;  // RMS(Gamma - Gamma_hat) (IABC; else RMS Gamma)
  VectorN rms_gamma;
  VectorN max_weight_norm;  // max over the samples of ||W_hat_l|| (diagnostics W_norm<l>; 0 without them)
};

struct SimulationResult {
  // ok | fell | no-touchdown | lift-off | slip | impact-slip | no-lift-off | wall-time-limit |
  // timeseries-limit | error
  std::string status = "ok";
  std::string error;          // what and when, for every status but ok
  bool fell = false;
  double fall_time = -1.0;
  std::string fall_point;
  double end_time = 0.0;
  int samples = 0;
  int steps_completed = 0;
  std::vector<TouchdownRecord> touchdowns;
  std::uint16_t clamped_links_mask = 0;  // physical links that were ever clamped
  std::vector<std::string> link_names;   // the robot's links, by physical index (for the mask)
  JointMetrics metrics;
  ContactMetrics contact;
  double wall_time_s = 0.0;
  std::vector<std::string> diagnostic_names;
  std::vector<SampleRecord> records;  // when keep_samples
};

// The run stopped short of a result, for a reason of the software, not of the robot: status error,
// wall-time-limit or timeseries-limit. `biped simulate` exits 2 for it, Python's check= raises.
bool stoppedShortOfResult(const SimulationResult& r);

// Runs one scenario. The controller is reset at the start. Never throws for what happens in the
// simulation (unphysical model, divergence): those end the run with status "error" and what was
// recorded up to then.
SimulationResult simulateClosedLoop(const RobotDescription& robot, UncertaintyLevels levels, const gaits::Gait& gait,
                                    Controller& controller, const SimulationSettings& settings);

}  // namespace biped

// How one closed-loop run is simulated (closed_loop.hpp): the mode, the controller's sample
// period, the plant and its integrator, when the run ends, the ground, and the limits the
// monitors watch (monitors.hpp). A scenario's keys set them (scenario_keys.hpp).
#pragma once

#include "biped/dynamics/nominal_model.hpp"
#include "biped/model/ground.hpp"
#include "biped/plants/plant_backend.hpp"
#include "biped/support/enum_names.hpp"
#include "experiments/engine/stop_request.hpp"

#include <string>

namespace biped {

struct SimulationSettings {
  // Walk: the whole gait with touchdowns, impacts and stance exchanges. SingleSupport: the first
  // step only, no touchdown (the paper's literal scope).
  enum class Mode { Walk, SingleSupport };
  Mode mode = Mode::Walk;
  double sample_period_s = 2.5e-4;     // controller period (zero-order hold)
  PlantKind plant = PlantKind::Simbody;
  double integrator_accuracy = 1e-7;   // plant simbody: RK-Merson, relative, within each sample
  int plant_substeps = 1;              // plant closed-form: RK4 steps per sample
  double duration_s = -1.0;            // < 0: the gait's duration plus touchdown grace
  double max_joint_speed_radps = 50.0; // beyond: the run stops with an error
  double touchdown_grace_s = 0.1;      // a late touchdown may come this long after the plan
  // A touchdown located between two control samples: Sample asks the controller at the
  // touchdown's instant too (a contact switch wakes it); Hold keeps the torques (relabelled for
  // the new stance) to the next sample of the grid.
  enum class TouchdownControl { Sample, Hold };
  TouchdownControl touchdown_control = TouchdownControl::Sample;
  // The robot file's torque_limit at the plant: Saturate clamps the command to it; Stop ends the
  // run at the first command beyond it (status actuator-limit, the torque clamped); None applies
  // the command as it is. Every mode counts the commands beyond it per joint.
  enum class ActuatorLimits { Saturate, Stop, None };
  ActuatorLimits actuator_limits = ActuatorLimits::Saturate;
  // The robot file's joint limits: Stop ends the run where a joint leaves its range (located,
  // status joint-limit); Record reports the excursions; None ignores them.
  enum class JointLimits { Stop, Record, None };
  JointLimits joint_limits = JointLimits::Stop;
  double joint_limit_tolerance_rad = 1e-3;  // Stop: a joint this far past its range ends the run
  double fall_tolerance_m = 1e-3;      // a point this far below the ground is a fall
  bool keep_samples = true;            // false: metrics only (sweeps)
  // The time series' file: timeseries.csv, or timeseries.h5 (HDF5: one chunked, compressed dataset
  // per column; experiments/engine/timeseries_hdf5.hpp).
  enum class RecordFormat { Csv, Hdf5 };
  RecordFormat record_format = RecordFormat::Csv;
  int record_every = 1;                // keep_samples: every N-th sample and the first of each step
  // keep_samples: the largest time series (bytes of timeseries.csv, bounded from above) a run may
  // record; a run that could record more by its planned end is refused before it starts
  // (the session's limitTimeseries). 0: no limit.
  double max_timeseries_bytes = 2e9;
  // keep_samples: the records a run may keep (0: no limit), derived from max_timeseries_bytes; a
  // run that reaches it (a gait that follows the state, past its plan) ends with status
  // timeseries-limit and the records so far.
  long max_records = 0;
  StanceToe stance_toe = StanceToe::Passive;  // told to the controller by NominalModel
  // The stance contact against the ground: every sample the ground's force on it must have
  // F_y >= min_normal_force and |F_x| <= mu F_y; at a touchdown the impulse on the new contact
  // must lie in the friction cone and the old contact must leave the ground. Stop: the first
  // violation ends the run with its status; record: violations are only reported.
  enum class ContactLimits { Stop, Record };
  Ground ground;
  ContactLimits contact_limits = ContactLimits::Stop;
  // s of wall-clock time a run may take (0: no limit); past it the run ends with status
  // wall-time-limit and what was recorded up to then (also inside one slow Simbody sample).
  double max_wall_time_s = 3600.0;
  // Not a scenario key: set by the caller (`biped simulate`) to end the run at its next sample,
  // status interrupted, once the request is made (SIGINT/SIGTERM); null: no such request.
  const StopRequest* stop_request = nullptr;
};

inline constexpr std::array<EnumName<SimulationSettings::RecordFormat>, 2> kRecordFormatNames{
    {{SimulationSettings::RecordFormat::Csv, "csv"}, {SimulationSettings::RecordFormat::Hdf5, "hdf5"}}};
inline std::string toString(SimulationSettings::RecordFormat f) { return enumName(kRecordFormatNames, f); }

inline constexpr std::array<EnumName<SimulationSettings::Mode>, 2> kSimulationModeNames{
    {{SimulationSettings::Mode::Walk, "walk"}, {SimulationSettings::Mode::SingleSupport, "single-support"}}};
inline constexpr std::array<EnumName<SimulationSettings::ContactLimits>, 2> kContactLimitsNames{
    {{SimulationSettings::ContactLimits::Stop, "stop"}, {SimulationSettings::ContactLimits::Record, "record"}}};
inline constexpr std::array<EnumName<SimulationSettings::TouchdownControl>, 2> kTouchdownControlNames{
    {{SimulationSettings::TouchdownControl::Sample, "sample"}, {SimulationSettings::TouchdownControl::Hold, "hold"}}};
inline constexpr std::array<EnumName<SimulationSettings::ActuatorLimits>, 3> kActuatorLimitsNames{
    {{SimulationSettings::ActuatorLimits::Saturate, "saturate"},
     {SimulationSettings::ActuatorLimits::Stop, "stop"},
     {SimulationSettings::ActuatorLimits::None, "none"}}};
inline constexpr std::array<EnumName<SimulationSettings::JointLimits>, 3> kJointLimitsNames{
    {{SimulationSettings::JointLimits::Stop, "stop"},
     {SimulationSettings::JointLimits::Record, "record"},
     {SimulationSettings::JointLimits::None, "none"}}};
inline std::string toString(SimulationSettings::ActuatorLimits a) { return enumName(kActuatorLimitsNames, a); }
inline std::string toString(SimulationSettings::JointLimits j) { return enumName(kJointLimitsNames, j); }
inline std::string toString(SimulationSettings::TouchdownControl c) { return enumName(kTouchdownControlNames, c); }
inline std::string toString(SimulationSettings::Mode m) { return enumName(kSimulationModeNames, m); }
inline std::string toString(SimulationSettings::ContactLimits c) { return enumName(kContactLimitsNames, c); }

}  // namespace biped

// The conditions the core loop watches, as objects (Drake's monitors and witness functions, in
// this project's terms). The loop (closed_loop.cpp) only measures, asks the gait and the
// controller, and integrates; every condition that can end a run, every event and every record
// is a Monitor: wall time, the joint state, touchdown and its lateness, a fall, the stance
// contact's limits, the tracking metrics, the time series (monitors.hpp). A new stop condition is
// a new Monitor, not an edit of the loop.
//
// Per control sample the loop calls every monitor, in their order, at three points:
//   measured    the measured state, before anything is computed from it;
//   referenced  with the nominal terms, the posture and the gait's reference;
//   controlled  after the controller, with its output and the actual plant's response to it.
// The first verdict that is not Proceed decides (later monitors of that point are not asked),
// except StopAfterThisSample: the sample is completed (later monitors see sample.last and keep
// it) and the run ends after it, unless a later monitor stops it at once.
//
// Events. A monitor that sees at a sample that something has happened since the previous one (the
// swing contact below the ground, a point through it, the contact's force past a limit) answers
// Locate with an EventWitness (event_location.hpp): the loop finds the instant inside the interval
// where the witness went through zero, by integrating the plant again from the interval's start
// with the torque held over it, moves the sample there (kind Event: the plant's state at that
// instant, the torque held, no controller call) and asks that monitor's `located`, whose verdict
// then stands for the one it gave: Touchdown (referenced only), a stop, or StopAfterThisSample
// (the monitors after it complete the event sample). When nothing went through zero inside the
// interval (the witness was already <= 0 at its start, or still > 0 at its end with the old torque:
// the new torque at the sample did it), `located` is asked with the sample itself.
//
// A touchdown: the loop records the pre-impact event sample (the last of the step), applies the
// impact at its instant and tells every monitor (touchedDown), which may end the run there; the
// post-impact state at that instant is a sample of kind AfterImpact (the first of the new step;
// the held torques relabelled, no controller call), and the plant continues to the next control
// sample, whose grid does not move.
//
// Per-sample work allocates nothing: a verdict's text is composed only when it stops the run.
#pragma once

#include "biped/dynamics/biped_dynamics.hpp"
#include "biped/dynamics/impact_map.hpp"
#include "controllers/controller.hpp"
#include "experiments/engine/run_result.hpp"

#include <string>

namespace biped {

class EventWitness;

// One control sample, as the loop fills it; monitors read it.
struct ClosedLoopSample {
  // Control: a sample of the controller's grid. Event: a located instant inside an interval (the
  // torque held). AfterImpact: the state right after a touchdown inside an interval (the held
  // torques in the new labels). The controller is called at Control samples only.
  enum class Kind { Control, Event, AfterImpact };
  Kind kind = Kind::Control;
  double t = 0.0;  // s
  int step = 0;
  double step_start = 0.0;  // s, when this step began (its last touchdown)
  Stance stance = Stance::Right;
  Point2 pivot_world = Point2::Zero();  // the stance contact, world frame
  const ChainModel* chain = nullptr;   // the stance's tree (nominal geometry)
  // t, dt, the measured q, qdot, the reference (from `referenced` on) and the nominal terms at
  // the measured state (from `referenced` on).
  ControlInput input;
  AngleTrig trig;   // cos and sin of the absolute angles at the measured q (from `referenced` on)
  Posture posture;  // the joints and the swing contact (PostureParts::JointsAndContact), stance frame
  double phase = 0.0;  // how far the step has come: time over duration, or the gait's own phase
  // From `controlled` on: the torque applied (output.tau: the command within the actuator
  // limits, held over the interval) and the controller's command.
  ControlOutput output;
  VectorN tau_commanded;  // N m
  VectorN qdd_actual;            // the actual plant's acceleration with output.tau held
  UncertaintyTerms uncertainty;  // the true Pi, Gamma at the sample
  ActualMasses masses;           // the actual masses at t
  Point2 contact_force_N = Point2::Zero();  // the ground's force on the stance contact
  bool last = false;  // the run ends with this sample: it reached its end, or a stop keeps it
};

// A monitor's answer.
struct Verdict {
  enum class Action {
    Proceed,              // nothing to do
    Touchdown,            // a touchdown event at this sample (referenced only)
    Locate,               // something happened since the previous sample: locate `witness`
    Stop,                 // the run ends now, with `status` and `reason`
    StopAfterThisSample,  // the sample is completed and kept, then the run ends
  };
  Action action = Action::Proceed;
  RunStatus status = RunStatus::Ok;
  std::string reason;  // what and when: SimulationResult::error
  EventWitness* witness = nullptr;  // Locate: owned by the monitor
  class Monitor* from = nullptr;    // Locate: who asked (the loop fills it)

  static Verdict proceed() { return {}; }
  static Verdict touchdown() { return {Action::Touchdown, RunStatus::Ok, {}}; }
  static Verdict locate(EventWitness& witness) { return {Action::Locate, RunStatus::Ok, {}, &witness}; }
  static Verdict stop(RunStatus status, std::string reason) { return {Action::Stop, status, std::move(reason)}; }
  static Verdict stopAfterThisSample(RunStatus status, std::string reason) {
    return {Action::StopAfterThisSample, status, std::move(reason)};
  }
  bool proceeds() const { return action == Action::Proceed; }
};

class Monitor {
 public:
  virtual ~Monitor() = default;
  // The three points of a sample. A monitor that does not override one is asked there once: the
  // default marks it as not listening (listensTo), and the loop skips it from then on.
  virtual Verdict measured(const ClosedLoopSample&) { return notListening(kMeasured); }
  virtual Verdict referenced(const ClosedLoopSample&) { return notListening(kReferenced); }
  virtual Verdict controlled(const ClosedLoopSample&) { return notListening(kControlled); }
  // The verdict at the instant located for this monitor's Locate (the sample moved there, or the
  // sample itself when the interval holds no root).
  virtual Verdict located(const ClosedLoopSample&) { return Verdict::proceed(); }
  // A touchdown at its instant (record.t): the step that ended, where and how it landed, and the
  // impact's result (old labelling). Every monitor is told, then the first stop decides.
  virtual Verdict touchedDown(const TouchdownRecord&, const ImpactResult&) { return Verdict::proceed(); }
  // What the monitor watched, into the result, when the run ends (however it ends).
  virtual void report(SimulationResult&) {}

  enum Point : unsigned { kMeasured = 1, kReferenced = 2, kControlled = 4 };
  bool listensTo(Point p) const { return (listening_ & p) != 0; }

 private:
  Verdict notListening(Point p) {
    listening_ &= ~static_cast<unsigned>(p);
    return Verdict::proceed();
  }
  unsigned listening_ = kMeasured | kReferenced | kControlled;
};

// " at t = 0.1234 s": how every stop reason names its time (6 significant digits).
std::string atTime(double t);

}  // namespace biped

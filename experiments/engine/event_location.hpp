// Hybrid events located inside a control interval (Drake's witness functions, in this project's
// terms). A monitor that sees at a sample t_k that something has happened (the swing contact
// below the ground, a point through it, the stance contact's force beyond the ground's limits)
// hands the core loop an EventWitness: a function of the plant's state that is positive before
// the event and <= 0 from it on. The loop finds the instant in the interval (t_{k-1}, t_k] where
// it went through zero, by integrating the plant again from t_{k-1} with the torque that was held
// over the interval, and acts on the state there (an impact, the end of the run).
//
// The root is bracketed by the interval's ends and found by regula falsi with the Illinois
// modification (superlinear, never leaves the bracket); each trial re-integrates the plant from
// the interval's start to the trial instant, so the state at the located instant is the plant's
// own (one RK4 step of that length for the closed form; Simbody's error-controlled steps for the
// Simbody plant), not an interpolant. It stops when the witness is within its tolerance (on the
// after side: the event has happened) or the bracket is shorter than kEventTimeTolerance_s.
#pragma once

#include "biped/dynamics/biped_dynamics.hpp"
#include "biped/plants/plant_backend.hpp"
#include "controllers/controller.hpp"

namespace biped {

inline constexpr double kEventTimeTolerance_s = 1e-12;

// The plant's state at an instant of a control interval, with the torque held over it.
struct IntervalState {
  double t = 0.0;  // s
  const VectorN& q;
  const VectorN& qdot;
  const VectorN& tau;  // N m, held
  const BipedDynamics& dynamics;  // the interval's stance
};

class EventWitness {
 public:
  virtual ~EventWitness() = default;
  // Positive before the event, <= 0 at and after it (in the witness's own unit).
  virtual double value(const IntervalState& s) = 0;
  // |value| within which the instant counts as found (the witness's unit).
  virtual double tolerance() const = 0;
};

// Where a control interval starts: the plant's state and what the controller held over it.
struct IntervalStart {
  bool valid = false;  // false before the first sample (no interval to look back into)
  double t = 0.0;      // s
  Stance stance = Stance::Right;
  VectorN q, qdot;
  ControlOutput output;   // output.tau is held over the interval
  VectorN tau_commanded;  // N m, the command output.tau came from
};

struct LocatedEvent {
  double t = 0.0;      // s, the located instant
  double value = 0.0;  // the witness there (<= 0, within its tolerance unless the bracket closed)
  int trials = 0;      // plant integrations it took
};

// Finds where `witness` goes through zero in (start.t, t_end]; value_start > 0 >= value_end are
// its values at the ends. Leaves `plant` at the located instant on start.stance (its state is the
// event's). Throws what the plant's advance throws.
LocatedEvent locateEvent(PlantBackend& plant, const IntervalStart& start, double t_end, double value_start,
                         double value_end, EventWitness& witness);

}  // namespace biped

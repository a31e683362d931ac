// The gait interface: a walking pattern as joint references for the controllers.
//
// A gait is a sequence of steps. During step k one leg is in stance (its toe tip is the pivot,
// joint 0) and the chain coordinates q0..q8 are read from that toe tip (docs/model.md,
// "Conventions"). The gait answers, for a time t or for a step k and the time s since that step's
// start, the planned joint vector q_d (entry 0 is the *planned* stance-toe angle: joint 0 is
// unactuated and not tracked, but it is reported), its exact first and second time derivatives,
// the stance leg, the step index and the phase s / T_k. At the end of each step the swing toe tip
// is on the ground at the next step's pivot and the reference continues in the new stance's
// coordinates, related to the old ones by biped::exchangeStance.
//
// Sampling is allocation-free: the closed loop calls it at the controller rate (5-10 kHz). A gait
// is immutable once made: sampling is const and keeps no scratch, so one gait may serve several
// runs and threads at once.
//
// A gait may instead depend on the measured state (virtual constraints, zero_dynamics_gait.hpp):
// then stateDependent() is true and the loop asks sampleAtState(), whose phase (not the time)
// says how far the step has come. The time-based gaits keep sample() and need nothing else.
#pragma once

#include "biped/dynamics/planar_dynamics.hpp"
#include "biped/model/ground.hpp"
#include "biped/model/types.hpp"

#include <optional>
#include <string>

namespace biped::gaits {

struct GaitSample {
  VectorN q_d;      // rad, tree coordinates of the step's stance
  VectorN qdot_d;   // rad/s
  VectorN qddot_d;  // rad/s^2
  Stance stance = Stance::Right;
  int step = 0;
  double phase = 0.0;  // s / T_k in [0, 1]
};

// Where things are in the plan, in the world frame (x forward, y up, origin at the first
// pivot; it does not move with the steps). For plots, the CSV and the tests of the inverse
// kinematics: forwardKinematics(q_d) shifted by pivot(k) must reproduce these points.
struct CartesianSample {
  Point2 pivot = Point2::Zero();          // stance toe tip, m
  Point2 stance_ankle = Point2::Zero();   // m
  Point2 hip = Point2::Zero();            // m
  Point2 swing_ankle = Point2::Zero();    // m
  Point2 swing_toe_tip = Point2::Zero();  // m
  Point2 hip_velocity = Point2::Zero();   // m/s
  Point2 swing_toe_tip_velocity = Point2::Zero();  // m/s
  double torso_angle = 0.0;               // rad, absolute direction hip -> head
};

class Gait {
 public:
  virtual ~Gait() = default;

  virtual int stepCount() const = 0;
  virtual double stepDuration(int step) const = 0;  // s
  virtual Stance stance(int step) const = 0;
  // World position of step k's pivot (its stance toe tip), m. pivot(stepCount()) is where the
  // last swing toe tip lands.
  virtual Point2 pivot(int step) const = 0;

  // The reference during step k, s seconds after its start, 0 <= s. Beyond the end T_k (a late
  // touchdown) the reference holds the touchdown posture with zero velocity and acceleration, so
  // the controller keeps the swing foot where it was meant to land; with a landing speed
  // (planned_gait.hpp) the swing toe tip alone keeps descending at that speed until it lands.
  virtual GaitSample sample(int step, double s) const = 0;
  virtual CartesianSample cartesian(int step, double s) const = 0;

  // A reference that follows the measured state: q, qdot in the stance's coordinates and
  // `nominal`, the nominal M, C, G, F at that state (what the controller gets too: the closed loop
  // evaluates them once per sample). Default: sample(step, s).
  virtual bool stateDependent() const { return false; }
  virtual GaitSample sampleAtState(int step, double s, const VectorN& /*q*/, const VectorN& /*qdot*/,
                                   const DynamicsTerms& /*nominal*/) const {
    return sample(step, s);
  }

  // The floor the gait was designed for (a gait for the zero dynamics: its gait file's [ground]);
  // none for a gait planned for no particular floor. A run compares it with its own ground.
  virtual std::optional<Ground> designedGround() const { return std::nullopt; }

  // Sum of the step durations, s.
  double duration() const;
  // Nominal start time of step k (sum of the durations before it), s.
  double stepStartTime(int step) const;
  // The step containing time t (the last step for t >= duration(), step 0 for t < 0).
  int stepAt(double t) const;
  // The reference at time t on the nominal schedule: sample(stepAt(t), t - stepStartTime(...)).
  GaitSample at(double t) const;
};

}  // namespace biped::gaits

// The interface every control law implements (built-in or plugin).
//
// A controller is created by name from typed parameters (controller_registry.hpp), reset with the
// nominal model before a run and at every stance exchange, and then asked once per control sample
// for its output: the n joint torques and, typed, what else it computes that the simulation
// records (the toe moment it leaves out, its observer's estimate). It sees the robot only through
// the NominalModel (biped/dynamics/nominal_model.hpp) and the nominal terms at the measured state
// in its input, never Simbody or the actual plant: by the paper's Assumption 1 the nominal M, C,
// G, F are all it may know, plus the measured state (Assumption 2) and the reference.
#pragma once

#include "biped/dynamics/nominal_model.hpp"
#include "biped/dynamics/planar_dynamics.hpp"
#include "biped/model/types.hpp"

#include <string>
#include <vector>

namespace biped {

// The reference at one instant: joints 0..n-1, entry 0 the planned stance-contact angle (tracked
// only with an actuated stance toe).
struct JointReference {
  VectorN q;
  VectorN qdot;
  VectorN qddot;
};

struct ControlInput {
  double t = 0.0;   // s
  double dt = 0.0;  // s, control period (the time since the previous sample; 0 at the first)
  VectorN q;
  VectorN qdot;
  JointReference reference;
  // The nominal M, C, G, F at (q, qdot) of the model the controller was reset with: the closed
  // loop evaluates them once per sample and shares them with the gait and the uncertainty it
  // records. A caller of its own fills them with NominalModel::terms(q, qdot, nominal).
  DynamicsTerms nominal;
};

// What a law computes at one sample. Every field but tau is reported, never applied.
struct ControlOutput {
  VectorN tau;  // N m, joints 0..n-1; tau[0] = 0 unless the stance toe is actuated (eqs. 36-37)
  // The moment the ground must supply at the stance toe for joint 0 to follow its reference (N m,
  // underactuation.hpp): what eq. (37) leaves out with a passive toe, tau[0] with an actuated one.
  double toe_moment_required = 0.0;
  // An uncertainty observer's estimate of the lumped uncertainty Gamma = -M^{-1} Pi of eq. (11)
  // (rad/s^2, joints 0..n-1, entry 0 unused and 0), and the L2 norm of each joint's network
  // weights (entry 0 unused). Empty for a law without an observer.
  VectorN gamma_hat;
  VectorN weight_norm;
};

// Which of ControlOutput's reported fields a law fills, declared before a run: the time series
// has columns for them (docs/experiments.md, "The time series").
struct ControlOutputs {
  bool toe_moment = false;
  bool uncertainty_estimate = false;  // gamma_hat
  bool weight_norms = false;          // weight_norm
};

class Controller {
 public:
  virtual ~Controller() = default;

  // Called before a run and at every stance exchange (the nominal model then reads the chain
  // from the other toe). `first_run`: true for the start of a simulation, false at an exchange,
  // where a controller keeps what it has learned.
  virtual void reset(const NominalModel& model, bool first_run) = 0;

  // The output at one sample; `out` holds the previous sample's (its storage is reused: a law
  // must not allocate here). tau must have n entries; tau[0] = 0 unless model.stanceToe() is
  // Actuated.
  virtual void computeControl(const ControlInput& in, ControlOutput& out) = 0;

  virtual ControlOutputs outputs() const { return {}; }

  // Further named scalar diagnostics for logging (e.g. "U0"), stable across a run; values are
  // those of the last computeControl. None by default.
  virtual const std::vector<std::string>& diagnosticNames() const {
    static const std::vector<std::string> none;
    return none;
  }
  virtual void diagnostics(std::vector<double>& values) const { values.clear(); }
};

}  // namespace biped

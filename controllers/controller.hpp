// The interface every control law implements (built-in or plugin).
//
// A controller is created by name from typed parameters (controller_registry.hpp), reset with the
// nominal model before a run, and then asked for the n joint torques once per control sample.
// It sees the robot only through the NominalModel below (never Simbody, never the actual plant):
// by the paper's Assumption 1 the nominal M, C, G, F are all it may know, plus the measured state
// (Assumption 2) and the reference.
#pragma once

#include "biped/dynamics/biped_dynamics.hpp"
#include "biped/model/types.hpp"
#include "controllers/stance_toe.hpp"

#include <string>
#include <vector>

namespace biped {

// What a controller may know about the robot: the nominal dynamics terms at a state, and whether
// the stance toe contact can take a moment (stance_toe.hpp; passive, the paper's, by default).
// Implemented by BipedDynamics; small on purpose.
class NominalModel {
 public:
  explicit NominalModel(const BipedDynamics& dynamics, StanceToe stance_toe = StanceToe::Passive)
      : dynamics_(&dynamics), stance_toe_(stance_toe) {}
  void terms(const VectorN& q, const VectorN& qdot, DynamicsTerms& out) const { dynamics_->nominal(q, qdot, out); }
  int dof() const { return dynamics_->dof(); }                  // n: joints 0..n-1
  const RobotDescription& robot() const { return dynamics_->robot(); }  // names, limits (no actual model)
  Stance stance() const { return dynamics_->stance(); }
  StanceToe stanceToe() const { return stance_toe_; }

 private:
  const BipedDynamics* dynamics_;
  StanceToe stance_toe_;
};

// The reference at one instant: joints 0..n-1, entry 0 the planned stance-contact angle (tracked
// only with an actuated stance toe).
struct JointReference {
  VectorN q;
  VectorN qdot;
  VectorN qddot;
};

struct ControlInput {
  double t = 0.0;          // s
  double dt = 0.0;         // s, control period (the time since the previous sample)
  VectorN q;
  VectorN qdot;
  JointReference reference;
};

class Controller {
 public:
  virtual ~Controller() = default;

  // Called before a run and at every stance exchange (the nominal model then reads the chain
  // from the other toe). `first_run`: true for the start of a simulation, false at an exchange,
  // where a controller keeps what it has learned.
  virtual void reset(const NominalModel& model, bool first_run) = 0;

  // Joint torques in N m; tau[0] = 0 unless model.stanceToe().contact is Actuated (eqs. 36-37).
  virtual VectorN computeTorque(const ControlInput& in) = 0;

  // Named scalar diagnostics for logging, stable across a run (e.g. "Gamma_hat1"). Values are
  // those of the last computeTorque.
  virtual const std::vector<std::string>& diagnosticNames() const = 0;
  virtual void diagnostics(std::vector<double>& values) const = 0;
};

}  // namespace biped

// The actual plant as a Simbody custom force.
//
// Simbody's mass properties are topology data, so link masses cannot change during a run. This
// force makes the nominal Simbody model accelerate exactly like the actual plant
//   Mbar qdd + Cbar + Gbar + Fbar + tau_d = tau
// by applying the mobility forces f = tau - F - Pi (Pi from BipedDynamics::uncertainty): with
// Simbody's own M qdd + C + G = f that gives M qdd = tau - C - G - F - Pi = M qdd_actual. It needs
// no accelerations, so there is no algebraic loop, and with alpha = beta = 0, Pi = 0 exactly and
// f = tau - F.
#pragma once

#include "biped/dynamics/biped_dynamics.hpp"

#include <Simbody.h>

#include <string>

namespace biped {

class ActualPlantForce : public SimTK::Force::Custom::Implementation {
 public:
  ActualPlantForce(const SimTK::GeneralForceSubsystem& forces, const BipedDynamics& dynamics);

  // The joint torque tau is a discrete state variable of this force: held over an interval
  // (zero-order hold), and setting it invalidates the Dynamics stage.
  void setTorque(SimTK::State& state, const VectorN& tau) const;
  VectorN torque(const SimTK::State& state) const;

  void realizeTopology(SimTK::State& state) const override;

  // Simbody's integrators catch exceptions thrown while they evaluate forces and report only that
  // a step failed; the plant keeps the last UnphysicalModelError message so the caller can say why.
  const std::string& lastError() const { return last_error_; }
  void calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& body_forces,
                 SimTK::Vector_<SimTK::Vec3>& particle_forces, SimTK::Vector& mobility_forces) const override;
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }

 private:
  const SimTK::GeneralForceSubsystem& forces_;
  const BipedDynamics& dynamics_;
  mutable SimTK::DiscreteVariableIndex torque_index_;  // assigned once, at topology time
  mutable std::string last_error_;
};

}  // namespace biped

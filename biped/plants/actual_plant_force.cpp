#include "biped/plants/actual_plant_force.hpp"

namespace biped {

// Capacity kMaxDof, the first n entries used: a fixed-size value, so setting it never allocates.
using TorqueValue = SimTK::Value<SimTK::Vec<kMaxDof>>;

ActualPlantForce::ActualPlantForce(const SimTK::GeneralForceSubsystem& forces, const BipedDynamics& dynamics)
    : forces_(forces), dynamics_(dynamics) {}

void ActualPlantForce::realizeTopology(SimTK::State& state) const {
  torque_index_ = forces_.allocateDiscreteVariable(state, SimTK::Stage::Dynamics, new TorqueValue(SimTK::Vec<kMaxDof>(0)));
}

void ActualPlantForce::setTorque(SimTK::State& state, const VectorN& tau) const {
  auto& v = TorqueValue::updDowncast(forces_.updDiscreteVariable(state, torque_index_)).upd();
  for (int i = 0; i < tau.size(); ++i) v[i] = tau[i];
}

VectorN ActualPlantForce::torque(const SimTK::State& state) const {
  const auto& v = TorqueValue::downcast(forces_.getDiscreteVariable(state, torque_index_)).get();
  VectorN out(dynamics_.dof());
  for (int i = 0; i < out.size(); ++i) out[i] = v[i];
  return out;
}

void ActualPlantForce::calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>&,
                                 SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector& mobility_forces) const {
  const auto& tau_v = TorqueValue::downcast(forces_.getDiscreteVariable(state, torque_index_)).get();
  const SimTK::Vector& sq = state.getQ();
  const SimTK::Vector& su = state.getU();
  const int n = dynamics_.dof();
  VectorN q(n), qdot(n), tau(n);
  for (int i = 0; i < n; ++i) {
    q[i] = sq[i];
    qdot[i] = su[i];
    tau[i] = tau_v[i];
  }
  UncertaintyTerms u;
  try {
    dynamics_.uncertainty(state.getTime(), q, qdot, tau, u);
  } catch (const UnphysicalModelError& e) {
    last_error_ = e.what();
    throw;
  }
  const VectorN friction = dynamics_.nominalFriction(qdot);
  for (int i = 0; i < n; ++i) mobility_forces[i] += tau[i] - friction[i] - u.Pi[i];
}

}  // namespace biped

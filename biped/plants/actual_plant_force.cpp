#include "biped/plants/actual_plant_force.hpp"

namespace biped {

using TorqueValue = SimTK::Value<SimTK::Vec<kDof>>;

ActualPlantForce::ActualPlantForce(const SimTK::GeneralForceSubsystem& forces, const BipedDynamics& dynamics)
    : forces_(forces), dynamics_(dynamics) {}

void ActualPlantForce::realizeTopology(SimTK::State& state) const {
  torque_index_ = forces_.allocateDiscreteVariable(state, SimTK::Stage::Dynamics, new TorqueValue(SimTK::Vec<kDof>(0)));
}

void ActualPlantForce::setTorque(SimTK::State& state, const Vector9& tau) const {
  auto& v = TorqueValue::updDowncast(forces_.updDiscreteVariable(state, torque_index_)).upd();
  for (int i = 0; i < kDof; ++i) v[i] = tau[i];
}

Vector9 ActualPlantForce::torque(const SimTK::State& state) const {
  const auto& v = TorqueValue::downcast(forces_.getDiscreteVariable(state, torque_index_)).get();
  Vector9 out;
  for (int i = 0; i < kDof; ++i) out[i] = v[i];
  return out;
}

void ActualPlantForce::calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>&,
                                 SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector& mobility_forces) const {
  const auto& tau_v = TorqueValue::downcast(forces_.getDiscreteVariable(state, torque_index_)).get();
  const SimTK::Vector& sq = state.getQ();
  const SimTK::Vector& su = state.getU();
  Vector9 q, qdot, tau;
  for (int i = 0; i < kDof; ++i) {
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
  const Vector9 friction = dynamics_.nominalFriction(qdot);
  for (int i = 0; i < kDof; ++i) mobility_forces[i] += tau[i] - friction[i] - u.Pi[i];
}

}  // namespace biped

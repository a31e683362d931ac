#include "biped/plants/simbody_biped.hpp"

#include "biped/plants/actual_plant_force.hpp"

namespace biped {

namespace {

using SimTK::Rotation;
using SimTK::Transform;
using SimTK::Vec3;

const double kPi = SimTK::Pi;

// The F-frame rotation of each Pin (parent side) and the M-frame rotation (child side), see the
// header: R_PB = R_PF Rz(q) R_BM^T.
//   joint 1 (stance ball):  Rz(pi) Rx(pi), Rx(pi)  -> phi2 = phi1 + pi - q1
//   joint 2 (stance ankle): Rx(pi),        Rx(pi)  -> phi3 = phi2 - q2
//   joint 5 (swing hip), joint 8 (swing ball): Rz(-pi) -> phi = phi_parent + q - pi
Rotation parentFrameRotation(int joint) {
  const Rotation flip(kPi, SimTK::XAxis);
  switch (joint) {
    case 1: return Rotation(kPi, SimTK::ZAxis) * flip;
    case 2: return flip;
    case 5:
    case 8: return Rotation(-kPi, SimTK::ZAxis);
    default: return Rotation();
  }
}

Rotation childFrameRotation(int joint) {
  return joint == 1 || joint == 2 ? Rotation(kPi, SimTK::XAxis) : Rotation();
}

SimTK::Body::Rigid linkBody(const ChainModel& chain, int p) {
  const double m = chain.mass_nominal_kg[p];
  const double r = chain.com_offset_m[p];
  const double izz = chain.inertia_kgm2[p];
  // Planar motion uses only Izz; the small Ixx keeps Simbody's triangle inequality satisfied.
  const SimTK::Inertia central(Vec3(1e-9, izz, izz));
  return SimTK::Body::Rigid(SimTK::MassProperties(m, Vec3(r, 0, 0), central.shiftFromMassCenter(Vec3(-r, 0, 0), m)));
}

}  // namespace

SimbodyBiped::SimbodyBiped(const RobotDescription& robot, Stance stance, UncertaintyLevels levels,
                           PlantForce plant_force)
    : matter_(system_), forces_(system_), dynamics_(std::make_unique<BipedDynamics>(robot, stance, levels)) {
  const ChainModel& chain = dynamics_->chain();
  gravity_ = std::make_unique<SimTK::Force::Gravity>(forces_, matter_, -SimTK::YAxis, robot.gravity_mps2);
  // Ground pin at the stance toe tip: q0 is the absolute direction of the stance toe link.
  SimTK::MobilizedBody::Pin first(matter_.updGround(), Transform(), linkBody(chain, 0), Transform());
  bodies_[0] = first.getMobilizedBodyIndex();
  for (int p = 1; p < kLinks; ++p) {
    // The swing thigh hangs on the hip, the torso's proximal end; every other link on the
    // distal end of the link before it.
    const int parent = p == 5 ? 4 : p - 1;
    const Vec3 at = p == 5 ? Vec3(0) : Vec3(chain.length_m[p - 1], 0, 0);
    SimTK::MobilizedBody::Pin pin(matter_.updMobilizedBody(bodies_[parent]), Transform(parentFrameRotation(p), at),
                                  linkBody(chain, p), Transform(childFrameRotation(p)));
    bodies_[p] = pin.getMobilizedBodyIndex();
  }
  if (plant_force == PlantForce::Actual) {
    auto* plant = new ActualPlantForce(forces_, *dynamics_);
    plant_ = plant;
    SimTK::Force::Custom(forces_, plant);  // the subsystem takes ownership
  }
  default_state_ = system_.realizeTopology();
  system_.realizeModel(default_state_);
}

SimTK::State SimbodyBiped::makeState(const Vector9& q, const Vector9& qdot, double t) const {
  SimTK::State s = default_state_;
  setQ(s, q);
  setQdot(s, qdot);
  s.setTime(t);
  return s;
}

void SimbodyBiped::setQ(SimTK::State& s, const Vector9& q) {
  for (int i = 0; i < kDof; ++i) s.updQ()[i] = q[i];
}

void SimbodyBiped::setQdot(SimTK::State& s, const Vector9& qdot) {
  for (int i = 0; i < kDof; ++i) s.updU()[i] = qdot[i];
}

Vector9 SimbodyBiped::q(const SimTK::State& s) {
  Vector9 v;
  for (int i = 0; i < kDof; ++i) v[i] = s.getQ()[i];
  return v;
}

Vector9 SimbodyBiped::qdot(const SimTK::State& s) {
  Vector9 v;
  for (int i = 0; i < kDof; ++i) v[i] = s.getU()[i];
  return v;
}

void SimbodyBiped::setTorque(SimTK::State& s, const Vector9& tau) const {
  if (!plant_) throw std::logic_error("SimbodyBiped::setTorque: this model was built without the plant force");
  plant_->setTorque(s, tau);
}

Vector9 SimbodyBiped::torque(const SimTK::State& s) const { return plant_ ? plant_->torque(s) : Vector9::Zero(); }

std::string SimbodyBiped::lastPlantError() const { return plant_ ? plant_->lastError() : std::string(); }

Matrix9 SimbodyBiped::massMatrix(const SimTK::State& s) const {
  SimTK::Matrix m;
  matter_.calcM(s, m);
  Matrix9 out;
  for (int i = 0; i < kDof; ++i)
    for (int j = 0; j < kDof; ++j) out(i, j) = m(i, j);
  return out;
}

Vector9 SimbodyBiped::coriolis(const SimTK::State& s) const {
  // Inverse dynamics with zero acceleration and no applied forces leaves the velocity terms.
  SimTK::Vector residual;
  matter_.calcResidualForceIgnoringConstraints(s, SimTK::Vector(), SimTK::Vector_<SimTK::SpatialVec>(),
                                               SimTK::Vector(kDof, 0.0), residual);
  Vector9 out;
  for (int i = 0; i < kDof; ++i) out[i] = residual[i];
  return out;
}

Vector9 SimbodyBiped::gravity(const SimTK::State& s) const {
  SimTK::Vector applied;
  matter_.multiplyBySystemJacobianTranspose(s, gravity_->getBodyForces(s), applied);
  Vector9 out;
  for (int i = 0; i < kDof; ++i) out[i] = -applied[i];  // G is on the left-hand side of M qdd + C + G = tau
  return out;
}

Vector9 SimbodyBiped::accelerations(const SimTK::State& s) const {
  system_.realize(s, SimTK::Stage::Acceleration);
  Vector9 out;
  for (int i = 0; i < kDof; ++i) out[i] = s.getUDot()[i];
  return out;
}

double SimbodyBiped::kineticEnergy(const SimTK::State& s) const { return system_.calcKineticEnergy(s); }

double SimbodyBiped::potentialEnergy(const SimTK::State& s) const { return system_.calcPotentialEnergy(s); }

}  // namespace biped

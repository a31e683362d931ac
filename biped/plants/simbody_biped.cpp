#include "biped/plants/simbody_biped.hpp"

#include "biped/plants/actual_plant_force.hpp"

namespace biped {

namespace {

using SimTK::Rotation;
using SimTK::Transform;
using SimTK::Vec3;

const double kPi = SimTK::Pi;

// The F-frame rotation of a Pin (parent side) and its M-frame rotation (child side), from the
// joint's angle convention phi_child = phi_parent + sign q + offset, with R_PB = R_PF Rz(q) R_BM^T:
// F = Rz(offset) [Rx(pi) if sign < 0], M = [Rx(pi) if sign < 0]. For the nine-link robot:
//   joint 1 (stance ball):  Rz(pi) Rx(pi), Rx(pi)  -> phi2 = phi1 + pi - q1
//   joint 2 (stance ankle): Rx(pi),        Rx(pi)  -> phi3 = phi2 - q2
//   joint 5 (swing hip), joint 8 (swing ball): Rz(-pi) -> phi = phi_parent + q - pi
Rotation parentFrameRotation(const ChainModel& chain, int joint) {
  const Rotation turn(chain.joint_offset_rad[joint], SimTK::ZAxis);
  return chain.angle_sign[joint] < 0 ? turn * Rotation(kPi, SimTK::XAxis) : turn;
}

Rotation childFrameRotation(const ChainModel& chain, int joint) {
  return chain.angle_sign[joint] < 0 ? Rotation(kPi, SimTK::XAxis) : Rotation();
}

SimTK::Body::Rigid linkBody(const ChainModel& chain, int p) {
  const double m = chain.mass_nominal_kg[p];
  const Vec3 com(chain.com_along(p, p), chain.com_across(p, p), 0);  // in the link frame
  const double izz = chain.inertia_kgm2[p];
  // Planar motion uses only Izz; the small Ixx keeps Simbody's triangle inequality satisfied.
  const SimTK::Inertia central(Vec3(1e-9, izz, izz));
  return SimTK::Body::Rigid(SimTK::MassProperties(m, com, central.shiftFromMassCenter(-com, m)));
}

// A drive's rotor: inertia J about its own axis (the same about the others: they never turn),
// centred on that axis. Simbody refuses a massless body with inertia; any mass is exact here,
// because the centre sits on a Pin to Ground: it never moves, so the mass adds nothing to M and
// its weight does no work (its height is 0: no potential energy either).
SimTK::Body::Rigid rotorBody(double inertia_kgm2) {
  constexpr double kRotorMass_kg = 1.0;
  return SimTK::Body::Rigid(SimTK::MassProperties(kRotorMass_kg, Vec3(0), SimTK::Inertia(inertia_kgm2)));
}

// Every rotor's coupling, rotor angle - gear_ratio q_joint = 0: one constraint, one holonomic
// equation per rotor. (Constraint::CoordinateCoupler says the same through a general Function;
// one of those per rotor made RABBIT's Simbody plant a third slower than this, measured.)
class RotorCouplings : public SimTK::Constraint::Custom::Implementation {
 public:
  struct Pair {
    SimTK::ConstrainedMobilizerIndex rotor, joint;
    double gear_ratio;
  };
  RotorCouplings(SimTK::SimbodyMatterSubsystem& matter, int count) : Implementation(matter, count, 0, 0) {}
  void add(const SimTK::MobilizedBody& rotor, const SimTK::MobilizedBody& joint, double gear_ratio) {
    pairs_.push_back({addConstrainedMobilizer(rotor), addConstrainedMobilizer(joint), gear_ratio});
  }
  Implementation* clone() const override { return new RotorCouplings(*this); }

  void calcPositionErrors(const SimTK::State& s, const SimTK::Array_<Transform, SimTK::ConstrainedBodyIndex>&,
                          const SimTK::Array_<SimTK::Real, SimTK::ConstrainedQIndex>& q,
                          SimTK::Array_<SimTK::Real>& perr) const override {
    for (std::size_t k = 0; k < pairs_.size(); ++k)
      perr[k] = getOneQ(s, q, pairs_[k].rotor, kAngle) - pairs_[k].gear_ratio * getOneQ(s, q, pairs_[k].joint, kAngle);
  }
  void calcPositionDotErrors(const SimTK::State& s, const SimTK::Array_<SimTK::SpatialVec, SimTK::ConstrainedBodyIndex>&,
                             const SimTK::Array_<SimTK::Real, SimTK::ConstrainedQIndex>& qdot,
                             SimTK::Array_<SimTK::Real>& pverr) const override {
    for (std::size_t k = 0; k < pairs_.size(); ++k)
      pverr[k] = getOneQDot(s, qdot, pairs_[k].rotor, kAngle) -
                 pairs_[k].gear_ratio * getOneQDot(s, qdot, pairs_[k].joint, kAngle);
  }
  void calcPositionDotDotErrors(const SimTK::State& s,
                                const SimTK::Array_<SimTK::SpatialVec, SimTK::ConstrainedBodyIndex>&,
                                const SimTK::Array_<SimTK::Real, SimTK::ConstrainedQIndex>& qddot,
                                SimTK::Array_<SimTK::Real>& paerr) const override {
    for (std::size_t k = 0; k < pairs_.size(); ++k)
      paerr[k] = getOneQDotDot(s, qddot, pairs_[k].rotor, kAngle) -
                 pairs_[k].gear_ratio * getOneQDotDot(s, qddot, pairs_[k].joint, kAngle);
  }
  void addInPositionConstraintForces(const SimTK::State& s, const SimTK::Array_<SimTK::Real>& multipliers,
                                     SimTK::Array_<SimTK::SpatialVec, SimTK::ConstrainedBodyIndex>&,
                                     SimTK::Array_<SimTK::Real, SimTK::ConstrainedQIndex>& q_forces) const override {
    for (std::size_t k = 0; k < pairs_.size(); ++k) {
      addInOneQForce(s, pairs_[k].rotor, kAngle, multipliers[k], q_forces);
      addInOneQForce(s, pairs_[k].joint, kAngle, -pairs_[k].gear_ratio * multipliers[k], q_forces);
    }
  }

 private:
  inline static const SimTK::MobilizerQIndex kAngle{0};  // a Pin's only coordinate
  std::vector<Pair> pairs_;
};

}  // namespace

SimbodyBiped::SimbodyBiped(const RobotDescription& robot, Stance stance, UncertaintyLevels levels,
                           PlantForce plant_force)
    : SimbodyBiped(RobotModel::make(robot), stance, levels, plant_force) {}

SimbodyBiped::SimbodyBiped(std::shared_ptr<const RobotModel> model, Stance stance, UncertaintyLevels levels,
                           PlantForce plant_force)
    : matter_(system_), forces_(system_), dynamics_(std::make_unique<BipedDynamics>(std::move(model), stance, levels)) {
  const ChainModel& chain = dynamics_->chain();
  const RobotDescription& description = dynamics_->robot();
  gravity_ = std::make_unique<SimTK::Force::Gravity>(forces_, matter_, -SimTK::YAxis, description.gravity_mps2);
  // Ground pin at the stance contact, with joint 0's angle convention like every other joint's
  // (phi_0 = sign_0 q0 + offset_0; the shipped robots have sign 1, offset 0: q0 is the absolute
  // direction of the stance toe link).
  SimTK::MobilizedBody::Pin first(matter_.updGround(), Transform(parentFrameRotation(chain, 0)), linkBody(chain, 0),
                                  Transform(childFrameRotation(chain, 0)));
  bodies_[0] = first.getMobilizedBodyIndex();
  for (int p = 1; p < chain.n; ++p) {
    // Each link hangs on its parent at the joint's attachment point (the parent's frame).
    const int parent = chain.parent[p];
    const Point2 attach = description.joints[p].attach_m;
    SimTK::MobilizedBody::Pin pin(matter_.updMobilizedBody(bodies_[parent]),
                                  Transform(parentFrameRotation(chain, p), Vec3(attach.x(), attach.y(), 0)),
                                  linkBody(chain, p), Transform(childFrameRotation(chain, p)));
    bodies_[p] = pin.getMobilizedBodyIndex();
  }
  addRotors(chain);
  if (plant_force == PlantForce::Actual) {
    auto* plant = new ActualPlantForce(forces_, *dynamics_);
    plant_ = plant;
    SimTK::Force::Custom(forces_, plant);  // the subsystem takes ownership
  }
  default_state_ = system_.realizeTopology();
  system_.realizeModel(default_state_);
  for (Rotor& r : rotors_) {
    const SimTK::MobilizedBody& body = matter_.getMobilizedBody(r.body);
    r.q = body.getFirstQIndex(default_state_);
    r.u = body.getFirstUIndex(default_state_);
  }
}

void SimbodyBiped::addRotors(const ChainModel& chain) {
  const RobotDescription& description = dynamics_->robot();
  // After every link's body: the robot's mobilities stay the first n of the state.
  for (int p = 1; p < chain.n; ++p) {
    const JointData& drive = description.joints[chain.physical_joint[p]];
    if (drive.rotor_inertia_kgm2 == 0.0) continue;
    SimTK::MobilizedBody::Pin rotor(matter_.updGround(), Transform(), rotorBody(drive.rotor_inertia_kgm2), Transform());
    rotors_.push_back({p, drive.gear_ratio, rotor.getMobilizedBodyIndex(), {}, {}});
  }
  if (rotors_.empty()) return;
  auto* couplings = new RotorCouplings(matter_, static_cast<int>(rotors_.size()));
  for (const Rotor& r : rotors_)
    couplings->add(matter_.getMobilizedBody(r.body), matter_.getMobilizedBody(bodies_[r.joint]), r.gear_ratio);
  SimTK::Constraint::Custom{couplings};  // the constraint takes ownership
}

SimTK::State SimbodyBiped::makeState(const VectorN& q, const VectorN& qdot, double t) const {
  SimTK::State s = default_state_;
  setQ(s, q);
  setQdot(s, qdot);
  s.setTime(t);
  return s;
}

void SimbodyBiped::setQ(SimTK::State& s, const VectorN& q) const {
  for (int i = 0; i < q.size(); ++i) s.updQ()[i] = q[i];
  for (const Rotor& r : rotors_) s.updQ()[r.q] = r.gear_ratio * q[r.joint];
}

void SimbodyBiped::setQdot(SimTK::State& s, const VectorN& qdot) const {
  for (int i = 0; i < qdot.size(); ++i) s.updU()[i] = qdot[i];
  for (const Rotor& r : rotors_) s.updU()[r.u] = r.gear_ratio * qdot[r.joint];
}

VectorN SimbodyBiped::q(const SimTK::State& s) const {
  VectorN v(dynamics_->dof());
  for (int i = 0; i < v.size(); ++i) v[i] = s.getQ()[i];
  return v;
}

VectorN SimbodyBiped::qdot(const SimTK::State& s) const {
  VectorN v(dynamics_->dof());
  for (int i = 0; i < v.size(); ++i) v[i] = s.getU()[i];
  return v;
}

void SimbodyBiped::setTorque(SimTK::State& s, const VectorN& tau) const {
  if (!plant_) throw std::logic_error("SimbodyBiped::setTorque: this model was built without the plant force");
  plant_->setTorque(s, tau);
}

VectorN SimbodyBiped::torque(const SimTK::State& s) const {
  return plant_ ? plant_->torque(s) : VectorN::Zero(dynamics_->dof());
}

std::string SimbodyBiped::lastPlantError() const { return plant_ ? plant_->lastError() : std::string(); }

VectorN SimbodyBiped::toCoordinates(const SimTK::Vector& mobilities) const {
  VectorN out(dynamics_->dof());
  for (int i = 0; i < out.size(); ++i) out[i] = mobilities[i];
  for (const Rotor& r : rotors_) out[r.joint] += r.gear_ratio * mobilities[r.u];
  return out;
}

MatrixN SimbodyBiped::massMatrix(const SimTK::State& s) const {
  SimTK::Matrix m;
  matter_.calcM(s, m);
  // P^T M_u P, column by column: column j of M_u P is M_u's column j plus the gear ratio times
  // the columns of the rotors that turn with joint j.
  const int n = dynamics_->dof();
  MatrixN out(n, n);
  for (int j = 0; j < n; ++j) {
    SimTK::Vector column = m.col(j);
    for (const Rotor& r : rotors_)
      if (r.joint == j) column += r.gear_ratio * m.col(r.u);
    out.col(j) = toCoordinates(column);
  }
  return out;
}

VectorN SimbodyBiped::coriolis(const SimTK::State& s) const {
  // Inverse dynamics with zero acceleration and no applied forces leaves the velocity terms.
  SimTK::Vector residual;
  matter_.calcResidualForceIgnoringConstraints(s, SimTK::Vector(), SimTK::Vector_<SimTK::SpatialVec>(),
                                               SimTK::Vector(s.getNU(), 0.0), residual);
  return toCoordinates(residual);
}

VectorN SimbodyBiped::gravity(const SimTK::State& s) const {
  SimTK::Vector applied;
  matter_.multiplyBySystemJacobianTranspose(s, gravity_->getBodyForces(s), applied);
  return -toCoordinates(applied);  // G is on the left-hand side of M qdd + C + G = tau
}

VectorN SimbodyBiped::accelerations(const SimTK::State& s) const {
  system_.realize(s, SimTK::Stage::Acceleration);
  VectorN out(dynamics_->dof());
  for (int i = 0; i < out.size(); ++i) out[i] = s.getUDot()[i];
  return out;
}

double SimbodyBiped::kineticEnergy(const SimTK::State& s) const { return system_.calcKineticEnergy(s); }

double SimbodyBiped::potentialEnergy(const SimTK::State& s) const { return system_.calcPotentialEnergy(s); }

}  // namespace biped

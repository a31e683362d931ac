// A robot as a Simbody multibody system: a MobilizedBody::Pin tree rooted at the stance contact,
// built from the robot description's tree (biped/model/chain_geometry.hpp), with gravity, and the
// actual plant (time-varying masses, friction, disturbance) realized by a custom force
// (actual_plant_force.hpp).
//
// The mobilizer frames are chosen so that each Pin's angle IS the robot file's coordinate q_i and
// its generalized speed is qdot_i: a joint with sign -1 turns clockwise (a Pin whose F and M
// frames are both flipped about x), and a joint's offset rotates its F frame about z. So
// Simbody's q, u, M, C and G are directly those of the description, with no map.
//
// A joint with a rotor (its drive's rotor_inertia, robot_description.hpp) gets one more body: the
// rotor, inertia J about its axis and centred on it, on a Pin to Ground, held at rotor angle =
// gear_ratio * q_i by a holonomic constraint (one for all rotors). Its kinetic energy is exactly
// 1/2 gear_ratio^2 J qdot_i^2, the armature of the closed form (docs/model.md, "Drives"), its
// gravity nothing. Its angle and rate are state entries after the robot's n: q(), qdot(), setQ(),
// setQdot() and the M, C, G below speak of the robot's n coordinates only (the rotors follow).
//
// The joint torque tau (n entries, tau_0 the unactuated contact) is a discrete state variable
// held constant over an integration interval: a zero-order hold, and a change of it correctly
// invalidates Simbody's cached dynamics.
#pragma once

#include "biped/dynamics/biped_dynamics.hpp"
#include "biped/model/types.hpp"

#include <Simbody.h>

#include <array>
#include <memory>
#include <vector>

namespace biped {

class ActualPlantForce;

class SimbodyBiped {
 public:
  // Actual: the plant force follows `levels` (alpha = beta = 0: the nominal robot with torque
  // input). None: the nominal robot under gravity alone, for reference measurements.
  enum class PlantForce { Actual, None };
  SimbodyBiped(std::shared_ptr<const RobotModel> model, Stance stance, UncertaintyLevels levels,
               PlantForce plant_force = PlantForce::Actual);
  // The same over a model of its own (tests, reference measurements).
  SimbodyBiped(const RobotDescription& robot, Stance stance, UncertaintyLevels levels,
               PlantForce plant_force = PlantForce::Actual);
  SimbodyBiped(const SimbodyBiped&) = delete;
  SimbodyBiped& operator=(const SimbodyBiped&) = delete;

  SimTK::MultibodySystem& system() { return system_; }
  const SimTK::MultibodySystem& system() const { return system_; }
  const SimTK::SimbodyMatterSubsystem& matter() const { return matter_; }
  const BipedDynamics& dynamics() const { return *dynamics_; }
  Stance stance() const { return dynamics_->stance(); }

  // A state with topology realized and q, qdot, t set (model stage).
  SimTK::State makeState(const VectorN& q, const VectorN& qdot, double t = 0.0) const;
  // The robot's coordinates; setting them sets the rotors' too (on their constraints).
  void setQ(SimTK::State& s, const VectorN& q) const;
  void setQdot(SimTK::State& s, const VectorN& qdot) const;
  VectorN q(const SimTK::State& s) const;
  VectorN qdot(const SimTK::State& s) const;

  void setTorque(SimTK::State& s, const VectorN& tau) const;  // requires PlantForce::Actual
  VectorN torque(const SimTK::State& s) const;
  // The last unphysical-model error the plant force met (empty: none), see ActualPlantForce.
  std::string lastPlantError() const;

  // Simbody's own nominal terms (no custom force involved), to cross-check the closed form, in the
  // robot's coordinates: with rotors, u = P qdot (P: the identity and the gear ratios), so
  // M = P^T M_u P, C = P^T C_u, G = P^T G_u from Simbody's terms M_u, C_u, G_u of every body.
  MatrixN massMatrix(const SimTK::State& s) const;       // realize(Position) first
  VectorN coriolis(const SimTK::State& s) const;         // realize(Velocity) first
  VectorN gravity(const SimTK::State& s) const;          // realize(Position) first
  // Generalized accelerations with every force, the actual plant included.
  VectorN accelerations(const SimTK::State& s) const;    // realizes Acceleration
  double kineticEnergy(const SimTK::State& s) const;     // the rotors' included; realize(Velocity) first
  double potentialEnergy(const SimTK::State& s) const;   // gravity only; realize(Position) first

 private:
  // A rotor's place in the state and the joint it turns with (tree coordinate).
  struct Rotor {
    int joint = 0;
    double gear_ratio = 1.0;
    SimTK::MobilizedBodyIndex body;
    SimTK::QIndex q;  // known from the model stage on
    SimTK::UIndex u;
  };
  void addRotors(const ChainModel& chain);
  // P^T x of a vector of all mobilities (the robot's then the rotors').
  VectorN toCoordinates(const SimTK::Vector& mobilities) const;

  SimTK::MultibodySystem system_;
  SimTK::SimbodyMatterSubsystem matter_;
  SimTK::GeneralForceSubsystem forces_;
  std::unique_ptr<SimTK::Force::Gravity> gravity_;
  std::unique_ptr<BipedDynamics> dynamics_;
  std::array<SimTK::MobilizedBodyIndex, kMaxDof> bodies_{};
  std::vector<Rotor> rotors_;
  const ActualPlantForce* plant_ = nullptr;  // owned by the force subsystem
  SimTK::State default_state_;
};

}  // namespace biped

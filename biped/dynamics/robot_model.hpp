// The robot as a constant model: its description and everything derived from it that no run
// changes, built once and shared read-only by every run and thread (std::shared_ptr<const
// RobotModel>), in the manner of Pinocchio's Model beside its Data. For each stance: the tree read
// from that leg's contact (chain_geometry.hpp), the nominal mass distribution, the distribution of
// a unit mass on each link alone (which the actual plant's time-varying masses combine) and the
// nominal joint friction.
//
// What a run adds lives elsewhere: the uncertainty level and its actual-plant caches in
// BipedDynamics (biped_dynamics.hpp), the state and integrator buffers in the plants, the stance
// of the moment in the closed loop.
#pragma once

#include "biped/dynamics/planar_dynamics.hpp"
#include "biped/model/chain_geometry.hpp"
#include "biped/model/robot_description.hpp"

#include <array>
#include <memory>

namespace biped {

// Joint friction in tree order: F_j = viscous_j qdot_j + coulomb_j tanh(qdot_j / coulomb_velocity).
// The ground's force on the stance contact (N, world x forward, y up) as an affine function of
// the joint accelerations at one state: F = f + J qdd (the rate of the total linear momentum
// plus the weight; masses constant over the instant).
struct ContactForceMap {
  Eigen::Vector2d f = Eigen::Vector2d::Zero();
  Eigen::Matrix<double, 2, Eigen::Dynamic, Eigen::ColMajor, 2, kMaxDof> J;
};

// The joints' friction coefficients, in the tree's joint order; fixed once made, so that
// frictionless() always describes them.
class JointFriction {
 public:
  JointFriction() = default;
  JointFriction(VectorN viscous_Nms, VectorN coulomb_Nm);
  const VectorN& viscous_Nms() const { return viscous_Nms_; }
  const VectorN& coulomb_Nm() const { return coulomb_Nm_; }
  // Every coefficient zero (Table 1's robot, RABBIT): the torque is exactly +0 at any finite rate,
  // so it is not evaluated, and a sum that would subtract it leaves it out (x - 0 = x, to the bit).
  bool frictionless() const { return frictionless_; }

 private:
  VectorN viscous_Nms_;
  VectorN coulomb_Nm_;
  bool frictionless_ = true;
};
VectorN jointFrictionTorque(const JointFriction& friction, double coulomb_velocity_radps, const VectorN& qdot);

// One stance's constant data.
struct StanceModel {
  ChainModel chain;
  MassDistribution nominal_distribution;            // of chain.mass_nominal_kg
  std::array<MassDistribution, kMaxDof> link_unit;  // a unit mass on tree link p alone
  JointFriction nominal_friction;
};

class RobotModel {
 public:
  // Throws RobotFileError when the legs are not mirror images (buildChainModel).
  explicit RobotModel(RobotDescription description);
  static std::shared_ptr<const RobotModel> make(RobotDescription description);

  const RobotDescription& description() const { return description_; }
  int dof() const { return description_.dof(); }
  const StanceModel& stance(Stance s) const { return stances_[s == Stance::Right ? 0 : 1]; }
  const ChainModel& chain(Stance s) const { return stance(s).chain; }

  // The nominal M, C, G, F of the stance's tree at (q, qdot).
  void nominalTerms(Stance s, const VectorN& q, const VectorN& qdot, DynamicsTerms& out) const;
  void nominalTerms(Stance s, const AngleTrig& trig, const VectorN& qdot, DynamicsTerms& out) const;
  // The nominal masses' ground force on the stance contact at (q, qdot), as a map of qdd.
  void nominalContactForceMap(Stance s, const VectorN& q, const VectorN& qdot, ContactForceMap& out) const;

 private:
  RobotDescription description_;
  std::array<StanceModel, 2> stances_;
};

}  // namespace biped

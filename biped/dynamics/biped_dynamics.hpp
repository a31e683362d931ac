// The one dynamics interface the rest of the project uses: the nominal model M, C, G, F that a
// controller is allowed to know, the actual plant Mbar, Cbar, Gbar, Fbar and disturbance tau_d
// at time t, the lumped uncertainty Pi and Gamma = -M^{-1} Pi of eq. (1) and (11) of the paper,
// forward kinematics and energies. Constant model data (robot, chain) and no Simbody: a
// controller sees the robot only through this class.
//
// The uncertainty level alpha scales every deviation of the actual model from the nominal one
// (link masses, friction); beta scales the disturbance. alpha = beta = 0 is the nominal plant,
// alpha = beta = 1 the paper's.
#pragma once

#include "biped/model/chain_geometry.hpp"
#include "biped/dynamics/planar_dynamics.hpp"
#include "biped/model/robot_description.hpp"

#include <array>
#include <cstdint>
#include <stdexcept>

namespace biped {

struct UncertaintyLevels {
  double alpha = 1.0;  // model deviation scale (0: nominal, 1: Table 1 actual)
  double beta = 1.0;   // disturbance scale
};

// An actual model that must not be integrated: negative mass (without a policy), or an actual
// inertia matrix that is not positive definite. what() names the link or matrix, time and value.
class UnphysicalModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ActualMasses {
  VectorN kg;                      // tree order
  std::uint16_t clamped_mask = 0;  // bit p set: chain link p was clamped to the floor
};

// What of the actual plant depends on time alone, at one instant: an integrator evaluates it
// once per distinct stage time and reuses it (RK4's two midpoint stages share one).
struct ActualInstant {
  double t = 0.0;
  ActualMasses masses;
  MassDistribution distribution;             // of masses.kg
  VectorN disturbance_Nm;  // beta * tau_d(t), tree joints
  VectorN mass_rate_kgps;  // d masses.kg / dt; zero unless robot().mass_rate_term
};

// Pi = Mbar qdd_a + Cbar + Gbar + Fbar + tau_d - (M qdd_a + C + G + F) evaluated at the actual
// acceleration qdd_a, i.e. exactly the term that turns the nominal equation into the actual one.
struct UncertaintyTerms {
  VectorN Pi;
  VectorN Gamma;  // -M^{-1} Pi
  VectorN qdd_actual;
};

// Joint friction in tree order: F_j = viscous_j qdot_j + coulomb_j tanh(qdot_j / coulomb_velocity).
struct JointFriction {
  VectorN viscous_Nms;
  VectorN coulomb_Nm;
};

class BipedDynamics {
 public:
  BipedDynamics(RobotDescription robot, Stance stance, UncertaintyLevels levels);

  void setStance(Stance stance);
  Stance stance() const { return chain_.stance; }
  int dof() const { return chain_.n; }
  const ChainModel& chain() const { return chain_; }
  const RobotDescription& robot() const { return robot_; }
  const UncertaintyLevels& levels() const { return levels_; }

  // Nominal model (what a controller may use).
  void nominal(const VectorN& q, const VectorN& qdot, DynamicsTerms& out) const;

  VectorN nominalFriction(const VectorN& qdot) const { return friction(friction_nominal_, qdot); }

  // Actual plant at time t. Throws UnphysicalModelError per the robot's mass policy.
  ActualMasses actualMasses(double t) const;
  // Cbar includes massRateTerm when robot().mass_rate_term.
  void actual(double t, const VectorN& q, const VectorN& qdot, DynamicsTerms& out) const;
  // d/dt of the actual masses at t (tree order, kg/s): alpha times the mass expressions'
  // derivatives (TimeExpression::derivative), zero for a clamped link (held at the floor).
  VectorN actualMassRates(double t, const ActualMasses& masses) const;
  // (partial Mbar / partial t) qdot at t, the plant's mass-rate term, when robot().mass_rate_term;
  // else zero. Throws UnphysicalModelError per the mass policy, like actualMasses.
  VectorN massRateTerm(double t, const VectorN& q, const VectorN& qdot) const;
  VectorN disturbance(double t) const;  // beta * tau_d(t), chain joints
  // Throws UnphysicalModelError per the mass policy, like actualMasses.
  ActualInstant actualInstant(double t) const;
  // The same into `out`, reusing its storage (the integrator's per-stage form: no copies).
  void actualInstant(double t, ActualInstant& out) const;
  // The plant alone: qdd of Mbar qdd = tau - Cbar - Gbar - Fbar - tau_d (no nominal terms, for
  // integrators). Throws UnphysicalModelError when Mbar is not positive definite.
  void actualAcceleration(const ActualInstant& at, const VectorN& q, const VectorN& qdot, const VectorN& tau,
                          VectorN& qdd) const;
  // The actual forward dynamics and the uncertainty for torque tau. Throws UnphysicalModelError
  // when Mbar is not positive definite.
  void uncertainty(double t, const VectorN& q, const VectorN& qdot, const VectorN& tau, UncertaintyTerms& out) const;
  // The same terms given the actual acceleration qdd_actual at (q, qdot) with torque tau (from
  // the plant, which computes it anyway): by the nominal equation with Pi,
  // Gamma = qdd_actual - M^{-1} (tau - C - G - F) and Pi = -M Gamma; nominal terms only.
  void uncertaintyFromAcceleration(const VectorN& q, const VectorN& qdot, const VectorN& tau,
                                   const VectorN& qdd_actual, UncertaintyTerms& out) const;

  Posture posture(const VectorN& q, PostureParts parts = PostureParts::All) const {
    return forwardKinematics(chain_, q, parts);
  }
  double kineticEnergy(const VectorN& q, const VectorN& qdot) const;
  double potentialEnergy(const VectorN& q) const;  // zero at y = 0

 private:
  VectorN friction(const JointFriction& fc, const VectorN& qdot) const;
  // The physical joints' friction in this stance's tree order; actual at level alpha.
  void cacheFriction();
  // Throws UnphysicalModelError naming t and Mbar's smallest eigenvalue.
  [[noreturn]] void throwIndefinite(double t, const MatrixN& m_bar) const;

  RobotDescription robot_;
  ChainModel chain_;
  UncertaintyLevels levels_;
  JointFriction friction_nominal_;
  JointFriction friction_actual_;
  // What depends on chain_: the nominal distribution, and the base of the actual one, which
  // actualInstant updates by one rank-one term per link whose mass differs from the base's.
  void cacheMassDistributions();

  MassDistribution nominal_distribution_;  // of chain_'s nominal masses
  // Base: the actual masses of the links with a constant mass expression (when physical), the
  // nominal ones of the others, so that only the time-varying links need a term.
  VectorN base_masses_kg_;
  MassDistribution base_distribution_;
  // The distribution of a unit mass on link p alone: K, S, h, h~ are linear in the masses, so an
  // instant adds delta_p times it for every link off the base.
  std::array<MassDistribution, kMaxDof> link_unit_{};
};

}  // namespace biped

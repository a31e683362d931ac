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
  Vector9 kg = Vector9::Zero();   // chain order
  std::uint16_t clamped_mask = 0;  // bit p set: chain link p was clamped to the floor
};

// What of the actual plant depends on time alone, at one instant: an integrator evaluates it
// once per distinct stage time and reuses it (RK4's two midpoint stages share one).
struct ActualInstant {
  double t = 0.0;
  ActualMasses masses;
  MassDistribution distribution;             // of masses.kg
  Vector9 disturbance_Nm = Vector9::Zero();  // beta * tau_d(t), chain joints
  Vector9 mass_rate_kgps = Vector9::Zero();  // d masses.kg / dt; zero unless robot().mass_rate_term
};

// Pi = Mbar qdd_a + Cbar + Gbar + Fbar + tau_d - (M qdd_a + C + G + F) evaluated at the actual
// acceleration qdd_a, i.e. exactly the term that turns the nominal equation into the actual one.
struct UncertaintyTerms {
  Vector9 Pi = Vector9::Zero();
  Vector9 Gamma = Vector9::Zero();   // -M^{-1} Pi
  Vector9 qdd_actual = Vector9::Zero();
};

class BipedDynamics {
 public:
  BipedDynamics(RobotDescription robot, Stance stance, UncertaintyLevels levels);

  void setStance(Stance stance);
  Stance stance() const { return chain_.stance; }
  const ChainModel& chain() const { return chain_; }
  const RobotDescription& robot() const { return robot_; }
  const UncertaintyLevels& levels() const { return levels_; }

  // Nominal model (what a controller may use).
  void nominal(const Vector9& q, const Vector9& qdot, DynamicsTerms& out) const;

  Vector9 nominalFriction(const Vector9& qdot) const { return friction(robot_.friction_nominal, qdot); }

  // Actual plant at time t. Throws UnphysicalModelError per the robot's mass policy.
  ActualMasses actualMasses(double t) const;
  // Cbar includes massRateTerm when robot().mass_rate_term.
  void actual(double t, const Vector9& q, const Vector9& qdot, DynamicsTerms& out) const;
  // d/dt of the actual masses at t (chain order, kg/s): alpha times the mass expressions'
  // derivatives (TimeExpression::derivative), zero for a clamped link (held at the floor).
  Vector9 actualMassRates(double t, const ActualMasses& masses) const;
  // (partial Mbar / partial t) qdot at t, the plant's mass-rate term, when robot().mass_rate_term;
  // else zero. Throws UnphysicalModelError per the mass policy, like actualMasses.
  Vector9 massRateTerm(double t, const Vector9& q, const Vector9& qdot) const;
  Vector9 disturbance(double t) const;  // beta * tau_d(t), chain joints
  // Throws UnphysicalModelError per the mass policy, like actualMasses.
  ActualInstant actualInstant(double t) const;
  // The plant alone: qdd of Mbar qdd = tau - Cbar - Gbar - Fbar - tau_d (no nominal terms, for
  // integrators). Throws UnphysicalModelError when Mbar is not positive definite.
  void actualAcceleration(const ActualInstant& at, const Vector9& q, const Vector9& qdot, const Vector9& tau,
                          Vector9& qdd) const;
  // The actual forward dynamics and the uncertainty for torque tau. Throws UnphysicalModelError
  // when Mbar is not positive definite.
  void uncertainty(double t, const Vector9& q, const Vector9& qdot, const Vector9& tau, UncertaintyTerms& out) const;
  // The same terms given the actual acceleration qdd_actual at (q, qdot) with torque tau (from
  // the plant, which computes it anyway): by the nominal equation with Pi,
  // Gamma = qdd_actual - M^{-1} (tau - C - G - F) and Pi = -M Gamma; nominal terms only.
  void uncertaintyFromAcceleration(const Vector9& q, const Vector9& qdot, const Vector9& tau,
                                   const Vector9& qdd_actual, UncertaintyTerms& out) const;

  Posture posture(const Vector9& q) const { return forwardKinematics(chain_, q); }
  double kineticEnergy(const Vector9& q, const Vector9& qdot) const;
  double potentialEnergy(const Vector9& q) const;  // zero at y = 0

 private:
  Vector9 friction(const FrictionCoefficients& fc, const Vector9& qdot) const;
  FrictionCoefficients actualFriction() const;
  // Throws UnphysicalModelError naming t and Mbar's smallest eigenvalue.
  [[noreturn]] void throwIndefinite(double t, const Matrix9& m_bar) const;

  RobotDescription robot_;
  ChainModel chain_;
  UncertaintyLevels levels_;
  FrictionCoefficients friction_actual_;  // at level alpha
  // What depends on chain_: the nominal distribution, and the base of the actual one, which
  // actualInstant updates by one rank-one term per link whose mass differs from the base's.
  void cacheMassDistributions();

  MassDistribution nominal_distribution_;  // of chain_'s nominal masses
  // Base: the actual masses of the links with a constant mass expression (when physical), the
  // nominal ones of the others, so that only the time-varying links need a term.
  Vector9 base_masses_kg_ = Vector9::Zero();
  MassDistribution base_distribution_;
  std::array<Matrix9, kLinks> link_outer_{};  // com_coeff.row(p)^T com_coeff.row(p)
};

}  // namespace biped

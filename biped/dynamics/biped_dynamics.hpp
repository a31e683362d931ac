// The one dynamics interface the rest of the project uses for one stance at one uncertainty
// level: the nominal model M, C, G, F that a controller is allowed to know, the actual plant
// Mbar, Cbar, Gbar, Fbar and disturbance tau_d at time t, the lumped uncertainty Pi and
// Gamma = -M^{-1} Pi of eq. (1) and (11) of the paper, forward kinematics and energies. No
// Simbody.
//
// It is per-run data over a constant model: the robot, both stances' trees and the nominal
// distributions are the shared RobotModel (robot_model.hpp); what this object adds is the stance
// it reads, the level, the actual plant's caches for that level and its own copies of the actual
// model's functions of time (a muParser evaluation writes its variable and stack, so the shared
// description's expressions are never evaluated: runs on several threads share one model). A plant
// holds one per stance; constructing one costs a few mass distributions and the parsing of the
// time-varying expressions, not a robot.
//
// The uncertainty level alpha scales every deviation of the actual model from the nominal one
// (link masses, friction); beta scales the disturbance. alpha = beta = 0 is the nominal plant,
// alpha = beta = 1 the paper's. A level of 0 folds its terms: at alpha = 0 the mass expressions
// and at beta = 0 the disturbance expressions are not evaluated (the result is the same: the
// level multiplies them), so the nominal plant costs no expression evaluation per step.
#pragma once

#include "biped/dynamics/nominal_model.hpp"
#include "biped/dynamics/robot_model.hpp"

#include <array>
#include <cstdint>
#include <stdexcept>
#include <vector>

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

class BipedDynamics;

// What of the actual plant depends on time alone, at one instant: an integrator evaluates it
// once per distinct stage time and reuses it (RK4's two midpoint stages share one).
struct ActualInstant {
  double t = 0.0;
  ActualMasses masses;
  MassDistribution distribution;             // of masses.kg
  // The dynamics whose base distribution `distribution` is (no link off its base mass), or null.
  const BipedDynamics* distribution_base_of = nullptr;
  VectorN disturbance_Nm;  // beta * tau_d(t), tree joints
  VectorN mass_rate_kgps;  // d masses.kg / dt; zero unless robot().mass_rate_term
};

// What a caller may already have at a state (q, qdot) of one stance, for the plant to reuse
// rather than compute again (null: not known): the trigonometry of q's absolute angles
// (absoluteAngleTrig) and the nominal terms there (BipedDynamics::nominal).
struct KnownAtState {
  const AngleTrig* trig = nullptr;
  const DynamicsTerms* nominal = nullptr;
};

// Pi = Mbar qdd_a + Cbar + Gbar + Fbar + tau_d - (M qdd_a + C + G + F) evaluated at the actual
// acceleration qdd_a, i.e. exactly the term that turns the nominal equation into the actual one.
struct UncertaintyTerms {
  VectorN Pi;
  VectorN Gamma;  // -M^{-1} Pi
  VectorN qdd_actual;
};

class BipedDynamics {
 public:
  BipedDynamics(std::shared_ptr<const RobotModel> model, Stance stance, UncertaintyLevels levels);
  // The same over a model of its own (tests, one-off evaluations).
  BipedDynamics(const RobotDescription& robot, Stance stance, UncertaintyLevels levels);

  Stance stance() const { return stance_; }
  int dof() const { return chain().n; }
  const ChainModel& chain() const { return stance_model_->chain; }
  const RobotDescription& robot() const { return model_->description(); }
  const std::shared_ptr<const RobotModel>& model() const { return model_; }
  const UncertaintyLevels& levels() const { return levels_; }

  // Nominal model (what a controller may use), and the interface a controller and a gait get of it.
  void nominal(const VectorN& q, const VectorN& qdot, DynamicsTerms& out) const {
    model_->nominalTerms(stance_, q, qdot, out);
  }
  // The same at the configuration whose absolute angles' trigonometry is `trig` (the same bits).
  void nominal(const AngleTrig& trig, const VectorN& qdot, DynamicsTerms& out) const {
    model_->nominalTerms(stance_, trig, qdot, out);
  }
  NominalModel nominalModel(StanceToe stance_toe = StanceToe::Passive) const {
    return NominalModel(model_, stance_, stance_toe);
  }

  VectorN nominalFriction(const VectorN& qdot) const { return friction(stance_model_->nominal_friction, qdot); }

  // Actual plant at time t. Throws UnphysicalModelError per the robot's mass policy. Masses that
  // do not depend on time (alpha = 0, or constant expressions) are evaluated once.
  ActualMasses actualMasses(double t) const {
    return constant_masses_valid_ ? constant_masses_ : evaluateActualMasses(t);
  }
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
  // integrators). Throws UnphysicalModelError when Mbar is not positive definite. `known`: what a
  // caller that has it passes for this q and qdot (the same bits either way).
  void actualAcceleration(const ActualInstant& at, const VectorN& q, const VectorN& qdot, const VectorN& tau,
                          VectorN& qdd, KnownAtState known = {}) const;
  // The actual M, C, G and F are the nominal ones to the bit at every instant: constant actual
  // masses equal to the nominal (alpha = 0 among them), the same friction, no mass-rate term.
  bool actualTermsAreNominal() const { return actual_terms_are_nominal_; }
  // The actual forward dynamics and the uncertainty for torque tau. Throws UnphysicalModelError
  // when Mbar is not positive definite.
  void uncertainty(double t, const VectorN& q, const VectorN& qdot, const VectorN& tau, UncertaintyTerms& out) const;
  // The same terms given the actual acceleration qdd_actual at (q, qdot) with torque tau (from
  // the plant, which computes it anyway): by the nominal equation with Pi,
  // Gamma = qdd_actual - M^{-1} (tau - C - G - F) and Pi = -M Gamma; nominal terms only, given
  // (`nominal`, at the same state: the closed loop evaluates them once per sample) or evaluated.
  void uncertaintyFromAcceleration(const DynamicsTerms& nominal, const VectorN& tau, const VectorN& qdd_actual,
                                   UncertaintyTerms& out) const;
  void uncertaintyFromAcceleration(const VectorN& q, const VectorN& qdot, const VectorN& tau,
                                   const VectorN& qdd_actual, UncertaintyTerms& out) const;

  // The ground's force on the stance contact (N, world x forward, y up) of the actual plant at
  // (q, qdot) accelerating at qdd with the actual masses `masses`: the rate of the total linear
  // momentum plus the weight, F = sum_i m_i a_com_i + m g y^. The masses are taken as constant over
  // the instant: with time-varying masses the momentum's rate would also carry
  // sum_i (dm_i/dt) v_com_i, which is not included (nor is it in the paper's plant equation unless
  // robot().mass_rate_term). `scratch` keeps the centre-of-mass part of the masses' distribution
  // (h = A^T m, h~ = B^T m: all the force needs) for the masses it was made for, so nothing is
  // allocated and constant masses cost it once.
  struct ContactScratch {
    const ChainModel* chain = nullptr;  // the tree and masses `com` was made for
    VectorN masses_kg;
    MassDistribution com;               // h and h~ of masses_kg on chain
  };
  Point2 contactForce(const ActualMasses& masses, const VectorN& q, const VectorN& qdot, const VectorN& qdd,
                      ContactScratch& scratch) const;
  Point2 contactForce(const ActualMasses& masses, const AngleTrig& trig, const VectorN& qdot, const VectorN& qdd,
                      ContactScratch& scratch) const;

  Posture posture(const VectorN& q, PostureParts parts = PostureParts::All) const {
    return forwardKinematics(chain(), q, parts);
  }
  Posture posture(const AngleTrig& trig, PostureParts parts = PostureParts::All) const {
    return forwardKinematics(chain(), trig, parts);
  }
  double kineticEnergy(const VectorN& q, const VectorN& qdot) const;
  double potentialEnergy(const VectorN& q) const;  // zero at y = 0

 private:
  VectorN friction(const JointFriction& fc, const VectorN& qdot) const {
    return jointFrictionTorque(fc, robot().coulomb_velocity_radps, qdot);
  }
  // The physical joints' actual friction in this stance's tree order, at level alpha.
  void cacheActualFriction();
  // The base of the actual mass distribution, which actualInstant updates by one rank-one term
  // (StanceModel::link_unit) per link whose mass differs from the base's.
  void cacheBaseDistribution();
  ActualMasses evaluateActualMasses(double t) const;
  // The masses when they do not depend on time and are physical (else actualMasses evaluates,
  // and throws, at each t).
  void cacheConstantMasses();
  // Throws UnphysicalModelError naming t and Mbar's smallest eigenvalue.
  [[noreturn]] void throwIndefinite(double t, const MatrixN& m_bar) const;

  std::shared_ptr<const RobotModel> model_;
  Stance stance_;
  const StanceModel* stance_model_;  // inside *model_
  UncertaintyLevels levels_;
  // This object's copies of the actual masses (tree order) and the disturbance (joint order).
  std::vector<TimeExpression> actual_mass_kg_;
  std::vector<TimeExpression> disturbance_Nm_;
  JointFriction friction_actual_;
  // Base: the actual masses of the links with a constant mass expression (when physical), the
  // nominal ones of the others, so that only the time-varying links need a term.
  VectorN base_masses_kg_;
  MassDistribution base_distribution_;
  ActualMasses constant_masses_;
  bool constant_masses_valid_ = false;
  bool actual_terms_are_nominal_ = false;
};

}  // namespace biped

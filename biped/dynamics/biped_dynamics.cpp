#include "biped/dynamics/biped_dynamics.hpp"

#include "biped/dynamics/generic_scalar_dynamics.hpp"
#include "biped/model/fixed_cholesky.hpp"
#include "biped/model/fixed_size.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace biped {

namespace {

// x = M^{-1} b by Cholesky at the compile-time size of M (fixed_size.hpp; Eigen's LLT to the
// bit, fixed_cholesky.hpp); false if M is not positive definite.
bool solvePositiveDefinite(const MatrixN& m, const VectorN& b, VectorN& x) {
  return dispatchSize(static_cast<int>(m.rows()), [&](auto size) {
    constexpr int N = decltype(size)::value;
    FixedCholesky<N> cholesky;
    if (!cholesky.compute(fixedView<N>(m))) return false;
    cholesky.solve(fixedView<N>(b), x);
    return true;
  });
}

// m v at the compile-time size of m.
VectorN times(const MatrixN& m, const VectorN& v) {
  return dispatchSize(static_cast<int>(m.rows()), [&](auto size) {
    constexpr int N = decltype(size)::value;
    return VectorN(VecT<N>(fixedView<N>(m).lazyProduct(fixedView<N>(v))));
  });
}

}  // namespace

BipedDynamics::BipedDynamics(std::shared_ptr<const RobotModel> model, Stance stance, UncertaintyLevels levels)
    : model_(std::move(model)), stance_(stance), stance_model_(&model_->stance(stance)), levels_(levels) {
  const RobotDescription& robot = model_->description();
  for (int p = 0; p < chain().n; ++p) actual_mass_kg_.push_back(robot.links[chain().physical_link[p]].mass_actual_kg);
  for (const JointData& joint : robot.joints) disturbance_Nm_.push_back(joint.disturbance_Nm);
  cacheActualFriction();
  cacheBaseDistribution();
  cacheConstantMasses();
  const JointFriction& nominal_friction = stance_model_->nominal_friction;
  actual_terms_are_nominal_ = constant_masses_valid_ && constant_masses_.kg == chain().mass_nominal_kg &&
                              base_masses_kg_ == chain().mass_nominal_kg && !robot.mass_rate_term &&
                              friction_actual_.viscous_Nms() == nominal_friction.viscous_Nms() &&
                              friction_actual_.coulomb_Nm() == nominal_friction.coulomb_Nm();
}

void BipedDynamics::cacheConstantMasses() {
  const bool constant = levels_.alpha == 0.0 || std::all_of(actual_mass_kg_.begin(), actual_mass_kg_.end(),
                                                  [](const TimeExpression& e) { return e.isConstant(); });
  if (!constant) return;
  try {
    constant_masses_ = evaluateActualMasses(0.0);
    constant_masses_valid_ = true;
  } catch (const UnphysicalModelError&) {
    // Left to each evaluation, which names its time.
  }
}

BipedDynamics::BipedDynamics(const RobotDescription& robot, Stance stance, UncertaintyLevels levels)
    : BipedDynamics(RobotModel::make(robot), stance, levels) {}

void BipedDynamics::cacheBaseDistribution() {
  const ChainModel& chain = this->chain();
  const RobotDescription& robot = this->robot();
  base_masses_kg_ = VectorN::Zero(chain.n);
  for (int p = 0; p < chain.n; ++p) {
    const LinkData& l = robot.links[chain.physical_link[p]];
    double v = l.mass_nominal_kg;
    if (l.mass_actual_kg.isConstant()) {
      v = l.mass_nominal_kg + levels_.alpha * (l.mass_actual_kg(0.0) - l.mass_nominal_kg);
      if (robot.mass_policy == MassPolicy::Clamp && v < robot.mass_floor_kg) v = robot.mass_floor_kg;
      if (!std::isfinite(v) || v < 0.0) v = l.mass_nominal_kg;  // actualMasses throws for it
    }
    base_masses_kg_[p] = v;
  }
  base_distribution_ = massDistribution(chain, base_masses_kg_);
}

void BipedDynamics::cacheActualFriction() {
  const ChainModel& chain = this->chain();
  const int n = chain.n;
  VectorN viscous = VectorN::Zero(n), coulomb = VectorN::Zero(n);
  for (int j = 0; j < n; ++j) {
    const JointData& joint = robot().joints[chain.physical_joint[j]];
    viscous[j] = joint.viscous_nominal_Nms + levels_.alpha * (joint.viscous_actual_Nms - joint.viscous_nominal_Nms);
    coulomb[j] = joint.coulomb_nominal_Nm + levels_.alpha * (joint.coulomb_actual_Nm - joint.coulomb_nominal_Nm);
  }
  friction_actual_ = JointFriction(viscous, coulomb);
}

ActualMasses BipedDynamics::evaluateActualMasses(double t) const {
  ActualMasses m;
  m.kg = VectorN::Zero(chain().n);
  for (int p = 0; p < chain().n; ++p) {
    const int link = chain().physical_link[p];
    const LinkData& l = robot().links[link];
    // alpha = 0 is the nominal model: its expressions are not evaluated (a constant folded).
    const double actual = levels_.alpha == 0.0 ? l.mass_nominal_kg : actual_mass_kg_[p](t);
    double v = l.mass_nominal_kg + levels_.alpha * (actual - l.mass_nominal_kg);
    if (!std::isfinite(v) || v < 0.0) {
      if (!std::isfinite(v)) {  // no policy applies: clamping a NaN or an infinity would hide the model's error
        std::ostringstream os;
        os.precision(6);
        os << "actual mass of link " << l.name << " (link " << link + 1 << " of " << robot().name << ") is " << v
           << " kg at t = " << t << " s (alpha = " << levels_.alpha << ", mass_actual = \"" << l.mass_actual_kg.text()
           << "\" is " << actual << "): not a finite number; mass_actual must be finite at every time of the run "
              "(mass_policy \"" << toString(robot().mass_policy) << "\" applies to negative masses only)";
        throw UnphysicalModelError(os.str());
      }
      if (robot().mass_policy == MassPolicy::Error) {
        std::ostringstream os;
        os.precision(6);
        os << "actual mass of link " << l.name << " (link " << link + 1 << " of " << robot().name << ") is " << v << " kg at t = " << t
           << " s (alpha = " << levels_.alpha << ", mass_actual = \"" << l.mass_actual_kg.text()
           << "\"): a negative mass is unphysical; set actual_model.mass_policy = \"clamp\" to clamp masses to "
              "actual_model.mass_floor";
        throw UnphysicalModelError(os.str());
      }
    }
    if (robot().mass_policy == MassPolicy::Clamp && v < robot().mass_floor_kg) {
      v = robot().mass_floor_kg;
      m.clamped_mask |= static_cast<std::uint16_t>(1u << p);
    }
    m.kg[p] = v;
  }
  return m;
}

void BipedDynamics::actual(double t, const VectorN& q, const VectorN& qdot, DynamicsTerms& out) const {
  const ActualMasses masses = actualMasses(t);
  computeChainDynamics(chain(), masses.kg, robot().gravity_mps2, q, qdot, out);
  if (robot().mass_rate_term) out.C += chainMassRateTerm(chain(), actualMassRates(t, masses), q, qdot);
  out.F = friction(friction_actual_, qdot);
}

VectorN BipedDynamics::actualMassRates(double t, const ActualMasses& masses) const {
  VectorN rates = VectorN::Zero(chain().n);
  for (int p = 0; p < chain().n; ++p) {
    const LinkData& l = robot().links[chain().physical_link[p]];
    if (levels_.alpha == 0.0 || l.mass_actual_kg.isConstant() || (masses.clamped_mask >> p) & 1u) continue;
    rates[p] = levels_.alpha * actual_mass_kg_[p].derivative(t);
    if (!std::isfinite(rates[p])) {
      std::ostringstream os;
      os << "actual mass rate of link " << l.name << " (link " << chain().physical_link[p] + 1 << " of " << robot().name << ") is " << rates[p]
         << " kg/s at t = " << t << " s (mass_actual = \"" << l.mass_actual_kg.text()
         << "\"): the mass-rate term needs an expression differentiable there";
      throw UnphysicalModelError(os.str());
    }
  }
  return rates;
}

VectorN BipedDynamics::massRateTerm(double t, const VectorN& q, const VectorN& qdot) const {
  if (!robot().mass_rate_term) return VectorN::Zero(chain().n);
  return chainMassRateTerm(chain(), actualMassRates(t, actualMasses(t)), q, qdot);
}

VectorN BipedDynamics::disturbance(double t) const {
  VectorN d = VectorN::Zero(chain().n);
  if (levels_.beta == 0.0) return d;  // no disturbance: its expressions are not evaluated
  for (int j = 0; j < chain().n; ++j) d[j] = levels_.beta * disturbance_Nm_[j](t);
  return d;
}

ActualInstant BipedDynamics::actualInstant(double t) const {
  ActualInstant a;
  actualInstant(t, a);
  return a;
}

void BipedDynamics::actualInstant(double t, ActualInstant& a) const {
  a.t = t;
  a.masses = actualMasses(t);
  // K and h are linear in the masses: the base plus a term per link off the base, i.e. the
  // time-varying ones (81 multiplications each instead of K's 729). An instant at the base (every
  // instant of a time-invariant actual model, alpha = 0 among them) keeps the copy it has.
  bool at_base = true;
  for (int p = 0; p < chain().n; ++p) at_base = at_base && a.masses.kg[p] == base_masses_kg_[p];
  if (!at_base || a.distribution_base_of != this) {
    a.distribution = base_distribution_;
    a.distribution_base_of = at_base ? this : nullptr;
    for (int p = 0; p < chain().n; ++p) {
      const double delta = a.masses.kg[p] - base_masses_kg_[p];
      if (delta == 0.0) continue;
      const MassDistribution& unit = stance_model_->link_unit[p];
      dispatchSize(chain().n, [&](auto size) {
        constexpr int N = decltype(size)::value;
        fixedView<N>(a.distribution.K) += delta * fixedView<N>(unit.K);
      });
      a.distribution.h += delta * unit.h;
      if (chain().has_across) {
        a.distribution.S += delta * unit.S;
        a.distribution.h_across += delta * unit.h_across;
      }
    }
  }
  a.disturbance_Nm = disturbance(t);
  a.mass_rate_kgps = robot().mass_rate_term ? actualMassRates(t, a.masses) : VectorN::Zero(chain().n);
}

void BipedDynamics::throwIndefinite(double t, const MatrixN& m_bar) const {
  const double lowest = Eigen::SelfAdjointEigenSolver<MatrixN>(m_bar, Eigen::EigenvaluesOnly).eigenvalues()[0];
  std::ostringstream os;
  os << "actual inertia matrix Mbar is not positive definite at t = " << t << " s (smallest eigenvalue " << lowest
     << " kg m^2, alpha = " << levels_.alpha << ")";
  throw UnphysicalModelError(os.str());
}

void BipedDynamics::actualAcceleration(const ActualInstant& at, const VectorN& q, const VectorN& qdot,
                                       const VectorN& tau, VectorN& qdd, KnownAtState known) const {
  // The nominal terms at this state are the actual ones when the actual model is the nominal: the
  // caller's (the closed loop's sample has them) are used rather than computed again.
  const bool nominal_known = known.nominal != nullptr && actual_terms_are_nominal_;
  // M, C and G are all written (F is not read): no zeroing first.
  DynamicsTerms computed;
  if (!nominal_known) {
    computed.M.resize(chain().n, chain().n);
    computed.C.resize(chain().n);
    computed.G.resize(chain().n);
    if (known.trig)
      computeChainDynamics(chain(), at.distribution, robot().gravity_mps2, *known.trig, qdot, computed);
    else
      computeChainDynamics(chain(), at.distribution, robot().gravity_mps2, q, qdot, computed);
    if (robot().mass_rate_term) computed.C += chainMassRateTerm(chain(), at.mass_rate_kgps, q, qdot);
  }
  const DynamicsTerms& act = nominal_known ? *known.nominal : computed;
  // tau - C - G - F - d, without the terms that are exactly zero (frictionless, beta = 0).
  VectorN rhs = tau - act.C - act.G;
  if (!friction_actual_.frictionless()) rhs -= nominal_known ? act.F : friction(friction_actual_, qdot);
  if (levels_.beta != 0.0) rhs -= at.disturbance_Nm;
  if (!solvePositiveDefinite(act.M, rhs, qdd)) throwIndefinite(at.t, act.M);
}

void BipedDynamics::uncertainty(double t, const VectorN& q, const VectorN& qdot, const VectorN& tau,
                                UncertaintyTerms& out) const {
  DynamicsTerms nom(chain().n), act(chain().n);
  nominal(q, qdot, nom);
  actual(t, q, qdot, act);
  // Written as differences so that alpha = beta = 0 gives Pi = 0 exactly, not up to round-off.
  const VectorN residual = tau - nom.C - nom.G - nom.F;
  const VectorN e = disturbance(t) + (act.C - nom.C) + (act.G - nom.G) + (act.F - nom.F);
  if (!solvePositiveDefinite(act.M, VectorN(residual - e), out.qdd_actual)) throwIndefinite(t, act.M);
  const MatrixN m_difference = act.M - nom.M;
  out.Pi = times(m_difference, out.qdd_actual);
  out.Pi += e;
  VectorN m_inverse_pi;
  solvePositiveDefinite(nom.M, out.Pi, m_inverse_pi);  // the nominal M is positive definite
  out.Gamma = -m_inverse_pi;
}

void BipedDynamics::uncertaintyFromAcceleration(const VectorN& q, const VectorN& qdot, const VectorN& tau,
                                                const VectorN& qdd_actual, UncertaintyTerms& out) const {
  DynamicsTerms nom(chain().n);
  nominal(q, qdot, nom);
  uncertaintyFromAcceleration(nom, tau, qdd_actual, out);
}

void BipedDynamics::uncertaintyFromAcceleration(const DynamicsTerms& nom, const VectorN& tau, const VectorN& qdd_actual,
                                                UncertaintyTerms& out) const {
  // As a difference of accelerations: with the nominal plant (alpha = beta = 0) both come from
  // the same factorization of the same right-hand side, so Gamma = 0 exactly; it is set so there.
  out.qdd_actual = qdd_actual;
  if (levels_.alpha == 0.0 && levels_.beta == 0.0) {
    out.Gamma.setZero(chain().n);
    out.Pi.setZero(chain().n);
    return;
  }
  VectorN qdd_nominal;
  solvePositiveDefinite(nom.M, VectorN(tau - nom.C - nom.G - nom.F), qdd_nominal);
  out.Gamma = qdd_actual - qdd_nominal;
  out.Pi = -times(nom.M, out.Gamma);
}

Point2 BipedDynamics::contactForce(const ActualMasses& masses, const VectorN& q, const VectorN& qdot, const VectorN& qdd,
                                  ContactScratch& scratch) const {
  AngleTrig trig;
  absoluteAngleTrig(chain(), q, trig);
  return contactForce(masses, trig, qdot, qdd, scratch);
}

Point2 BipedDynamics::contactForce(const ActualMasses& masses, const AngleTrig& trig, const VectorN& qdot,
                                  const VectorN& qdd, ContactScratch& scratch) const {
  const ChainModel& c = chain();
  // h depends on the stance's tree too: a scratch kept across a stance exchange is made again.
  if (scratch.chain != &c || scratch.masses_kg != masses.kg) {
    scratch.com.h.noalias() = c.com_along.transpose() * masses.kg;
    if (c.has_across) scratch.com.h_across.noalias() = c.com_across.transpose() * masses.kg;
    scratch.masses_kg = masses.kg;
    scratch.chain = &c;
  }
  return chainContactForce(c, scratch.com, masses.kg.sum(), robot().gravity_mps2, trig, qdot, qdd);
}

double BipedDynamics::kineticEnergy(const VectorN& q, const VectorN& qdot) const {
  return chainKineticEnergy(chain(), chain().mass_nominal_kg, q, qdot);
}

double BipedDynamics::potentialEnergy(const VectorN& q) const {
  return chainPotentialEnergy(chain(), chain().mass_nominal_kg, robot().gravity_mps2, q);
}

}  // namespace biped

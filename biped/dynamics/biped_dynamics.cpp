#include "biped/dynamics/biped_dynamics.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include <cmath>
#include <sstream>

namespace biped {

BipedDynamics::BipedDynamics(RobotDescription robot, Stance stance, UncertaintyLevels levels)
    : robot_(std::move(robot)), chain_(buildChainModel(robot_, stance)), levels_(levels) {
  friction_actual_ = actualFriction();
  cacheMassDistributions();
}

void BipedDynamics::setStance(Stance stance) {
  if (stance == chain_.stance) return;
  chain_ = buildChainModel(robot_, stance);
  cacheMassDistributions();
}

void BipedDynamics::cacheMassDistributions() {
  nominal_distribution_ = massDistribution(chain_, chain_.mass_nominal_kg);
  for (int p = 0; p < kLinks; ++p) {
    const LinkData& l = robot_.links[chain_.physical_link[p]];
    double v = l.mass_nominal_kg;
    if (l.mass_actual_kg.isConstant()) {
      v = l.mass_nominal_kg + levels_.alpha * (l.mass_actual_kg(0.0) - l.mass_nominal_kg);
      if (robot_.mass_policy == MassPolicy::Clamp && v < robot_.mass_floor_kg) v = robot_.mass_floor_kg;
      if (!std::isfinite(v) || v < 0.0) v = l.mass_nominal_kg;  // actualMasses throws for it
    }
    base_masses_kg_[p] = v;
    const Vector9 c = chain_.com_coeff.row(p).transpose();
    link_outer_[p] = c.lazyProduct(c.transpose());
  }
  base_distribution_ = massDistribution(chain_, base_masses_kg_);
}

FrictionCoefficients BipedDynamics::actualFriction() const {
  FrictionCoefficients f;
  const auto& n = robot_.friction_nominal;
  const auto& a = robot_.friction_actual;
  for (int j = 0; j < kDof; ++j) {
    f.viscous_Nms[j] = n.viscous_Nms[j] + levels_.alpha * (a.viscous_Nms[j] - n.viscous_Nms[j]);
    f.coulomb_Nm[j] = n.coulomb_Nm[j] + levels_.alpha * (a.coulomb_Nm[j] - n.coulomb_Nm[j]);
  }
  return f;
}

Vector9 BipedDynamics::friction(const FrictionCoefficients& fc, const Vector9& qdot) const {
  Vector9 f;
  for (int j = 0; j < kDof; ++j) {
    const int pj = chain_.physical_joint[j];
    // A frictionless joint (Table 1's robot has only those) skips the tanh, a third of a plant
    // evaluation's transcendental functions.
    const double coulomb = fc.coulomb_Nm[pj] == 0.0 ? 0.0 : fc.coulomb_Nm[pj] * std::tanh(qdot[j] / robot_.coulomb_velocity_radps);
    f[j] = fc.viscous_Nms[pj] * qdot[j] + coulomb;
  }
  return f;
}

void BipedDynamics::nominal(const Vector9& q, const Vector9& qdot, DynamicsTerms& out) const {
  computeChainDynamics(chain_, nominal_distribution_, robot_.gravity_mps2, q, qdot, out);
  out.F = friction(robot_.friction_nominal, qdot);
}

ActualMasses BipedDynamics::actualMasses(double t) const {
  ActualMasses m;
  for (int p = 0; p < kLinks; ++p) {
    const int link = chain_.physical_link[p];
    const LinkData& l = robot_.links[link];
    const double actual = l.mass_actual_kg(t);
    double v = l.mass_nominal_kg + levels_.alpha * (actual - l.mass_nominal_kg);
    if (!std::isfinite(v) || v < 0.0) {
      if (robot_.mass_policy == MassPolicy::Error || !std::isfinite(v)) {
        std::ostringstream os;
        os.precision(6);
        os << "actual mass of link " << l.name << " (LINK " << link + 1 << ") is " << v << " kg at t = " << t
           << " s (alpha = " << levels_.alpha << ", mass_actual = \"" << l.mass_actual_kg.text()
           << "\"): a negative mass is unphysical; set actual_model.mass_policy = \"clamp\" to clamp masses to "
              "actual_model.mass_floor";
        throw UnphysicalModelError(os.str());
      }
    }
    if (robot_.mass_policy == MassPolicy::Clamp && v < robot_.mass_floor_kg) {
      v = robot_.mass_floor_kg;
      m.clamped_mask |= static_cast<std::uint16_t>(1u << p);
    }
    m.kg[p] = v;
  }
  return m;
}

void BipedDynamics::actual(double t, const Vector9& q, const Vector9& qdot, DynamicsTerms& out) const {
  const ActualMasses masses = actualMasses(t);
  computeChainDynamics(chain_, masses.kg, robot_.gravity_mps2, q, qdot, out);
  if (robot_.mass_rate_term) out.C += chainMassRateTerm(chain_, actualMassRates(t, masses), q, qdot);
  out.F = friction(friction_actual_, qdot);
}

Vector9 BipedDynamics::actualMassRates(double t, const ActualMasses& masses) const {
  Vector9 rates = Vector9::Zero();
  for (int p = 0; p < kLinks; ++p) {
    const LinkData& l = robot_.links[chain_.physical_link[p]];
    if (l.mass_actual_kg.isConstant() || (masses.clamped_mask >> p) & 1u) continue;
    rates[p] = levels_.alpha * l.mass_actual_kg.derivative(t);
    if (!std::isfinite(rates[p])) {
      std::ostringstream os;
      os << "actual mass rate of link " << l.name << " (LINK " << chain_.physical_link[p] + 1 << ") is " << rates[p]
         << " kg/s at t = " << t << " s (mass_actual = \"" << l.mass_actual_kg.text()
         << "\"): the mass-rate term needs an expression differentiable there";
      throw UnphysicalModelError(os.str());
    }
  }
  return rates;
}

Vector9 BipedDynamics::massRateTerm(double t, const Vector9& q, const Vector9& qdot) const {
  if (!robot_.mass_rate_term) return Vector9::Zero();
  return chainMassRateTerm(chain_, actualMassRates(t, actualMasses(t)), q, qdot);
}

Vector9 BipedDynamics::disturbance(double t) const {
  Vector9 d;
  for (int j = 0; j < kDof; ++j) d[j] = levels_.beta * robot_.disturbance_Nm[j](t);
  return d;
}

ActualInstant BipedDynamics::actualInstant(double t) const {
  ActualInstant a;
  a.t = t;
  a.masses = actualMasses(t);
  // K and h are linear in the masses: the base plus a term per link off the base, i.e. the
  // time-varying ones (81 multiplications each instead of K's 729).
  a.distribution = base_distribution_;
  for (int p = 0; p < kLinks; ++p) {
    const double delta = a.masses.kg[p] - base_masses_kg_[p];
    if (delta == 0.0) continue;
    a.distribution.K += delta * link_outer_[p];
    a.distribution.h += delta * chain_.com_coeff.row(p).transpose();
  }
  a.disturbance_Nm = disturbance(t);
  if (robot_.mass_rate_term) a.mass_rate_kgps = actualMassRates(t, a.masses);
  return a;
}

void BipedDynamics::throwIndefinite(double t, const Matrix9& m_bar) const {
  const double lowest = Eigen::SelfAdjointEigenSolver<Matrix9>(m_bar, Eigen::EigenvaluesOnly).eigenvalues()[0];
  std::ostringstream os;
  os << "actual inertia matrix Mbar is not positive definite at t = " << t << " s (smallest eigenvalue " << lowest
     << " kg m^2, alpha = " << levels_.alpha << ")";
  throw UnphysicalModelError(os.str());
}

void BipedDynamics::actualAcceleration(const ActualInstant& at, const Vector9& q, const Vector9& qdot,
                                       const Vector9& tau, Vector9& qdd) const {
  DynamicsTerms act;
  computeChainDynamics(chain_, at.distribution, robot_.gravity_mps2, q, qdot, act);
  if (robot_.mass_rate_term) act.C += chainMassRateTerm(chain_, at.mass_rate_kgps, q, qdot);
  const Eigen::LLT<Matrix9> llt(act.M);
  if (llt.info() != Eigen::Success) throwIndefinite(at.t, act.M);
  qdd = llt.solve(tau - act.C - act.G - friction(friction_actual_, qdot) - at.disturbance_Nm);
}

void BipedDynamics::uncertainty(double t, const Vector9& q, const Vector9& qdot, const Vector9& tau,
                                UncertaintyTerms& out) const {
  DynamicsTerms nom, act;
  nominal(q, qdot, nom);
  actual(t, q, qdot, act);
  // Written as differences so that alpha = beta = 0 gives Pi = 0 exactly, not up to round-off.
  const Vector9 residual = tau - nom.C - nom.G - nom.F;
  const Vector9 e = disturbance(t) + (act.C - nom.C) + (act.G - nom.G) + (act.F - nom.F);
  const Eigen::LLT<Matrix9> llt(act.M);
  if (llt.info() != Eigen::Success) throwIndefinite(t, act.M);
  out.qdd_actual = llt.solve(residual - e);
  const Matrix9 m_difference = act.M - nom.M;
  out.Pi = m_difference.lazyProduct(out.qdd_actual);
  out.Pi += e;
  out.Gamma = -nom.M.llt().solve(out.Pi);
}

void BipedDynamics::uncertaintyFromAcceleration(const Vector9& q, const Vector9& qdot, const Vector9& tau,
                                                const Vector9& qdd_actual, UncertaintyTerms& out) const {
  DynamicsTerms nom;
  nominal(q, qdot, nom);
  // As a difference of accelerations: with the nominal plant (alpha = beta = 0) both come from
  // the same factorization of the same right-hand side, so Gamma = 0 exactly.
  out.qdd_actual = qdd_actual;
  out.Gamma = qdd_actual - nom.M.llt().solve(tau - nom.C - nom.G - nom.F);
  out.Pi = -nom.M.lazyProduct(out.Gamma);
}

double BipedDynamics::kineticEnergy(const Vector9& q, const Vector9& qdot) const {
  return chainKineticEnergy(chain_, chain_.mass_nominal_kg, q, qdot);
}

double BipedDynamics::potentialEnergy(const Vector9& q) const {
  return chainPotentialEnergy(chain_, chain_.mass_nominal_kg, robot_.gravity_mps2, q);
}

}  // namespace biped

#include "gaits/hybrid_zero_dynamics.hpp"

#include "biped/dynamics/impact_map.hpp"

#include <algorithm>
#include <cmath>

namespace biped::gaits {

namespace {

// The impact and the exchange at q- with qdot-, in the new stance's coordinates.
void impactAndExchange(const NominalModel& model, const VectorN& q_minus, const VectorN& qdot_minus,
                       VectorN& q_plus, VectorN& qdot_plus) {
  const ImpactResult impact = touchdownImpact(model.chain(), model.chain().mass_nominal_kg, q_minus, qdot_minus);
  exchangeStance(model.chain(), q_minus, impact.qdot_plus, q_plus, qdot_plus);
}

// (M qdot)_0 and G_0 at q on the nominal model.
void momentumAndGravity(const NominalModel& model, const VectorN& q, const VectorN& qdot, double& sigma,
                        double& g0) {
  DynamicsTerms terms(model.dof());
  model.terms(q, VectorN::Zero(model.dof()), terms);
  sigma = terms.M.row(0).dot(qdot);
  g0 = terms.G[0];
}

}  // namespace

double makeImpactInvariant(const NominalModel& model, const RowN& phase, double theta_minus_rad,
                           BezierCoefficients& alpha) {
  const int m = static_cast<int>(alpha.cols()) - 1;
  const int n = model.dof();
  const Eigen::Map<const RowN> c_a(phase.data() + 1, n - 1);
  // q- = q(theta-): fixed by alpha_M alone.
  VectorN q_minus(n);
  q_minus.tail(n - 1) = alpha.col(m);
  q_minus[0] = (theta_minus_rad - c_a.dot(alpha.col(m))) / phase[0];
  // The configuration map needs no velocity: theta+ first, then Lambda(theta-) with its span.
  VectorN q_plus, qdot_unused;
  impactAndExchange(model, q_minus, VectorN::Zero(n), q_plus, qdot_unused);
  const double theta_plus = phase.dot(q_plus);
  const double span = theta_minus_rad - theta_plus;
  VectorN lambda_minus(n);
  lambda_minus.tail(n - 1) = m * (alpha.col(m) - alpha.col(m - 1)) / span;
  lambda_minus[0] = (1.0 - c_a.dot(lambda_minus.tail(n - 1))) / phase[0];
  VectorN q_plus_again, qdot_plus;
  impactAndExchange(model, q_minus, lambda_minus, q_plus_again, qdot_plus);
  alpha.col(0) = q_plus.tail(n - 1);
  alpha.col(1) = alpha.col(0) + (span / m) * qdot_plus.tail(n - 1) / phase.dot(qdot_plus);
  return theta_plus;
}

ImpactOnSurface impactFromSurface(const NominalModel& model, const VirtualConstraints& constraints) {
  const auto minus = constraints.surface(constraints.thetaMinus());
  ImpactOnSurface out;
  impactAndExchange(model, minus.q, minus.lambda, out.q_plus, out.qdot_plus);
  return out;
}

double zeroDynamicsKappa(const NominalModel& model, const VirtualConstraints& constraints, double theta) {
  const auto p = constraints.surface(theta);
  double sigma = 0.0, g0 = 0.0;
  momentumAndGravity(model, p.q, p.lambda, sigma, g0);
  return sigma;
}

double zeroDynamicsPotential(const NominalModel& model, const VirtualConstraints& constraints, double theta,
                             int intervals) {
  intervals = std::max(2, intervals + intervals % 2);
  const double a = constraints.thetaPlus(), h = (theta - a) / intervals;
  const auto integrand = [&](double th) {
    const auto p = constraints.surface(th);
    double kappa = 0.0, g0 = 0.0;
    momentumAndGravity(model, p.q, p.lambda, kappa, g0);
    return kappa * g0;
  };
  double sum = integrand(a) + integrand(theta);
  for (int i = 1; i < intervals; ++i) sum += (i % 2 ? 4.0 : 2.0) * integrand(a + i * h);
  return sum * h / 3.0;
}

ZeroDynamics analyzeZeroDynamics(const NominalModel& model, const VirtualConstraints& constraints, int intervals) {
  ZeroDynamics z;
  const ImpactOnSurface impact = impactFromSurface(model, constraints);
  const double kappa_minus = zeroDynamicsKappa(model, constraints, constraints.thetaMinus());
  const double kappa_plus = zeroDynamicsKappa(model, constraints, constraints.thetaPlus());
  z.delta = kappa_plus * constraints.phaseRate(impact.qdot_plus) / kappa_minus;
  z.multiplier = z.delta * z.delta;
  // V_Z along the step, on a grid, for its maximum and its end value.
  const int grid = 40;
  for (int i = 1; i <= grid; ++i) {
    const double theta = constraints.thetaPlus() + (constraints.thetaMinus() - constraints.thetaPlus()) * i / grid;
    const double v = zeroDynamicsPotential(model, constraints, theta, intervals);
    z.v_z_max = std::max(z.v_z_max, v);
    if (i == grid) z.v_z_minus = v;
  }
  if (z.multiplier < 1.0) z.zeta_fixed = -z.multiplier * z.v_z_minus / (1.0 - z.multiplier);
  z.exists = z.multiplier < 1.0 && z.zeta_fixed > 0.0 && z.zeta_fixed > z.v_z_max;
  return z;
}

}  // namespace biped::gaits

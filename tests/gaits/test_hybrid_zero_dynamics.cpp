// The hybrid zero dynamics of virtual constraints (gaits/hybrid_zero_dynamics.hpp): the impact
// maps the constraint surface into itself once alpha_0, alpha_1 come from makeImpactInvariant,
// and the zero dynamics' energy-like zeta = sigma^2 / 2 follows zeta+ - V_Z(theta) along the
// reduced dynamics sigmadot = -G_0, thetadot = sigma / kappa.
#include "gaits/hybrid_zero_dynamics.hpp"

#include <catch2/catch.hpp>

#include <Eigen/Cholesky>

#include <random>

using namespace biped;
using namespace biped::gaits;

namespace {

struct Case {
  const char* file;
  double theta_minus;           // the stance link's absolute angle just before the impact
  std::vector<double> posture;  // actuated joints at theta- (alpha_M)
};

// Plausible end-of-step postures: the stance link leaning forward, the swing leg ahead.
const std::vector<Case>& cases() {
  static const std::vector<Case> c = {
      {"biped/robots/rabbit.toml", 1.85, {0.1, 0.2, 0.7, -0.2}},
      {"biped/robots/nine_link.toml", 2.05, {1.9, 1.6, 0.1, 0.1, 0.4, -0.3, 1.6, 1.9}},
  };
  return c;
}

VirtualConstraints invariantConstraints(const NominalModel& dyn, const Case& k, int degree, std::mt19937& rng) {
  const int n = dyn.dof();
  RowN c = RowN::Zero(n);
  c[0] = 1.0;  // theta = q0, the stance link's absolute angle
  BezierCoefficients alpha(n - 1, degree + 1);
  std::uniform_real_distribution<double> u(-0.05, 0.05);
  for (int i = 0; i < n - 1; ++i)
    for (int j = 0; j <= degree; ++j) alpha(i, j) = k.posture[i] + u(rng);
  const double theta_plus = makeImpactInvariant(dyn, c, k.theta_minus, alpha);
  return VirtualConstraints(c, theta_plus, k.theta_minus, BezierCurve(alpha));
}

}  // namespace

TEST_CASE("hybrid zero dynamics: the impact maps the constraint surface into itself") {
  std::mt19937 rng(5);
  for (const Case& k : cases()) {
    INFO(k.file);
    const NominalModel dyn(loadRobotDescription(std::string(BIPED_SOURCE_DIR) + "/" + k.file), Stance::Right);
    for (int degree : {4, 5, 6}) {
      INFO("degree " << degree);
      const VirtualConstraints vc = invariantConstraints(dyn, k, degree, rng);
      const int n = dyn.dof();
      const ImpactOnSurface after = impactFromSurface(dyn, vc);
      // Position: on the surface at theta+ (the post-impact configuration is q(theta+)).
      CHECK(vc.phase(after.q_plus) == Approx(vc.thetaPlus()).margin(1e-12));
      CHECK((after.q_plus - vc.surface(vc.thetaPlus()).q).norm() < 1e-9);
      // Velocity: qdot+ = Lambda(theta+) thetadot+ with thetadot+ = c qdot+.
      const double thetadot_plus = vc.phaseRate(after.qdot_plus);
      const VectorN on_surface = vc.surface(vc.thetaPlus()).lambda * thetadot_plus;
      CHECK((after.qdot_plus - on_surface).norm() < 1e-9 * after.qdot_plus.norm());
      CHECK(after.qdot_plus.tail(n - 1).norm() > 1e-3);  // a real impact, not a trivial one
    }
  }
}

TEST_CASE("hybrid zero dynamics: zeta = zeta+ - V_Z(theta) along the reduced dynamics") {
  std::mt19937 rng(9);
  for (const Case& k : cases()) {
    INFO(k.file);
    const NominalModel dyn(loadRobotDescription(std::string(BIPED_SOURCE_DIR) + "/" + k.file), Stance::Right);
    const VirtualConstraints vc = invariantConstraints(dyn, k, 5, rng);
    // Reduced dynamics in theta as the independent variable: d sigma / d theta = -G_0 kappa / sigma,
    // integrated by RK4 from theta+ with a sigma+ large enough to cross the step.
    const double span = vc.thetaMinus() - vc.thetaPlus();
    const double v_max = std::abs(zeroDynamicsPotential(dyn, vc, vc.thetaMinus())) + 50.0;
    double sigma = std::sqrt(2.0 * (4.0 * v_max)) * (span > 0 ? 1.0 : -1.0);
    const double zeta_plus = 0.5 * sigma * sigma;
    const auto rate = [&](double theta, double s) {
      const auto p = vc.surface(theta);
      DynamicsTerms t(dyn.dof());
      dyn.terms(p.q, VectorN::Zero(dyn.dof()), t);
      return -t.G[0] * t.M.row(0).dot(p.lambda) / s;
    };
    const int steps = 400;
    const double h = span / steps;
    double theta = vc.thetaPlus();
    for (int i = 0; i < steps; ++i) {
      const double k1 = rate(theta, sigma), k2 = rate(theta + h / 2, sigma + h / 2 * k1);
      const double k3 = rate(theta + h / 2, sigma + h / 2 * k2), k4 = rate(theta + h, sigma + h * k3);
      sigma += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
      theta += h;
    }
    const double v_minus = zeroDynamicsPotential(dyn, vc, vc.thetaMinus(), 400);
    CHECK(0.5 * sigma * sigma == Approx(zeta_plus - v_minus).epsilon(1e-9));
    // The Poincare map's fixed point is a fixed point of zeta+ -> delta^2 (zeta+ - V_Z(theta-)).
    const ZeroDynamics z = analyzeZeroDynamics(dyn, vc, 400);
    CHECK(z.multiplier == Approx(z.delta * z.delta));
    if (z.multiplier < 1.0) CHECK(z.multiplier * (z.zeta_fixed - z.v_z_minus) == Approx(z.zeta_fixed).epsilon(1e-12));
  }
}

TEST_CASE("hybrid zero dynamics: with tau_0 = 0 the angular momentum about the contact changes as -G_0") {
  // The premise of the zero dynamics: q0 turns the whole robot about the contact, so the kinetic
  // energy does not depend on it and d/dt (M qdot)_0 = -G_0 whatever the other torques do.
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (const Case& k : cases()) {
    INFO(k.file);
    const NominalModel dyn(loadRobotDescription(std::string(BIPED_SOURCE_DIR) + "/" + k.file), Stance::Right);
    const int n = dyn.dof();
    for (int trial = 0; trial < 5; ++trial) {
      VectorN q(n), qdot(n), tau(n);
      q[0] = k.theta_minus + 0.2 * u(rng);
      for (int i = 1; i < n; ++i) q[i] = k.posture[i - 1] + 0.2 * u(rng);
      for (int i = 0; i < n; ++i) qdot[i] = u(rng), tau[i] = 20.0 * u(rng);
      tau[0] = 0.0;
      DynamicsTerms t(n);
      dyn.terms(q, qdot, t);
      const VectorN qdd = t.M.llt().solve(tau - t.C - t.G - t.F);
      // d/dt (M qdot)_0 = (Mdot qdot)_0 + (M qdd)_0, Mdot by a central difference along qdot.
      const double h = 1e-6;
      DynamicsTerms plus(n), minus(n);
      dyn.terms(q + h * qdot, qdot, plus);
      dyn.terms(q - h * qdot, qdot, minus);
      const double mdot_qdot = ((plus.M - minus.M) / (2 * h)).row(0).dot(qdot);
      CHECK(mdot_qdot + t.M.row(0).dot(qdd) == Approx(-t.G[0]).epsilon(1e-6).margin(1e-6));
    }
  }
}

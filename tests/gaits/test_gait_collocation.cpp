// The direct collocation designer (gaits/collocation_transcription.hpp, collocation_optimizer.hpp):
// the Jacobian it hands IPOPT is the derivative of its constraints, and a RABBIT gait it designs
// from the shipped gait holds every constraint at every node and midpoint, is the orbit that the
// zero dynamics of its coefficients give, and comes out the same on every run.
#include "gait_test_support.hpp"

#include "gaits/collocation_optimizer.hpp"
#include "gaits/collocation_transcription.hpp"
#include "gaits/periodic_gait_file.hpp"
#include "gaits/zero_dynamics_gait.hpp"
#include "biped/dynamics/robot_model.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <utility>

using namespace biped;
using namespace biped::gaits;

namespace {

PeriodicGaitDesign shippedRabbitGait() {
  return readGaitFile(std::string(BIPED_SOURCE_DIR) + "/gaits/periodic/rabbit.toml", gait_test::rabbit());
}

double direction(const PeriodicGaitDesign& g) { return g.theta_minus_rad >= g.theta_plus_rad ? 1.0 : -1.0; }

// The shipped orbit on the transcription's grid, every variable moved by up to 5 % of its size plus
// 0.05: no constraint holds there, and no entry of a derivative is special.
std::vector<double> perturbedOrbit(const CollocationTranscription& tr, const PeriodicGaitDesign& gait,
                                   std::mt19937& random) {
  std::vector<double> x = sampleGaitOnGrid(gait_test::rabbit(), tr, gait);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (double& v : x) v += unit(random) * (0.05 * std::abs(v) + 0.05);
  return x;
}

}  // namespace

TEST_CASE("collocation: the sparse Jacobian equals central differences at a non-feasible point") {
  const PeriodicGaitDesign gait = shippedRabbitGait();
  GaitDesignRequest request = gait.request;
  request.grid_intervals = 6;
  const CollocationTranscription tr(gait_test::rabbit(), request, direction(gait));
  std::mt19937 random(21);
  const std::vector<double> x = perturbedOrbit(tr, gait, random);
  const int nv = tr.variables(), nc = tr.constraints(), nnz = tr.jacobianNonzeros();
  std::vector<int> rows(nnz), cols(nnz);
  std::vector<double> values(nnz);
  tr.jacobianStructure(rows.data(), cols.data());
  tr.jacobianValues(x.data(), values.data());
  std::vector<double> g(nc);
  tr.evaluateConstraints(x.data(), g.data());
  double infeasible = 0.0;
  for (double v : g) infeasible = std::max(infeasible, std::abs(v));
  CHECK(infeasible > 1e-2);
  std::vector<double> dense(static_cast<std::size_t>(nc) * nv, 0.0);
  std::set<std::pair<int, int>> seen;
  for (int e = 0; e < nnz; ++e) {
    REQUIRE(seen.insert({rows[e], cols[e]}).second);  // no entry given twice
    dense[static_cast<std::size_t>(rows[e]) * nv + cols[e]] = values[e];
  }
  std::vector<double> g_up(nc), g_down(nc);
  double worst = 0.0;
  for (int j = 0; j < nv; ++j) {
    const double h = 1e-6 * std::max(1.0, std::abs(x[j]));
    std::vector<double> xp = x, xm = x;
    xp[j] += h;
    xm[j] -= h;
    tr.evaluateConstraints(xp.data(), g_up.data());
    tr.evaluateConstraints(xm.data(), g_down.data());
    for (int i = 0; i < nc; ++i) {
      const double fd = (g_up[i] - g_down[i]) / (2 * h);
      const double exact = dense[static_cast<std::size_t>(i) * nv + j];
      const double error = std::abs(exact - fd) / std::max(1.0, std::abs(exact));
      worst = std::max(worst, error);
      if (error > 1e-6) FAIL_CHECK(tr.constraintName(i) << ", variable " << j << ": " << exact << " vs " << fd);
    }
  }
  INFO("worst relative difference " << worst);
  CHECK(worst < 1e-6);
  // The cost's gradient too.
  std::vector<double> gradient(nv);
  tr.objectiveGradient(x.data(), gradient.data());
  for (int j = 0; j < nv; ++j) {
    const double h = 1e-6 * std::max(1.0, std::abs(x[j]));
    std::vector<double> xp = x, xm = x;
    xp[j] += h;
    xm[j] -= h;
    const double fd = (tr.objective(xp.data()) - tr.objective(xm.data())) / (2 * h);
    CHECK(std::abs(gradient[j] - fd) <= 1e-6 * std::max(1.0, std::abs(fd)));
  }
}

TEST_CASE("collocation: the Lagrangian Hessian equals central differences of the exact gradients") {
  // Independent of which variables each block declares itself nonlinear in: the whole Lagrangian's
  // gradient (cost factor times the cost's, plus the Jacobian's transpose times lambda) differenced
  // in every variable.
  const PeriodicGaitDesign gait = shippedRabbitGait();
  GaitDesignRequest request = gait.request;
  request.grid_intervals = 4;
  const CollocationTranscription tr(gait_test::rabbit(), request, direction(gait));
  std::mt19937 random(22);
  const std::vector<double> x = perturbedOrbit(tr, gait, random);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const int nv = tr.variables(), nc = tr.constraints(), nnz = tr.jacobianNonzeros(), nh = tr.hessianNonzeros();
  std::vector<double> lambda(nc);
  for (double& l : lambda) l = unit(random);
  const double cost_factor = 0.7;
  std::vector<int> jr(nnz), jc(nnz), hr(nh), hc(nh);
  tr.jacobianStructure(jr.data(), jc.data());
  tr.hessianStructure(hr.data(), hc.data());
  const auto lagrangianGradient = [&](const std::vector<double>& at) {
    std::vector<double> grad(nv), jac(nnz);
    tr.objectiveGradient(at.data(), grad.data());
    for (double& v : grad) v *= cost_factor;
    tr.jacobianValues(at.data(), jac.data());
    for (int e = 0; e < nnz; ++e) grad[jc[e]] += lambda[jr[e]] * jac[e];
    return grad;
  };
  std::vector<double> values(nh);
  tr.hessianValues(x.data(), cost_factor, lambda.data(), values.data());
  std::vector<double> dense(static_cast<std::size_t>(nv) * nv, 0.0);
  std::set<std::pair<int, int>> seen;
  for (int e = 0; e < nh; ++e) {
    REQUIRE(hr[e] >= hc[e]);                         // the lower triangle
    REQUIRE(seen.insert({hr[e], hc[e]}).second);     // no entry given twice
    dense[static_cast<std::size_t>(hr[e]) * nv + hc[e]] = values[e];
  }
  double worst = 0.0;
  int compared = 0;
  for (int j = 0; j < nv; ++j) {
    const double h = 1e-5 * std::max(1.0, std::abs(x[j]));
    std::vector<double> xp = x, xm = x;
    xp[j] += h;
    xm[j] -= h;
    const std::vector<double> up = lagrangianGradient(xp), down = lagrangianGradient(xm);
    for (int i = j; i < nv; ++i) {
      const double fd = (up[i] - down[i]) / (2 * h);
      const double given = dense[static_cast<std::size_t>(i) * nv + j];
      const double error = std::abs(given - fd) / std::max(1.0, std::abs(fd));
      worst = std::max(worst, error);
      if (std::abs(fd) > 1e-3) ++compared;
      if (error > 1e-4) FAIL_CHECK("entry (" << i << ", " << j << "): " << given << " vs " << fd);
    }
  }
  INFO("worst relative difference " << worst << " over " << compared << " entries above 1e-3");
  CHECK(worst < 1e-4);
  CHECK(compared > 100);
}

TEST_CASE("collocation: a RABBIT gait warm-started from the shipped one converges and is its own orbit") {
  const PeriodicGaitDesign gait = shippedRabbitGait();
  const GaitDesignRequest& request = gait.request;  // 24 intervals, 0.5 m at 0.7 m/s
  const CollocationResult r = optimizeGaitByCollocation(gait_test::rabbit(), request, gait);
  const PeriodicGaitDesign& d = r.design;
  INFO(d.solver.status << " after " << d.solver.evaluations << " iterations, " << d.solver.time_s << " s; "
                       << d.solver.active_constraint);
  CHECK(d.solver.status == "success");
  CHECK(d.solver.name.rfind("Ipopt 3.11.9", 0) == 0);
  // Every constraint and bound at every node and midpoint, on a transcription of its own.
  const CollocationTranscription tr(gait_test::rabbit(), request, direction(gait));
  std::string worst;
  const double violation = tr.maxViolation(r.x.data(), &worst);
  INFO("worst: " << worst);
  CHECK(violation <= request.constraint_tolerance);
  CHECK(d.solver.max_violation == violation);
  // Its own period, cost and peak torques against the zero dynamics of its coefficients on 200
  // intervals (checkOrbit). Measured: period 0.714286 vs 0.714359 s (1.0e-4), cost 549.20 vs
  // 548.63 N^2 m s (1.0e-3), peaks within 2.2e-3 (the fine grid finds the peaks between points).
  const OrbitSummary& o = d.orbit;
  CHECK(std::abs(r.step_period_s - o.step_period_s) <= 1e-3 * o.step_period_s);
  CHECK(std::abs(r.cost - o.cost) <= 5e-3 * o.cost);
  REQUIRE(r.peak_torque_Nm.size() == o.peak_torque_Nm.size());
  for (std::size_t j = 1; j < o.peak_torque_Nm.size(); ++j) {
    INFO("joint " << j << ": " << r.peak_torque_Nm[j] << " vs " << o.peak_torque_Nm[j] << " N m");
    CHECK(std::abs(r.peak_torque_Nm[j] - o.peak_torque_Nm[j]) <= 5e-3 * o.peak_torque_Nm[j]);
  }
  // Between the points too (checkOrbit's fine grid), to the discretisation's error.
  CHECK(o.multiplier <= request.multiplier_bound);
  CHECK(o.peak_friction_ratio <= request.max_friction_ratio * (1 + 1e-3));
  CHECK(o.impulse_friction_ratio <= request.max_friction_ratio * (1 + 1e-3));
  const RobotDescription& rabbit = gait_test::rabbit();
  const double weight_N = buildChainModel(rabbit, rabbit.reference_stance).mass_nominal_kg.sum() * rabbit.gravity_mps2;
  CHECK(o.min_normal_force_N >= minNormalForce(request, weight_N) * (1 - 1e-3));
  CHECK(std::abs(o.step_length_m - request.step_length_m) <= 1e-6);
  // An `hzd` gait: the zero dynamics of its coefficients have the periodic orbit.
  CHECK_NOTHROW(ZeroDynamicsGait(RobotModel::make(gait_test::rabbit()), d, 3, "the collocation gait"));
  // Deterministic: a second solve gives the same coefficients to the last bit.
  const CollocationResult again = optimizeGaitByCollocation(gait_test::rabbit(), request, gait);
  CHECK(again.design.theta_plus_rad == d.theta_plus_rad);
  CHECK(again.design.theta_minus_rad == d.theta_minus_rad);
  CHECK(again.design.alpha == d.alpha);
  CHECK(again.x == r.x);
}

TEST_CASE("collocation: from straight steps (no gait file) RABBIT reaches the shipped orbit") {
  // The cold start (optimizeGaitByCollocation without a warm start) on the shipped request finds
  // the orbit the warm start finds (measured: 21 iterations against 18, the same cost to 1e-9).
  const PeriodicGaitDesign gait = shippedRabbitGait();
  const CollocationResult cold = optimizeGaitByCollocation(gait_test::rabbit(), gait.request);
  const CollocationResult warm = optimizeGaitByCollocation(gait_test::rabbit(), gait.request, gait);
  INFO(cold.design.solver.status << " after " << cold.design.solver.evaluations << " iterations; "
                                 << cold.design.solver.active_constraint);
  CHECK(cold.design.solver.status == "success");
  CHECK(cold.design.solver.starts == 1);
  CHECK(cold.design.solver.max_violation <= gait.request.constraint_tolerance);
  CHECK(cold.cost == Approx(warm.cost).epsilon(1e-6));
  CHECK(cold.step_period_s == Approx(warm.step_period_s).epsilon(1e-6));
}

TEST_CASE("collocation: the shipped nine-link gait comes back from its design file, within every limit") {
  // gaits/periodic/nine_link.toml was written by `biped gait optimize --method collocation` from
  // nine_link.design.toml (its [request]); the same solve gives the same coefficients.
  const RobotDescription& robot = gait_test::robot();
  const PeriodicGaitDesign shipped =
      readGaitFile(std::string(BIPED_SOURCE_DIR) + "/gaits/periodic/nine_link.toml", robot);
  const CollocationResult r = optimizeGaitByCollocation(robot, shipped.request);
  const PeriodicGaitDesign& d = r.design;
  INFO(d.solver.status << " after " << d.solver.evaluations << " iterations, " << d.solver.time_s << " s; "
                       << d.solver.active_constraint);
  REQUIRE(d.solver.status == "success");
  CHECK(d.solver.max_violation <= shipped.request.constraint_tolerance);
  CHECK((d.alpha - shipped.alpha).cwiseAbs().maxCoeff() < 1e-9);
  CHECK(d.theta_minus_rad == Approx(shipped.theta_minus_rad).margin(1e-9));
  // The robot file's torque limits at every node and midpoint, and on checkOrbit's fine grid to
  // its 1 % (the walk's own check is the closed loop's, tests/experiments/test_zero_dynamics_walk).
  for (int j = 1; j < static_cast<int>(robot.joints.size()); ++j) {
    const double limit = jointTorqueLimit(robot.joints[j], shipped.request);
    INFO(robot.joints[j].name << ": limit " << limit << " N m, nodes " << r.peak_torque_Nm[j] << ", fine grid "
                              << d.orbit.peak_torque_Nm[j]);
    REQUIRE(std::isfinite(limit));
    CHECK(limit <= 300.0);
    CHECK(r.peak_torque_Nm[j] <= limit * (1 + 1e-9));
    CHECK(d.orbit.peak_torque_Nm[j] <= limit * 1.01);
  }
  CHECK(d.orbit.peak_friction_ratio <= shipped.request.max_friction_ratio * 1.01);
  CHECK(d.orbit.old_contact_lift_mps > 0.0);
}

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

}  // namespace

TEST_CASE("collocation: the sparse Jacobian equals central differences at a non-feasible point") {
  const PeriodicGaitDesign gait = shippedRabbitGait();
  GaitDesignRequest request = gait.request;
  request.grid_intervals = 6;
  const CollocationTranscription tr(gait_test::rabbit(), request, direction(gait));
  // The shipped orbit on the grid, every variable moved by up to 5 % of its size plus 0.05: no
  // constraint holds there, and no entry of the Jacobian is special.
  std::vector<double> x = sampleGaitOnGrid(gait_test::rabbit(), tr, gait);
  std::mt19937 random(21);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (double& v : x) v += unit(random) * (0.05 * std::abs(v) + 0.05);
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

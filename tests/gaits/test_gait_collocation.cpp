// The direct collocation designer (gaits/collocation_transcription.hpp, collocation_optimizer.hpp):
// the Jacobian it hands IPOPT is the derivative of its constraints, and a RABBIT gait it designs
// from the shipped gait holds every constraint at every node and midpoint, is the orbit that the
// zero dynamics of its coefficients give, and comes out the same on every run.
#include "gait_test_support.hpp"

#include "gaits/collocation_optimizer.hpp"
#include "gaits/collocation_transcription.hpp"
#include "gaits/gait_design_limits.hpp"
#include "gaits/periodic_gait_file.hpp"
#include "gaits/zero_dynamics_gait.hpp"
#include "biped/dynamics/robot_model.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <tuple>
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
  // Each objective, and the robust design's rows once (RABBIT's actual masses at alpha = 0.5, two
  // instants, either stance).
  std::tie(request.objective, request.robust_alpha) = GENERATE(table<GaitObjective, double>(
      {{GaitObjective::TorqueSquared, 0.0}, {GaitObjective::CostOfTransport, 0.0}, {GaitObjective::PeakTorque, 0.0},
       {GaitObjective::CostOfTransport, 0.5}}));
  request.robust_instants = 2;
  INFO("objective " << objectiveName(request.objective) << ", robust_alpha " << request.robust_alpha);
  const CollocationTranscription tr(gait_test::rabbit(), request, direction(gait));
  if (request.robust_alpha > 0) {
    GaitDesignRequest nominal = request;
    nominal.robust_alpha = 0.0;
    // At the impact two rows of the impulse's cone and one of the lift-off, for each of 4 mass sets.
    CHECK(tr.constraints() - CollocationTranscription(gait_test::rabbit(), nominal, direction(gait)).constraints() == 4 * 3);
  }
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
  // Each objective, and the robust design's rows once (RABBIT's actual masses at alpha = 0.5, two
  // instants, either stance).
  std::tie(request.objective, request.robust_alpha) = GENERATE(table<GaitObjective, double>(
      {{GaitObjective::TorqueSquared, 0.0}, {GaitObjective::CostOfTransport, 0.0}, {GaitObjective::PeakTorque, 0.0},
       {GaitObjective::CostOfTransport, 0.5}}));
  request.robust_instants = 2;
  INFO("objective " << objectiveName(request.objective) << ", robust_alpha " << request.robust_alpha);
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
  // The robot file's torque limits less the design's margin at every node and midpoint (to IPOPT's
  // bound relaxation of 1e-8), and on the verification grid to its 1 % (the walk's own check is the
  // closed loop's, tests/experiments/test_zero_dynamics_walk).
  REQUIRE(shipped.request.torque_limit_margin > 0);
  for (int j = 1; j < static_cast<int>(robot.joints.size()); ++j) {
    const double limit = jointTorqueLimit(robot.joints[j], shipped.request);
    INFO(robot.joints[j].name << ": design limit " << limit << " N m, nodes " << r.peak_torque_Nm[j]
                              << ", verification grid " << d.orbit.peak_torque_Nm[j]);
    REQUIRE(std::isfinite(limit));
    CHECK(robot.joints[j].torque_limit_Nm <= 300.0);
    CHECK(limit == Approx(robot.joints[j].torque_limit_Nm * (1 - shipped.request.torque_limit_margin)));
    CHECK(r.peak_torque_Nm[j] <= limit * (1 + 1e-8));
    CHECK(d.orbit.peak_torque_Nm[j] <= limit * 1.01);
  }
  CHECK(d.orbit.check_intervals == verificationIntervals(d.solver.mesh_intervals));
  CHECK(d.orbit.max_between_grid_excess <= kMeshRefinementExcess);
  // The cone's 1 % is in the design's scale, of the weight: (F_x - mu F_y) / (m g) = 0.0054 at most
  // between the points (recorded), which is 2.5 % of this gait's ratio of 0.3 (measured 0.3075).
  CHECK(d.orbit.peak_friction_ratio <= shipped.request.max_friction_ratio * 1.03);
  CHECK(d.orbit.peak_friction_ratio < shipped.request.ground.friction_coefficient);
  CHECK(d.orbit.old_contact_lift_mps > 0.0);
  // Designed for the least cost of transport: a quarter of the 0.5 asked of the walk (0.115).
  CHECK(shipped.request.objective == GaitObjective::CostOfTransport);
  CHECK(d.orbit.cost_of_transport < 0.2);
}

TEST_CASE("collocation: a mesh too coarse for the motion is refined until the verification grid holds to 1 %") {
  // RABBIT's shipped request on 6 intervals: the solution holds every constraint at its 13 points,
  // and the orbit of its coefficients on the 120-interval verification grid exceeds some by more
  // than 1 %; the mesh is doubled and solved again until it does not (or the refinements run out).
  const PeriodicGaitDesign gait = shippedRabbitGait();
  GaitDesignRequest request = gait.request;
  request.grid_intervals = 6;
  request.max_mesh_refinements = 0;
  const CollocationResult coarse = optimizeGaitByCollocation(gait_test::rabbit(), request, gait);
  INFO("coarse: " << coarse.design.solver.status << ", verification excess "
                  << coarse.design.orbit.max_between_grid_excess << ": " << coarse.design.orbit.between_grid_excess);
  REQUIRE(coarse.design.solver.max_violation <= 10 * request.constraint_tolerance);
  CHECK(coarse.design.solver.mesh_intervals == 6);
  CHECK(coarse.design.orbit.check_intervals == verificationIntervals(6));
  REQUIRE(coarse.design.orbit.max_between_grid_excess > kMeshRefinementExcess);

  request.max_mesh_refinements = 3;
  const CollocationResult refined = optimizeGaitByCollocation(gait_test::rabbit(), request, gait);
  const PeriodicGaitDesign& d = refined.design;
  INFO("refined: " << d.solver.status << " on " << d.solver.mesh_intervals << " intervals, verification excess "
                   << d.orbit.max_between_grid_excess << ": " << d.orbit.between_grid_excess);
  CHECK(d.solver.status == "success");
  CHECK(d.solver.mesh_intervals > 6);
  CHECK(d.orbit.check_intervals == verificationIntervals(d.solver.mesh_intervals));
  CHECK(d.orbit.max_between_grid_excess <= kMeshRefinementExcess);
  CHECK(d.solver.evaluations > coarse.design.solver.evaluations);  // every solve counted
  CHECK(d.request.grid_intervals == 6);                             // the request is what was asked
  // The record is the verification's, recomputed here on the same grid: the constraints' worst
  // excess, or the collocated period's relative distance from the orbit's if larger.
  const OrbitSummary recheck = checkOrbit(gait_test::rabbit(), d, d.orbit.check_intervals);
  const double period_mismatch = std::abs(refined.step_period_s - recheck.step_period_s) / recheck.step_period_s;
  CHECK(d.orbit.max_between_grid_excess ==
        Approx(std::max(recheck.max_between_grid_excess, period_mismatch)).margin(1e-12));
}

TEST_CASE("collocation: each objective lowers what it measures against the torque-squared design") {
  // RABBIT's shipped request, warm-started from the shipped gait, once per objective. Each design
  // is judged on its verification grid (checkOrbit), not by its own objective value.
  const PeriodicGaitDesign gait = shippedRabbitGait();
  const auto design = [&](GaitObjective objective) {
    GaitDesignRequest request = gait.request;
    request.objective = objective;
    CollocationResult r = optimizeGaitByCollocation(gait_test::rabbit(), request, gait);
    INFO(objectiveName(objective) << ": " << r.design.solver.status << " after " << r.design.solver.evaluations
                                  << " iterations; " << r.design.solver.active_constraint);
    REQUIRE(r.design.solver.status == "success");
    REQUIRE(r.design.solver.max_violation <= gait.request.constraint_tolerance);
    return r;
  };
  const auto peak = [](const OrbitSummary& o) { return *std::max_element(o.peak_torque_Nm.begin(), o.peak_torque_Nm.end()); };
  const CollocationResult squared = design(GaitObjective::TorqueSquared);
  const CollocationResult transport = design(GaitObjective::CostOfTransport);
  const CollocationResult least_peak = design(GaitObjective::PeakTorque);
  const OrbitSummary &s = squared.design.orbit, &t = transport.design.orbit, &p = least_peak.design.orbit;
  INFO("cost of transport " << s.cost_of_transport << " / " << t.cost_of_transport << " / " << p.cost_of_transport
                            << "; peak torque " << peak(s) << " / " << peak(t) << " / " << peak(p) << " N m; cost "
                            << s.cost << " / " << t.cost << " / " << p.cost);
  CHECK(t.cost_of_transport < 0.9 * s.cost_of_transport);
  CHECK(peak(p) < 0.9 * peak(s));
  CHECK(s.cost < t.cost);
  CHECK(s.cost < p.cost);
  // The collocation's own cost of transport (Simpson on its points, slacks aside) is the orbit's.
  CHECK(transport.cost_of_transport == Approx(t.cost_of_transport).epsilon(2e-2));
  // The least peak is one number shared by several joints or instants: the epigraph is active.
  CHECK(least_peak.design.solver.active_constraint.find("the least peak torque") != std::string::npos);
}

TEST_CASE("collocation: a torque margin is kept at every node, reached from straight steps through the gait without it") {
  // RABBIT's request with every torque at most 25 N m (RABBIT's file gives no limit) and a 10 %
  // margin: the cold start solves without the margin first, then with it from that gait's orbit.
  GaitDesignRequest request = shippedRabbitGait().request;
  request.max_torque_Nm = 25.0;
  request.torque_limit_margin = 0.1;
  const CollocationResult r = optimizeGaitByCollocation(gait_test::rabbit(), request);
  const PeriodicGaitDesign& d = r.design;
  INFO(d.solver.status << " after " << d.solver.evaluations << " iterations; " << d.solver.active_constraint);
  REQUIRE(d.solver.status == "success");
  CHECK(d.solver.max_violation <= request.constraint_tolerance);
  for (std::size_t j = 1; j < r.peak_torque_Nm.size(); ++j) {
    INFO("joint " << j << ": " << r.peak_torque_Nm[j] << " N m at the points, " << d.orbit.peak_torque_Nm[j]
                  << " on the verification grid");
    CHECK(r.peak_torque_Nm[j] <= 22.5 * (1 + 1e-8));
    CHECK(d.orbit.peak_torque_Nm[j] <= 22.5 * 1.01);
  }
  CHECK(d.solver.active_constraint.find("the torque limit") != std::string::npos);
  // The margin is the design's: the request keeps the limit and the margin as given.
  CHECK(d.request.max_torque_Nm == 25.0);
  CHECK(d.request.torque_limit_margin == 0.1);
}

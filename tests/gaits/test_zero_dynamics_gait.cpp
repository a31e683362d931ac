// The shipped periodic gaits (gaits/periodic/*.toml) re-verified without re-optimising: the design
// recomputed from its coefficients on a fine grid satisfies every constraint it was designed
// under (stable orbit, contact forces inside the friction cone, clearance, limits); the `hzd`
// gait's orbit agrees with the design (torques, period); its state-following reference equals the
// orbit on the orbit.
#include "biped/dynamics/impact_map.hpp"
#include "biped/support/text_file.hpp"
#include "gaits/gait_design_limits.hpp"
#include "gaits/gait_optimizer.hpp"
#include "gaits/hybrid_zero_dynamics.hpp"
#include "gaits/periodic_gait_file.hpp"
#include "gaits/zero_dynamics_gait.hpp"
#include "gait_test_support.hpp"
#include "support/text_lines.hpp"

#include <catch2/catch.hpp>

#include <cstdio>
#include <fstream>

using namespace biped;
using namespace biped::gaits;

namespace {

struct Shipped {
  const RobotDescription* robot;
  std::string file;
};

std::vector<Shipped> shipped() {
  return {{&gait_test::rabbit(), std::string(BIPED_SOURCE_DIR) + "/gaits/periodic/rabbit.toml"},
          {&gait_test::robot(), std::string(BIPED_SOURCE_DIR) + "/gaits/periodic/nine_link.toml"}};
}

}  // namespace

TEST_CASE("the hzd gait's orbit has the torques and period of its design") {
  for (const Shipped& s : shipped()) {
    const PeriodicGaitDesign design = readGaitFile(s.file, *s.robot);
    const ZeroDynamicsGait gait(RobotModel::make(*s.robot), design, 4, s.file);
    const NominalModel nominal(*s.robot, Stance::Right);
    const int n = s.robot->dof();
    std::vector<double> peak(n, 0.0);
    DynamicsTerms terms(n);
    for (int i = 0; i <= 400; ++i) {
      const GaitSample g = gait.sample(0, gait.stepDuration(0) * i / 400.0);
      nominal.terms(g.q_d, g.qdot_d, terms);
      const VectorN tau = terms.M * g.qddot_d + terms.C + terms.G;
      for (int j = 0; j < n; ++j) peak[j] = std::max(peak[j], std::abs(tau[j]));
    }
    const OrbitSummary check = checkOrbit(*s.robot, design, 200);
    INFO(s.file << ": period " << gait.stepDuration(0) << " vs " << check.step_period_s);
    CHECK(gait.stepDuration(0) == Approx(check.step_period_s).epsilon(1e-4));
    // Joint 0 is passive: its torque vanishes on the orbit (what is left comes from interpolating
    // the tabulated orbit in time).
    const double largest = *std::max_element(peak.begin(), peak.end());
    CHECK(peak[0] < 1e-2 * largest);
    for (int j = 1; j < n; ++j) {
      INFO("joint " << j << ": peak torque " << peak[j] << " vs design " << check.peak_torque_Nm[j]);
      CHECK(peak[j] == Approx(check.peak_torque_Nm[j]).margin(1e-3 * (1 + check.peak_torque_Nm[j])).epsilon(1e-2));
    }
  }
}

namespace {

// One step of the full nominal dynamics with the passive contact and the outputs held on the
// constraints: joints 1..n-1 accelerate as commanded (what every controller achieves on the
// nominal plant), U_a = qdd_d + kd (qdot_d - qdot) + kp (q_d - q), and joint 0 follows row 0 of the
// dynamics with tau_0 = 0. RK4 at a fixed step, the touchdown (swing contact reaching the ground
// moving down, past mid-step) located by bisection to 1e-13 s, then the impact and the exchange.
struct StepEnd {
  VectorN q, qdot;  // after the impact, in the new stance's coordinates
  double duration = 0.0;
};

StepEnd simulateOneStep(const ZeroDynamicsGait& gait, const NominalModel& dyn, VectorN q, VectorN qdot) {
  const int n = dyn.dof();
  DynamicsTerms terms(n);
  const auto accel = [&](const VectorN& qq, const VectorN& qd) {
    dyn.terms(qq, qd, terms);
    const GaitSample ref = gait.sampleAtState(0, 0.0, qq, qd, terms);
    VectorN qdd(n);
    for (int j = 1; j < n; ++j)
      qdd[j] = ref.qddot_d[j] + 40.0 * (ref.qdot_d[j] - qd[j]) + 400.0 * (ref.q_d[j] - qq[j]);
    double rhs = -terms.C[0] - terms.G[0];
    for (int j = 1; j < n; ++j) rhs -= terms.M(0, j) * qdd[j];
    qdd[0] = rhs / terms.M(0, 0);
    return qdd;
  };
  const auto rk4 = [&](VectorN& qq, VectorN& qd, double h) {
    const VectorN k1q = qd, k1v = accel(qq, qd);
    const VectorN k2q = qd + 0.5 * h * k1v, k2v = accel(qq + 0.5 * h * k1q, k2q);
    const VectorN k3q = qd + 0.5 * h * k2v, k3v = accel(qq + 0.5 * h * k2q, k3q);
    const VectorN k4q = qd + h * k3v, k4v = accel(qq + h * k3q, k4q);
    qq += h / 6.0 * (k1q + 2 * k2q + 2 * k3q + k4q);
    qd += h / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v);
  };
  const ChainModel& chain = dyn.chain();
  const auto height = [&](const VectorN& qq) { return forwardKinematics(chain, qq).swing_contact.y(); };
  const double h = 1e-4;
  double t = 0.0;
  for (int k = 0; k < 1000000; ++k) {
    VectorN q1 = q, v1 = qdot;
    rk4(q1, v1, h);
    const bool late = gait.constraints().normalizedPhase(gait.constraints().phase(q1)) > 0.5;
    if (late && height(q1) <= 0.0) {
      double lo = 0.0, hi = h;  // the crossing is inside this step
      while (hi - lo > 1e-13) {
        const double mid = 0.5 * (lo + hi);
        VectorN qm = q, vm = qdot;
        rk4(qm, vm, mid);
        (height(qm) > 0.0 ? lo : hi) = mid;
      }
      rk4(q, qdot, hi);
      t += hi;
      break;
    }
    q = q1;
    qdot = v1;
    t += h;
  }
  const ImpactResult impact = touchdownImpact(chain, chain.mass_nominal_kg, q, qdot);
  StepEnd end;
  exchangeStance(chain, q, impact.qdot_plus, end.q, end.qdot);
  end.duration = t;
  return end;
}

double zetaOf(const NominalModel& dyn, const VectorN& q, const VectorN& qdot) {
  DynamicsTerms terms(dyn.dof());
  dyn.terms(q, qdot, terms);
  const double sigma = terms.M.row(0).dot(qdot);
  return 0.5 * sigma * sigma;
}

}  // namespace

TEST_CASE("one simulated step from the fixed point returns to it, the multiplier matches the return map's slope") {
  for (const Shipped& s : shipped()) {
    const PeriodicGaitDesign design = readGaitFile(s.file, *s.robot);
    const ZeroDynamicsGait gait(RobotModel::make(*s.robot), design, 2, s.file);
    const NominalModel dyn(*s.robot, Stance::Right);
    const GaitSample start = gait.sample(0, 0.0);
    const double zeta_star = gait.zetaFixed();
    REQUIRE(zetaOf(dyn, start.q_d, start.qdot_d) == Approx(zeta_star).epsilon(1e-9));
    const StepEnd end = simulateOneStep(gait, dyn, start.q_d, start.qdot_d);
    const double zeta_after = zetaOf(dyn, end.q, end.qdot);
    INFO(s.file << ": zeta* " << zeta_star << ", after one step " << zeta_after << ", step " << end.duration << " s vs "
                << gait.stepDuration(0));
    CHECK(std::abs(zeta_after - zeta_star) / zeta_star < 1e-6);
    CHECK((end.q - start.q_d).cwiseAbs().maxCoeff() < 1e-6);
    CHECK((end.qdot - start.qdot_d).cwiseAbs().maxCoeff() < 1e-6 * (1 + start.qdot_d.cwiseAbs().maxCoeff()));
    CHECK(end.duration == Approx(gait.stepDuration(0)).epsilon(1e-5));
    // The return map's slope by central differences in zeta+ (velocities scaled on the surface).
    const double eps = 1e-3;
    double zeta_next[2];
    for (int side = 0; side < 2; ++side) {
      const double factor = std::sqrt(1.0 + (side ? eps : -eps));
      const StepEnd e = simulateOneStep(gait, dyn, start.q_d, start.qdot_d * factor);
      zeta_next[side] = zetaOf(dyn, e.q, e.qdot);
    }
    const double slope = (zeta_next[1] - zeta_next[0]) / (2 * eps * zeta_star);
    INFO("multiplier " << gait.multiplier() << ", slope from simulation " << slope);
    CHECK(slope == Approx(gait.multiplier()).epsilon(1e-4));
  }
}

TEST_CASE("the shipped gaits satisfy their design on a fine grid, and their record is what they are") {
  for (const Shipped& s : shipped()) {
    const PeriodicGaitDesign design = readGaitFile(s.file, *s.robot);
    // Between the design grid's points constraints may be exceeded a little: the file says which,
    // and nothing is exceeded by more than 5% of its scale (0.05 rad for a joint limit, 5% of the
    // weight for a force).
    std::vector<std::string> violations;
    const OrbitSummary fine = checkOrbit(*s.robot, design, 400, &violations, 5e-2);
    std::string text;
    for (const std::string& v : violations) text += v + "; ";
    INFO(s.file << ": " << text << " (recorded: " << design.orbit.between_grid_excess << ")");
    CHECK(violations.empty());
    // The record is the verification on its own grid (20 times the design's mesh); a collocated
    // design's adds how far its collocated period lies from the orbit's.
    REQUIRE(design.orbit.check_intervals == verificationIntervals(design.solver.mesh_intervals));
    std::vector<std::string> recorded;
    const OrbitSummary verification = checkOrbit(*s.robot, design, design.orbit.check_intervals, &recorded);
    std::string recorded_text;
    for (const std::string& v : recorded) recorded_text += (recorded_text.empty() ? "" : "; ") + v;
    CHECK(design.orbit.between_grid_excess.rfind(recorded_text, 0) == 0);
    CHECK(design.orbit.max_between_grid_excess >= verification.max_between_grid_excess);
    CHECK(design.orbit.max_between_grid_excess <= kMeshRefinementExcess);
    // The floor's limits in the simulation (mu = 0.6, the scenarios' default; F_y > 0) hold
    // everywhere on the fine grid, not only at the design's points (a design may ask for a margin).
    // The design's own bounds to the fine grid's quadrature: a collocated design holds them at its
    // nodes and midpoints, where its multiplier and impulse sit on their bounds (measured on 400
    // intervals: 1.3e-8 and 1.5e-5 relative above them for the nine-link gait).
    const double floor_mu = 0.6;
    CHECK(fine.multiplier < design.request.multiplier_bound * (1 + 1e-6));
    CHECK(fine.peak_friction_ratio <= floor_mu);
    CHECK(fine.min_normal_force_N > 0.0);
    CHECK(fine.impulse_friction_ratio <= std::min(floor_mu, design.request.max_friction_ratio) * (1 + 5e-5));
    CHECK(fine.old_contact_lift_mps > 0.0);
    // The [orbit] record (made on its check_intervals) equals the recomputation on 400 intervals.
    CHECK(design.orbit.multiplier == Approx(fine.multiplier).epsilon(1e-6));
    CHECK(design.orbit.step_period_s == Approx(fine.step_period_s).epsilon(1e-4));
    CHECK(design.orbit.peak_friction_ratio == Approx(fine.peak_friction_ratio).epsilon(5e-3));  // 200 vs 400 intervals
    CHECK(design.orbit.step_length_m == Approx(design.request.step_length_m).epsilon(1e-6));
    // The file reads back to the same text: every number round-trips.
    CHECK(gaitFileText(design, *s.robot) == biped::readTextFile(s.file).value_or(""));
  }
}

TEST_CASE("gait optimisation is deterministic and regenerates the shipped RABBIT gait") {
  const RobotDescription& robot = gait_test::rabbit();
  const std::string file = std::string(BIPED_SOURCE_DIR) + "/gaits/periodic/rabbit.toml";
  const PeriodicGaitDesign shipped_design = readGaitFile(file, robot);
  const PeriodicGaitDesign a = optimizeGait(robot, shipped_design.request);
  const PeriodicGaitDesign b = optimizeGait(robot, shipped_design.request);
  CHECK(a.alpha == b.alpha);
  CHECK(a.solver.evaluations == b.solver.evaluations);
  // The same coefficients as the shipped file, to the last digit it records.
  CHECK((a.alpha - shipped_design.alpha).cwiseAbs().maxCoeff() < 1e-12);
  CHECK(a.theta_minus_rad == Approx(shipped_design.theta_minus_rad).epsilon(1e-12));
}

TEST_CASE("gait design and gait files refuse what cannot be posed, naming it") {
  const RobotDescription& robot = gait_test::rabbit();
  GaitDesignRequest r;
  r.degree = 2;
  CHECK_THROWS_WITH(optimizeGait(robot, r), Catch::Contains("degree 2 is not valid"));
  r = GaitDesignRequest{};
  r.grid_intervals = 7;
  CHECK_THROWS_WITH(optimizeGait(robot, r), Catch::Contains("grid_intervals 7"));
  r = GaitDesignRequest{};
  r.step_length_m = -0.1;
  CHECK_THROWS_WITH(optimizeGait(robot, r), Catch::Contains("step_length"));
  r = GaitDesignRequest{};
  r.objective = GaitObjective::PeakTorque;
  CHECK_THROWS_WITH(optimizeGait(robot, r), Catch::Contains("objective peak-torque is for --method collocation"));
  // A step the legs cannot reach: no feasible point, reported with the violated constraints.
  r = GaitDesignRequest{};
  r.step_length_m = 3.0;
  r.max_evaluations = 200;
  bool refused = false;
  try {
    const PeriodicGaitDesign d = optimizeGait(robot, r);
    refused = d.solver.active_constraint.find("violated") != std::string::npos;
    INFO(d.solver.active_constraint);
  } catch (const GaitDesignError& e) {
    refused = std::string(e.what()).find("step length") != std::string::npos;
  }
  CHECK(refused);
  // Gait files: the wrong robot, a missing joint, a bad number.
  const std::string file = std::string(BIPED_SOURCE_DIR) + "/gaits/periodic/rabbit.toml";
  CHECK_THROWS_WITH(readGaitFile(file, gait_test::robot()), Catch::Contains("not 'nine_link'"));
  const PeriodicGaitDesign d = readGaitFile(file, robot);
  std::string text = gaitFileText(d, robot);
  const std::string path = "/tmp/biped_test_gait_file.toml";
  const auto write = [&](const std::string& t) {
    std::ofstream(path) << t;
  };
  // Each refusal at the line of the offending value: FILE:LINE: KEY.PATH: message.
  const auto refusedAt = [&](const std::string& from, const std::string& to, const std::string& message) {
    std::string broken = text;
    const std::size_t at = broken.find(from);
    REQUIRE(at != std::string::npos);
    broken.replace(at, from.size(), to);
    write(broken);
    CHECK_THROWS_AS(readGaitFile(path, robot), GaitFileError);
    CHECK_THROWS_WITH(readGaitFile(path, robot), path + ":" + biped::test::lineOf(broken, to) + ": " + message);
  };
  refusedAt("swing_knee = [", "swing_knne = [",
            "constraints.alpha.swing_knne: unknown key; valid keys here: stance_knee, stance_hip, swing_hip, swing_knee; "
            "did you mean 'swing_knee'?");
  refusedAt("theta_minus = 1", "theta_minus = \"x\" #", "constraints.theta_minus: must be a number, not a string");
  refusedAt("degree = 5\ngrid", "degree = \"five\"\ngrid", "request.degree: must be an integer, not a string");
  refusedAt("degree = 5\ngrid", "degree = 5.5\ngrid", "request.degree = 5.5 is not an integer; valid: integer in [3, 12]");
  refusedAt("delta = ", "dleta = ", "orbit.dleta: unknown key; valid keys here: check_intervals, multiplier, delta, "
            "zeta_plus, thetadot_plus, step_period, step_length, speed, min_normal_force, peak_friction_ratio, "
            "impulse_friction_ratio, old_contact_lift, min_swing_clearance, cost, cost_of_transport, "
            "max_between_grid_excess, between_grid_excess, peak_torque; did you mean 'delta'?");
  refusedAt("objective = \"torque-squared\"", "objective = \"work\"",
            "request.objective: 'work' is not an objective; valid: torque-squared, cost-of-transport, peak-torque");
  refusedAt("robot_torque_limits = true", "robot_torque_limits = 1",
            "request.robot_torque_limits: must be a boolean: true or false, not an integer");
  refusedAt("max_mesh_refinements = 2", "max_mesh_refinements = 9",
            "request.max_mesh_refinements = 9 is out of range; valid: [0, 4]");
  refusedAt("peak_torque = [", "peak_torque = [\"high\", ", "orbit.peak_torque[0]: must be a number, not a string");
  refusedAt("starts = 1", "restarts = 1", "solver.restarts: unknown key; valid keys here: evaluations, starts, "
            "mesh_intervals, time, max_violation, name, status, active_constraints; did you mean 'starts'?");
  refusedAt("\nevaluations = ", "\nevaluations = [2] # ", "solver.evaluations: must be an integer, not an array");
  CHECK_THROWS_WITH(readGaitFile("/nonexistent/gait.toml", robot), Catch::Contains("cannot open"));
  std::remove(path.c_str());
}

TEST_CASE("released at rest, the walk's first impact lands where the Poincare map says, then converges") {
  const Shipped s = shipped().front();  // RABBIT
  const PeriodicGaitDesign design = readGaitFile(s.file, *s.robot);
  const ZeroDynamicsGait gait(RobotModel::make(*s.robot), design, 4, s.file, ZeroDynamicsGait::Start::Rest);
  const NominalModel dyn(*s.robot, Stance::Right);
  const GaitSample start = gait.sample(0, 0.0);
  CHECK(start.qdot_d.cwiseAbs().maxCoeff() == 0.0);
  // The release point is past the top of V_Z: gravity turns the robot forward from rest.
  const double theta0 = gait.releasePhase();
  const VirtualConstraints& vc = gait.constraints();
  CHECK(vc.normalizedPhase(theta0) > 0.0);
  CHECK(vc.normalizedPhase(theta0) < 1.0);
  const double v0 = zeroDynamicsPotential(dyn, vc, theta0, 400), v_minus = zeroDynamicsPotential(dyn, vc, vc.thetaMinus(), 400);
  StepEnd end = simulateOneStep(gait, dyn, start.q_d, start.qdot_d);
  double zeta = zetaOf(dyn, end.q, end.qdot);
  const double delta2 = gait.multiplier();
  INFO("zeta after the first step " << zeta << ", predicted " << delta2 * (v0 - v_minus) << ", zeta* " << gait.zetaFixed());
  CHECK(zeta == Approx(delta2 * (v0 - v_minus)).epsilon(1e-5));
  CHECK(gait.stepDuration(0) == Approx(end.duration).epsilon(1e-3));
  // Each further step shrinks the distance to zeta* by delta^2.
  for (int k = 0; k < 3; ++k) {
    const double before = zeta;
    end = simulateOneStep(gait, dyn, end.q, end.qdot);
    zeta = zetaOf(dyn, end.q, end.qdot);
    CHECK((zeta - gait.zetaFixed()) / (before - gait.zetaFixed()) == Approx(delta2).epsilon(1e-4));
  }
}

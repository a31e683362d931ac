// The contact torque filter and its quadratic program: the dense QP solver against an exhaustive
// search of active sets on random programs (and an infeasible one), the nominal contact-force map
// against the ground force the plant's dynamics compute, and the filter itself on the shipped
// robots: its torque keeps the predicted ground force in its cone and above its floor within the
// torque limits, is the nearest such torque in its metric (the program's optimality conditions),
// leaves a command that already satisfies everything untouched, and allocates nothing per sample.
#include "support/allocation_counter.hpp"
#include "controller_test_support.hpp"
#include "controllers/contact_torque_filter.hpp"
#include "controllers/dense_qp.hpp"

#include <catch2/catch.hpp>

#include <Eigen/LU>

#include <random>

using namespace biped;

namespace {

// The optimum by brute force: every set of at most n constraints held at equality, its KKT system
// solved; the unique point that satisfies every constraint with non-negative multipliers.
bool bruteForceQp(const MatrixN& G, const VectorN& a, const QpMatrix& C, const QpVector& b, VectorN& best) {
  const int n = static_cast<int>(G.rows()), m = static_cast<int>(C.cols());
  for (int mask = 0; mask < (1 << m); ++mask) {
    std::vector<int> set;
    for (int i = 0; i < m; ++i)
      if (mask & (1 << i)) set.push_back(i);
    const int q = static_cast<int>(set.size());
    if (q > n) continue;
    Eigen::MatrixXd kkt = Eigen::MatrixXd::Zero(n + q, n + q);
    Eigen::VectorXd rhs(n + q);
    kkt.topLeftCorner(n, n) = G;
    rhs.head(n) = -a;
    for (int j = 0; j < q; ++j) {
      kkt.block(0, n + j, n, 1) = -C.col(set[j]);
      kkt.block(n + j, 0, 1, n) = C.col(set[j]).transpose();
      rhs[n + j] = b[set[j]];
    }
    Eigen::FullPivLU<Eigen::MatrixXd> lu(kkt);
    if (lu.rank() < n + q) continue;
    const Eigen::VectorXd sol = lu.solve(rhs);
    if ((sol.tail(q).array() < -1e-9).any()) continue;
    bool feasible = true;
    for (int i = 0; i < m; ++i) feasible = feasible && C.col(i).dot(sol.head(n)) - b[i] >= -1e-9;
    if (!feasible) continue;
    best = sol.head(n);
    return true;
  }
  return false;
}

}  // namespace

TEST_CASE("dense QP: the Goldfarb-Idnani solution equals an exhaustive search of the active sets") {
  std::mt19937 rng(20261224);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  DenseQp qp;
  int with_active = 0, infeasible = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const int n = 2 + trial % 4, m = 3 + trial % 7;
    MatrixN root(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) root(i, j) = u(rng);
    const MatrixN G = root * root.transpose() + 0.1 * MatrixN::Identity(n, n);
    VectorN a(n);
    for (int i = 0; i < n; ++i) a[i] = 3.0 * u(rng);
    QpMatrix C(n, m);
    QpVector b(m);
    for (int i = 0; i < m; ++i) {
      for (int r = 0; r < n; ++r) C(r, i) = u(rng);
      b[i] = u(rng) - 0.3;  // some programs have no solution
    }
    VectorN x, expected;
    const DenseQpResult result = qp.solve(G, a, C, b, x);
    INFO("trial " << trial << ", n " << n << ", m " << m);
    const bool found = bruteForceQp(G, a, C, b, expected);
    if (result.status == DenseQpResult::Status::Infeasible) {
      CHECK_FALSE(found);
      ++infeasible;
      continue;
    }
    REQUIRE(result.status == DenseQpResult::Status::Optimal);
    // The optimality conditions, a certificate of their own: feasible, multipliers non-negative
    // and zero where a constraint is slack, G x + a = C lambda.
    // Tolerances in the program's own scale: random constraints can be nearly dependent.
    const QpVector& lambda = qp.multipliers();
    const double scale = (1.0 + x.norm()) * (1.0 + lambda.lpNorm<Eigen::Infinity>());
    for (int i = 0; i < m; ++i) {
      const double slack = C.col(i).dot(x) - b[i];
      CHECK(slack >= -1e-9 * (1.0 + x.norm()));
      CHECK(lambda[i] >= 0.0);
      CHECK(lambda[i] * slack <= 1e-9 * scale);
    }
    CHECK((G * x + a - C * lambda).norm() <= 1e-9 * scale);
    // A degenerate optimum (more than n constraints through one point) can escape the search.
    if (found) CHECK((x - expected).norm() <= 1e-7 * (1.0 + expected.norm()));
    with_active += result.active > 0 ? 1 : 0;
  }
  INFO(with_active << " with active constraints, " << infeasible << " infeasible");
  CHECK(with_active > 1000);  // the constraints mattered in most programs
  CHECK(infeasible > 100);
}

TEST_CASE("dense QP: a feasible unconstrained minimum takes no step, and contradictory constraints are infeasible") {
  DenseQp qp;
  MatrixN G = MatrixN::Identity(2, 2);
  VectorN a(2);
  a << -1.0, 2.0;
  QpMatrix C(2, 2);
  QpVector b(2);
  C << 1.0, 0.0, 0.0, 1.0;
  b << -5.0, -5.0;
  VectorN x;
  DenseQpResult r = qp.solve(G, a, C, b, x);
  CHECK(r.status == DenseQpResult::Status::Optimal);
  CHECK(r.iterations == 0);
  CHECK(x == -a);
  // x_0 >= 1 and -x_0 >= 0.
  C << 1.0, -1.0, 0.0, 0.0;
  b << 1.0, 0.0;
  r = qp.solve(G, a, C, b, x);
  CHECK(r.status == DenseQpResult::Status::Infeasible);
  CHECK_THROWS_WITH(qp.solve(-G, a, C, b, x), Catch::Contains("not positive definite"));
}

TEST_CASE("the nominal contact-force map gives the ground force of the dynamics at every acceleration") {
  std::mt19937 rng(7);
  for (const RobotDescription* robot : test::shippedRobots())
    for (Stance stance : {Stance::Right, Stance::Left}) {
      const BipedDynamics dynamics = test::nominalDynamics(stance, *robot);
      const NominalModel model = dynamics.nominalModel();
      const int n = dynamics.dof();
      ActualMasses masses;
      masses.kg = dynamics.chain().mass_nominal_kg;
      BipedDynamics::ContactScratch scratch;
      ContactForceMap map;
      for (int trial = 0; trial < 20; ++trial) {
        const VectorN q = test::testPosture(*robot) + test::uniformVector(rng, 0.3, n);
        const VectorN qdot = test::uniformVector(rng, 3.0, n);
        const VectorN qdd = test::uniformVector(rng, 50.0, n);
        model.contactForceMap(q, qdot, map);
        const Point2 expected = dynamics.contactForce(masses, q, qdot, qdd, scratch);
        const Eigen::Vector2d got = map.f + map.J * qdd;
        INFO(robot->name << " trial " << trial);
        CHECK((got - Eigen::Vector2d(expected.x(), expected.y())).norm() <= 1e-9 * (1.0 + expected.norm()));
      }
    }
}

namespace {

struct FilterCase {
  ControlInput in;
  VectorN tau;
};

FilterCase randomCase(const BipedDynamics& dynamics, std::mt19937& rng, double torque_scale) {
  const int n = dynamics.dof();
  FilterCase c;
  c.in.q = test::testPosture(dynamics.robot()) + test::uniformVector(rng, 0.2, n);
  c.in.qdot = test::uniformVector(rng, 2.0, n);
  c.in.nominal = DynamicsTerms(n);
  dynamics.nominal(c.in.q, c.in.qdot, c.in.nominal);
  c.tau = test::uniformVector(rng, torque_scale, n);
  c.tau[0] = 0.0;
  return c;
}

Eigen::Vector2d predictedForce(const NominalModel& model, const ControlInput& in, const VectorN& tau) {
  const VectorN qdd = in.nominal.M.llt().solve(tau - in.nominal.C - in.nominal.G - in.nominal.F);
  ContactForceMap map;
  model.contactForceMap(in.q, in.qdot, map);
  return map.f + map.J * qdd;
}

}  // namespace

TEST_CASE("the contact torque filter keeps the predicted ground force in its cone within the torque limits") {
  std::mt19937 rng(11);
  const ContactTorqueFilterSettings settings{0.45, 0.2};
  for (const RobotDescription* robot : test::shippedRobots()) {
    RobotDescription limited = *robot;
    for (std::size_t j = 1; j < limited.joints.size(); ++j) limited.joints[j].torque_limit_Nm = 150.0;
    const BipedDynamics dynamics(limited, limited.reference_stance, {0.0, 0.0});
    const NominalModel model = dynamics.nominalModel();
    const int n = dynamics.dof();
    const double weight = dynamics.chain().mass_nominal_kg.sum() * limited.gravity_mps2;
    ContactTorqueFilter filter(settings);
    int changed = 0, relaxed = 0;
    for (int trial = 0; trial < 200; ++trial) {
      FilterCase c = randomCase(dynamics, rng, 400.0);
      const VectorN command = c.tau;
      VectorN tau = c.tau;
      const ContactTorqueFilterReport report = filter.apply(model, c.in, tau);
      INFO(robot->name << " trial " << trial);
      CHECK(tau[0] == 0.0);
      CHECK((tau.tail(n - 1).cwiseAbs().array() <= 150.0 + 1e-9).all());
      const Eigen::Vector2d force = predictedForce(model, c.in, tau);
      if (report.relaxed) {
        ++relaxed;
        continue;
      }
      CHECK(force.y() >= 0.2 * weight - 1e-6 * weight);
      CHECK(std::abs(force.x()) <= 0.45 * force.y() + 1e-6 * weight);
      if (report.active_constraints == 0) {
        CHECK(tau == command);  // untouched
        continue;
      }
      ++changed;
      // The nearest: no feasible point on a small random step away is nearer in the metric.
      const MatrixN inverse = c.in.nominal.M.inverse();
      const MatrixN W = inverse.bottomRightCorner(n - 1, n - 1);
      const auto distance = [&](const VectorN& t) {
        const VectorN d = t.tail(n - 1) - command.tail(n - 1);
        return d.dot(W * d);
      };
      for (int probe = 0; probe < 50; ++probe) {
        VectorN other = tau + 0.5 * test::uniformVector(rng, 1.0, n);
        other[0] = 0.0;
        const Eigen::Vector2d f = predictedForce(model, c.in, other);
        const bool feasible = (other.tail(n - 1).cwiseAbs().array() <= 150.0).all() && f.y() >= 0.2 * weight &&
                              std::abs(f.x()) <= 0.45 * f.y();
        if (feasible) CHECK(distance(other) >= distance(tau) - 1e-9 * (1.0 + distance(tau)));
      }
    }
    INFO(robot->name << ": " << changed << " changed, " << relaxed << " relaxed");
    CHECK(changed > 20);
  }
}

TEST_CASE("the contact torque filter allocates nothing per sample and reports through the law's diagnostics") {
  std::mt19937 rng(3);
  const BipedDynamics dynamics = test::nominalDynamics(Stance::Right);
  const NominalModel model = dynamics.nominalModel();
  ControllerRegistry registry = test::builtinRegistry(test::nineLinkRobot());
  ContactTorqueFilteredController controller(registry.create("ctc", {}), ContactTorqueFilterSettings{});
  controller.reset(model, true);
  const std::vector<std::string>& names = controller.diagnosticNames();
  const std::size_t law_count = registry.create("ctc", {})->diagnosticNames().size();
  REQUIRE(names.size() == law_count + 3);
  CHECK(names[law_count] == "filter_active");
  CHECK(names[law_count + 2] == "filter_change_Nm");
  FilterCase c = randomCase(dynamics, rng, 1.0);
  c.in.reference.q = c.in.q + test::uniformVector(rng, 0.05, 9);
  c.in.reference.qdot = VectorN::Zero(9);
  c.in.reference.qddot = VectorN::Zero(9);
  ControlOutput out;
  std::vector<double> diagnostics;
  controller.computeControl(c.in, out);
  controller.diagnostics(diagnostics);
  const long before = test::heapAllocations();
  for (int k = 0; k < 50; ++k) {
    c.in.q[3] += 1e-3;
    dynamics.nominal(c.in.q, c.in.qdot, c.in.nominal);
    controller.computeControl(c.in, out);
    controller.diagnostics(diagnostics);
  }
  CHECK(test::heapAllocations() - before == 0);
  REQUIRE(diagnostics.size() == law_count + 3);
  CHECK(diagnostics[law_count] > 0);  // a 0.05 rad error at CTC's gains asks more than the limits give
  CHECK((out.tau.tail(8).cwiseAbs().array() <= 250.0 + 1e-9).all());
  CHECK_THROWS_WITH(ContactTorqueFilter(ContactTorqueFilterSettings{0.0, 0.2}), Catch::Contains("friction ratio"));
}

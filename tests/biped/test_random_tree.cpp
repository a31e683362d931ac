// The closed-form dynamics of any planar tree against Simbody's: random trees built in code
// (2..12 links, and kMaxDof), with every link hung on a random earlier one at a random point of
// its frame (off the parent's axis too), centres of mass off the link axes, random signs and
// offsets on every joint. They exercise what the shipped robots do not: the across terms S and
// h~ of biped/dynamics/planar_dynamics.cpp, branching trees, and joint 0's sign and offset.
#include "biped/dynamics/biped_dynamics.hpp"
#include "biped/dynamics/planar_dynamics.hpp"
#include "biped/plants/simbody_biped.hpp"
#include "fixtures.hpp"
#include "robot_test_support.hpp"

#include <catch2/catch.hpp>

#include <Eigen/Cholesky>

#include <cmath>
#include <random>

using namespace biped;
using biped::test::relativeError;

namespace {

constexpr double kPi = 3.14159265358979323846;

struct Worst {
  double M = 0, C = 0, G = 0, kinetic = 0, potential = 0, position = 0;
};

// Closed form against Simbody at random states of one robot and stance, relative 1e-9.
void compareWithSimbody(const RobotDescription& robot, Stance stance, std::mt19937& rng, int trials, Worst& worst) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const ChainModel chain = buildChainModel(robot, stance);
  const int n = chain.n;
  SimbodyBiped model(robot, stance, {0.0, 0.0}, SimbodyBiped::PlantForce::None);
  double mass_height = 0;  // scale of the potential energy: sum of m g over the tree's reach
  double reach = 0;
  for (int i = 0; i < n; ++i) reach += chain.length_m[i] + robot.joints[i].attach_m.norm() + robot.links[i].com_m.norm();
  for (int i = 0; i < n; ++i) mass_height += chain.mass_nominal_kg[i] * robot.gravity_mps2 * reach;
  for (int trial = 0; trial < trials; ++trial) {
    VectorN q(n), qdot(n);
    for (int i = 0; i < n; ++i) {
      q[i] = kPi * u(rng);
      qdot[i] = 3.0 * u(rng);
    }
    INFO(robot.name << " (" << n << " links), " << toString(stance) << " trial " << trial << "\nq = "
                    << q.transpose() << "\nqdot = " << qdot.transpose());
    SimTK::State s = model.makeState(q, qdot);
    model.system().realize(s, SimTK::Stage::Velocity);
    DynamicsTerms closed(n);
    computeChainDynamics(chain, chain.mass_nominal_kg, robot.gravity_mps2, q, qdot, closed);
    const MatrixN m_simbody = model.massMatrix(s);
    const VectorN c_simbody = model.coriolis(s), g_simbody = model.gravity(s);
    const double e_m = relativeError(closed.M, m_simbody), e_c = relativeError(closed.C, c_simbody),
                 e_g = relativeError(closed.G, g_simbody);
    INFO("M error " << e_m << ", C error " << e_c << ", G error " << e_g);
    CHECK(e_m < 1e-9);
    CHECK(e_c < 1e-9);
    CHECK(e_g < 1e-9);
    worst.M = std::max(worst.M, e_m);
    worst.C = std::max(worst.C, e_c);
    worst.G = std::max(worst.G, e_g);
    // The nominal terms of the dynamics interface are the same closed form.
    const BipedDynamics& dyn = model.dynamics();
    DynamicsTerms nominal(n);
    dyn.nominal(q, qdot, nominal);
    CHECK(relativeError(nominal.M, closed.M) < 1e-14);
    CHECK(relativeError(nominal.C, closed.C) < 1e-13);
    CHECK(relativeError(nominal.G, closed.G) < 1e-13);
    // Energies.
    const double t_closed = chainKineticEnergy(chain, chain.mass_nominal_kg, q, qdot);
    const double v_closed = chainPotentialEnergy(chain, chain.mass_nominal_kg, robot.gravity_mps2, q);
    const double e_t = std::abs(t_closed - model.kineticEnergy(s)) / std::max(1e-12, std::abs(model.kineticEnergy(s)));
    const double e_v = std::abs(v_closed - model.potentialEnergy(s)) / mass_height;
    INFO("T " << t_closed << " vs " << model.kineticEnergy(s) << ", V " << v_closed << " vs " << model.potentialEnergy(s));
    CHECK(e_t < 1e-9);
    CHECK(e_v < 1e-9);
    CHECK(t_closed == Approx(0.5 * qdot.dot(closed.M * qdot)).epsilon(1e-12));
    worst.kinetic = std::max(worst.kinetic, e_t);
    worst.potential = std::max(worst.potential, e_v);
    // Where Simbody has the bodies: the closed-form kinematics.
    const Posture p = forwardKinematics(chain, q);
    for (int i = 0; i < n; ++i) {
      const auto& body = model.matter().getMobilizedBody(SimTK::MobilizedBodyIndex(i + 1));
      const SimTK::Vec3 origin = body.getBodyOriginLocation(s);
      const SimTK::Vec3 com = body.findMassCenterLocationInGround(s);
      const double e_p = std::max((Point2(origin[0], origin[1]) - p.joint[i]).norm(),
                                  (Point2(com[0], com[1]) - p.com[i]).norm());
      CHECK(e_p < 1e-12);
      worst.position = std::max(worst.position, e_p);
    }
  }
}

}  // namespace

TEST_CASE("random planar trees: the closed-form M, C, G and energies are Simbody's") {
  std::mt19937 rng(20240611);
  Worst worst;
  int trees = 0;
  for (int k = 0; k < 40; ++k) {
    const int links = std::uniform_int_distribution<int>(2, 12)(rng);
    const RobotDescription robot = test::randomTree(rng, links);
    REQUIRE(buildChainModel(robot, Stance::Right).has_across);
    compareWithSimbody(robot, Stance::Right, rng, 5, worst);
    ++trees;
  }
  for (int k = 0; k < 3; ++k) compareWithSimbody(test::randomTree(rng, kMaxDof), Stance::Right, rng, 5, worst);
  INFO("worst relative errors over " << trees + 3 << " trees: M " << worst.M << ", C " << worst.C << ", G " << worst.G
                                     << ", T " << worst.kinetic << ", V " << worst.potential << "; positions "
                                     << worst.position << " m");
  CHECK(worst.M < 1e-9);
  CHECK(worst.C < 1e-9);
  CHECK(worst.G < 1e-9);
}

TEST_CASE("a mirror-image biped with off-axis centres of mass: closed form and Simbody agree in both stances") {
  // The generated sixteen-link biped (kMaxDof links, a head off the path): the mirrored stance
  // puts the other leg's physical links on the same geometry.
  const RobotDescription robot = parseRobotDescription(test::generatedBipedText(7, true), "generated_16");
  REQUIRE(robot.dof() == kMaxDof);
  std::mt19937 rng(5);
  Worst worst;
  for (Stance stance : {Stance::Right, Stance::Left}) compareWithSimbody(robot, stance, rng, 10, worst);
  INFO("worst relative errors: M " << worst.M << ", C " << worst.C << ", G " << worst.G);
  CHECK(worst.M < 1e-9);
}

TEST_CASE("random planar trees: M is symmetric positive definite and C is quadratic in qdot") {
  std::mt19937 rng(77);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 20; ++k) {
    const RobotDescription robot = test::randomTree(rng, std::uniform_int_distribution<int>(2, 12)(rng));
    const ChainModel chain = buildChainModel(robot, Stance::Right);
    const int n = chain.n;
    VectorN q(n), qdot(n);
    for (int i = 0; i < n; ++i) {
      q[i] = kPi * u(rng);
      qdot[i] = 2.0 * u(rng);
    }
    INFO(n << " links");
    DynamicsTerms a(n), b(n);
    computeChainDynamics(chain, chain.mass_nominal_kg, robot.gravity_mps2, q, qdot, a);
    computeChainDynamics(chain, chain.mass_nominal_kg, robot.gravity_mps2, q, VectorN(-2.0 * qdot), b);
    CHECK((a.M - a.M.transpose()).cwiseAbs().maxCoeff() <= 1e-14 * a.M.cwiseAbs().maxCoeff());
    CHECK(Eigen::LLT<Eigen::MatrixXd>(Eigen::MatrixXd(a.M)).info() == Eigen::Success);
    CHECK(relativeError(b.C, VectorN(4.0 * a.C)) < 1e-13);
    CHECK(b.G == a.G);
    CHECK(b.M == a.M);
    // G is the gradient of the potential energy.
    const double h = 1e-6;
    for (int j = 0; j < n; ++j) {
      VectorN plus = q, minus = q;
      plus[j] += h;
      minus[j] -= h;
      const double dv = (chainPotentialEnergy(chain, chain.mass_nominal_kg, robot.gravity_mps2, plus) -
                         chainPotentialEnergy(chain, chain.mass_nominal_kg, robot.gravity_mps2, minus)) / (2 * h);
      CHECK(std::abs(dv - a.G[j]) < 1e-6 * std::max(1.0, a.G.cwiseAbs().maxCoeff()));
    }
  }
}

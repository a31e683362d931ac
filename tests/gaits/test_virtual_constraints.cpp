// Virtual constraints on a phase variable (gaits/virtual_constraints.hpp): the surface q(theta)
// satisfies both the phase definition and the outputs, Lambda is its derivative, and ill-posed
// constraints are refused by name.
#include "biped/model/chain_geometry.hpp"
#include "gaits/virtual_constraints.hpp"

#include <catch2/catch.hpp>

#include <random>

using namespace biped;
using namespace biped::gaits;

namespace {

// theta: the absolute angle of the stance link (row 0 of the angle map: c = e_0 for both
// shipped robots), or any other linear combination with c_0 != 0.
VirtualConstraints constraints(const RowN& c, std::mt19937& rng, int degree = 5) {
  std::uniform_real_distribution<double> u(-0.8, 0.8);
  BezierCoefficients alpha(c.size() - 1, degree + 1);
  for (int i = 0; i < alpha.rows(); ++i)
    for (int k = 0; k <= degree; ++k) alpha(i, k) = u(rng);
  return VirtualConstraints(c, 1.35, 1.85, BezierCurve(alpha));
}

}  // namespace

TEST_CASE("virtual constraints: on the surface c q = theta and the actuated joints follow b(s)") {
  std::mt19937 rng(3);
  for (const char* file : {"biped/robots/nine_link.toml", "biped/robots/rabbit.toml"}) {
    INFO(file);
    const RobotDescription robot = loadRobotDescription(std::string(BIPED_SOURCE_DIR) + "/" + file);
    const ChainModel chain = buildChainModel(robot, Stance::Right);
    const int n = robot.dof();
    // The hip-line angle is not linear in q; the stance link's absolute angle and a mix are.
    RowN mix = RowN::Zero(n);
    mix[0] = 1.0;
    mix[1] = 0.5;
    for (const RowN& c : {RowN(angleMap(chain).row(0)), mix}) {
      const VirtualConstraints vc = constraints(c, rng);
      for (double theta : {1.35, 1.5, 1.62, 1.85}) {
        const auto p = vc.surface(theta);
        CHECK(vc.phase(p.q) == Approx(theta).margin(1e-14));
        const BezierValue b = vc.outputs().evaluate(vc.normalizedPhase(theta));
        CHECK((p.q.tail(n - 1) - b.b).norm() < 1e-15);
        // Lambda = dq/dtheta and its derivative, against central differences.
        const double h = 1e-6;
        const auto plus = vc.surface(theta + h), minus = vc.surface(theta - h);
        CHECK((p.lambda - (plus.q - minus.q) / (2 * h)).norm() < 1e-8);
        CHECK((p.dlambda - (plus.lambda - minus.lambda) / (2 * h)).norm() < 1e-6);
        CHECK(vc.phaseRate(p.lambda) == Approx(1.0).margin(1e-14));  // thetadot = c Lambda thetadot
      }
    }
  }
}

TEST_CASE("virtual constraints: ill-posed constraints are refused by name") {
  const BezierCurve four(BezierCoefficients::Zero(4, 6));
  RowN c = RowN::Zero(5);
  c[1] = 1.0;
  CHECK_THROWS_WITH(VirtualConstraints(c, 1.0, 2.0, four), Catch::Contains("c_0 = 0"));
  c[0] = 1.0;
  CHECK_THROWS_WITH(VirtualConstraints(c, 1.5, 1.5, four), Catch::Contains("theta+ = theta-"));
  CHECK_THROWS_WITH(VirtualConstraints(RowN::Ones(9), 1.0, 2.0, four), Catch::Contains("one output per actuated joint"));
}

// The dynamics against the independent SymPy derivation (tests/symbolic/derive_dynamics.py),
// for every shipped robot (biped/robots/*.toml, one fixture each): the closed form used by the
// plant and controllers, and Simbody's own M, C, G, for both stances, nominal and actual masses.
#include "biped/dynamics/biped_dynamics.hpp"
#include "biped/dynamics/planar_dynamics.hpp"
#include "biped/plants/simbody_biped.hpp"
#include "fixtures.hpp"

#include <catch2/catch.hpp>

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

using namespace biped;
using biped::test::relativeError;

namespace {

constexpr double kTolerance = 1e-9;        // relative, dynamics terms and energies
constexpr double kPointTolerance = 1e-12;  // m

// Every robot file shipped in biped/robots/, sorted.
const std::vector<std::string>& shippedRobotFiles() {
  static const std::vector<std::string> files = [] {
    std::vector<std::string> out;
    for (const auto& entry : std::filesystem::directory_iterator(std::string(BIPED_SOURCE_DIR) + "/biped/robots"))
      if (entry.path().extension() == ".toml") out.push_back(entry.path().string());
    std::sort(out.begin(), out.end());
    return out;
  }();
  return files;
}

struct ShippedRobot {
  RobotDescription robot;
  test::SymbolicFixture fixture;
};

// Each shipped robot with its fixture (found by the robot's name).
const std::vector<ShippedRobot>& shippedRobots() {
  static const std::vector<ShippedRobot> robots = [] {
    std::vector<ShippedRobot> out;
    for (const std::string& file : shippedRobotFiles()) {
      RobotDescription robot = loadRobotDescription(file);
      test::SymbolicFixture fixture = test::loadSymbolicFixture(robot.name);
      out.push_back({std::move(robot), std::move(fixture)});
    }
    return out;
  }();
  return robots;
}

// Simbody's masses are topology data: a robot whose nominal masses are the case's masses. Position
// p of either stance's tree has the geometry and nominal mass of the reference description's link
// p (the mirror only relabels the physical links), so the masses go to links[p].
RobotDescription robotWithMasses(const RobotDescription& base, const VectorN& masses_chain) {
  RobotDescription r = base;
  for (int p = 0; p < r.dof(); ++p) r.links[p].mass_nominal_kg = masses_chain[p];
  return r;
}

double relativeDifference(double value, double reference) {
  return std::abs(value - reference) / std::max(std::abs(reference), 1e-300);
}

}  // namespace

TEST_CASE("every shipped robot has a symbolic fixture derived from its file") {
  REQUIRE(shippedRobotFiles().size() >= 2);  // nine_link and rabbit at least
  for (const ShippedRobot& s : shippedRobots()) {
    INFO(s.robot.source << " -> " << s.fixture.path);
    CHECK(s.fixture.robot == s.robot.name);
    CHECK(std::filesystem::equivalent(s.fixture.robot_file, s.robot.source));
    CHECK(s.fixture.robot_file_relative.rfind("biped/robots/", 0) == 0);  // relative to the source tree
    REQUIRE(s.fixture.dof == s.robot.dof());
    // The script's reading of the tree is the loader's: the same link and coordinate order and
    // the same mirror map.
    for (int i = 0; i < s.robot.dof(); ++i) {
      CHECK(s.fixture.links[i] == s.robot.links[i].name);
      CHECK(s.fixture.coordinates[i] == s.robot.joints[i].name);
      CHECK(s.fixture.mirror[i] == s.robot.mirror[i]);
    }
    for (const auto& c : s.fixture.cases) {
      INFO(c.label);
      CHECK(c.q.size() == s.robot.dof());
      CHECK(c.M.rows() == s.robot.dof());
      CHECK(static_cast<int>(c.joint.size()) == s.robot.dof());
    }
  }
}

TEST_CASE("each fixture has enough cases of each kind") {
  for (const ShippedRobot& s : shippedRobots()) {
    INFO(s.robot.name);
    int nominal[2] = {0, 0}, actual[2] = {0, 0};
    for (const auto& c : s.fixture.cases) (c.actual ? actual : nominal)[c.stance == Stance::Right ? 0 : 1]++;
    CHECK(nominal[0] >= 20);
    CHECK(nominal[1] >= 20);
    CHECK(actual[0] >= 12);
    CHECK(actual[1] >= 12);
  }
}

TEST_CASE("the fixtures' tree masses and rotors are the physical ones read through the mirror map") {
  for (const ShippedRobot& s : shippedRobots()) {
    for (const auto& c : s.fixture.cases) {
      INFO(s.robot.name << " " << c.label);
      const ChainModel chain = buildChainModel(s.robot, c.stance);
      for (int p = 0; p < chain.n; ++p) CHECK(c.masses_chain[p] == c.masses_physical[chain.physical_link[p]]);
      // The script's gear_ratio^2 * rotor_inertia of the physical joint, the loader's to rounding.
      CHECK(relativeError(chain.armature_kgm2, c.armature_chain) < 1e-15);
      if (!c.actual)
        for (int p = 0; p < chain.n; ++p) CHECK(c.masses_chain[p] == chain.mass_nominal_kg[p]);
    }
  }
}

TEST_CASE("closed-form M, C, G, energies and kinematics match the symbolic derivation") {
  for (const ShippedRobot& s : shippedRobots()) {
    const RobotDescription& robot = s.robot;
    for (Stance stance : {Stance::Right, Stance::Left}) {
      const ChainModel chain = buildChainModel(robot, stance);
      double worst = 0.0, worst_point = 0.0;
      int checked = 0;
      for (const auto& c : s.fixture.cases) {
        if (c.stance != stance) continue;
        INFO(robot.name << " " << c.label);
        DynamicsTerms t;
        computeChainDynamics(chain, c.masses_chain, robot.gravity_mps2, c.q, c.qdot, t);
        const double e_m = relativeError(t.M, c.M), e_c = relativeError(t.C, c.C), e_g = relativeError(t.G, c.G);
        CHECK(e_m < kTolerance);
        CHECK(e_c < kTolerance);
        CHECK(e_g < kTolerance);
        const double e_t = relativeDifference(chainKineticEnergy(chain, c.masses_chain, c.q, c.qdot), c.kinetic_energy);
        if (c.kinetic_energy != 0.0) CHECK(e_t < kTolerance);
        else CHECK(chainKineticEnergy(chain, c.masses_chain, c.q, c.qdot) == 0.0);
        const double e_v =
            relativeDifference(chainPotentialEnergy(chain, c.masses_chain, robot.gravity_mps2, c.q), c.potential_energy);
        CHECK(e_v < kTolerance);
        worst = std::max({worst, e_m, e_c, e_g, e_v, c.kinetic_energy != 0.0 ? e_t : 0.0});
        const Posture p = forwardKinematics(chain, c.q);
        REQUIRE(p.n == chain.n);
        for (int i = 0; i < chain.n; ++i) {
          worst_point = std::max({worst_point, (p.joint[i] - c.joint[i]).norm(), (p.end[i] - c.end[i]).norm(),
                                  (p.com[i] - c.com[i]).norm()});
          CHECK((p.joint[i] - c.joint[i]).norm() < kPointTolerance);
          CHECK((p.end[i] - c.end[i]).norm() < kPointTolerance);
          CHECK((p.com[i] - c.com[i]).norm() < kPointTolerance);
        }
        worst_point = std::max(worst_point, (p.swing_contact - c.swing_contact).norm());
        CHECK((p.swing_contact - c.swing_contact).norm() < kPointTolerance);
        ++checked;
      }
      INFO(robot.name << " " << toString(stance) << ": " << checked << " cases, closed form worst relative error "
                      << worst << ", worst point error " << worst_point << " m");
      CHECK(checked >= 32);
      CHECK(worst < kTolerance);
    }
  }
}

TEST_CASE("Simbody's M, C, G, energies and bodies match the symbolic derivation") {
  for (const ShippedRobot& s : shippedRobots()) {
    for (Stance stance : {Stance::Right, Stance::Left}) {
      double worst = 0.0, worst_point = 0.0;
      int checked = 0, checked_actual = 0;
      for (const auto& c : s.fixture.cases) {
        if (c.stance != stance) continue;
        if ((c.masses_chain.array() <= 0).any()) continue;  // Simbody needs positive masses
        INFO(s.robot.name << " " << c.label);
        SimbodyBiped model(robotWithMasses(s.robot, c.masses_chain), c.stance, {0.0, 0.0});
        REQUIRE(model.dynamics().chain().mass_nominal_kg == c.masses_chain);
        SimTK::State st = model.makeState(c.q, c.qdot);
        model.system().realize(st, SimTK::Stage::Velocity);
        const double e_m = relativeError(model.massMatrix(st), c.M);
        const double e_c = relativeError(model.coriolis(st), c.C);
        const double e_g = relativeError(model.gravity(st), c.G);
        CHECK(e_m < kTolerance);
        CHECK(e_c < kTolerance);
        CHECK(e_g < kTolerance);
        const double e_t = relativeDifference(model.kineticEnergy(st), c.kinetic_energy);
        if (c.kinetic_energy != 0.0) CHECK(e_t < kTolerance);
        const double e_v = relativeDifference(model.potentialEnergy(st), c.potential_energy);
        CHECK(e_v < kTolerance);
        worst = std::max({worst, e_m, e_c, e_g, e_v, c.kinetic_energy != 0.0 ? e_t : 0.0});
        // Body i is tree link i: its origin is the link's proximal joint.
        for (int i = 0; i < s.robot.dof(); ++i) {
          const auto& body = model.matter().getMobilizedBody(SimTK::MobilizedBodyIndex(i + 1));
          const SimTK::Vec3 origin = body.getBodyOriginLocation(st);
          const SimTK::Vec3 com = body.findMassCenterLocationInGround(st);
          const double e_joint = (Point2(origin[0], origin[1]) - c.joint[i]).norm();
          const double e_com = (Point2(com[0], com[1]) - c.com[i]).norm();
          CHECK(e_joint < kPointTolerance);
          CHECK(e_com < kPointTolerance);
          worst_point = std::max({worst_point, e_joint, e_com});
        }
        ++checked;
        checked_actual += c.actual;
      }
      INFO(s.robot.name << " " << toString(stance) << ": " << checked << " cases (" << checked_actual
                        << " actual), Simbody worst relative error " << worst << ", worst body point error "
                        << worst_point << " m");
      CHECK(checked_actual >= 12);  // nine_link: t = 0.3, 0.9, 1.4 (t = 2 has m1 < 0)
      CHECK(worst < kTolerance);
    }
  }
}

TEST_CASE("the dynamics interface's actual terms match the symbolic derivation at their time") {
  for (const ShippedRobot& s : shippedRobots()) {
    RobotDescription robot = s.robot;
    robot.mass_policy = MassPolicy::Allow;  // nine_link at t = 2 has m1 < 0: compare the literal model too
    const BipedDynamics right(robot, Stance::Right, {1.0, 1.0}), left(robot, Stance::Left, {1.0, 1.0});
    int checked = 0;
    for (const auto& c : s.fixture.cases) {
      if (!c.actual) continue;
      INFO(robot.name << " " << c.label);
      const BipedDynamics& dyn = c.stance == Stance::Right ? right : left;
      CHECK(relativeError(dyn.actualMasses(c.t).kg, c.masses_chain) < 1e-12);
      DynamicsTerms t;
      dyn.actual(c.t, c.q, c.qdot, t);
      CHECK(relativeError(t.M, c.M) < kTolerance);
      CHECK(relativeError(t.C, c.C) < kTolerance);
      CHECK(relativeError(t.G, c.G) < kTolerance);
      ++checked;
    }
    CHECK(checked >= 24);
  }
}

TEST_CASE("M is symmetric positive definite at every nominal fixture state") {
  for (const ShippedRobot& s : shippedRobots()) {
    const BipedDynamics right(s.robot, Stance::Right, {0, 0}), left(s.robot, Stance::Left, {0, 0});
    for (const auto& c : s.fixture.cases) {
      INFO(s.robot.name << " " << c.label);
      DynamicsTerms t;
      (c.stance == Stance::Right ? right : left).nominal(c.q, c.qdot, t);
      CHECK((t.M - t.M.transpose()).cwiseAbs().maxCoeff() < 1e-14 * t.M.cwiseAbs().maxCoeff());
      CHECK(Eigen::LLT<MatrixN>(t.M).info() == Eigen::Success);  // positive definite
    }
  }
}

// Shared helpers of the controller tests: the shipped robots (the paper's nine-link robot and
// RABBIT), their nominal models, and random states and references near a posture of each.
#pragma once

#include "biped/dynamics/biped_dynamics.hpp"
#include "controllers/controller.hpp"
#include "controllers/controller_registry.hpp"

#include <catch2/catch.hpp>

#include <map>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace biped::test {

inline const RobotDescription& nineLinkRobot() {
  static const RobotDescription robot = loadRobotDescription(defaultRobotPath());
  return robot;
}

inline const RobotDescription& rabbitRobot() {
  static const RobotDescription robot = loadRobotDescription(rabbitRobotPath());
  return robot;
}

// The robot of the paper (biped/robots/nine_link.toml).
inline const RobotDescription& shippedRobot() { return nineLinkRobot(); }

// Every robot shipped in biped/robots/.
inline std::vector<const RobotDescription*> shippedRobots() { return {&nineLinkRobot(), &rabbitRobot()}; }

// Nominal-model dynamics (alpha = beta = 0: what the controller knows is the whole truth).
inline BipedDynamics nominalDynamics(Stance stance, const RobotDescription& robot = nineLinkRobot()) {
  return BipedDynamics(robot, stance, {0.0, 0.0});
}

// Written out here on purpose (not taken from the robot files): the paper's upright posture of
// the nine-link robot, and a bent-knee single-support posture of RABBIT.
inline VectorN uprightPosture() {
  VectorN q(9);
  q << 1.92, 1.92, 1.57, 0, 0, 0, 0, 1.57, 1.92;
  return q;
}

inline VectorN testPosture(const RobotDescription& robot) {
  if (robot.name == "nine_link") return uprightPosture();
  REQUIRE(robot.name == "rabbit");
  VectorN q(5);
  q << 1.40, 0.35, -0.20, 0.45, -0.50;
  return q;
}

inline VectorN uniformVector(std::mt19937& rng, double half_width, int n = 9) {
  if (n < 0 || n > kMaxDof) throw std::invalid_argument("uniformVector: size " + std::to_string(n));
  std::uniform_real_distribution<double> u(-half_width, half_width);
  VectorN v(n);
  for (int j = 0; j < n; ++j) v[j] = u(rng);
  return v;
}

// A state and a reference near the robot's test posture, with errors of a few tenths of a radian.
inline ControlInput randomInput(std::mt19937& rng, double t, double dt, const RobotDescription& robot = nineLinkRobot()) {
  const int n = robot.dof();
  ControlInput in;
  in.t = t;
  in.dt = dt;
  in.q = testPosture(robot) + uniformVector(rng, 0.4, n);
  in.qdot = uniformVector(rng, 2.0, n);
  in.reference.q = in.q + uniformVector(rng, 0.2, n);
  in.reference.qdot = in.qdot + uniformVector(rng, 1.0, n);
  in.reference.qddot = uniformVector(rng, 5.0, n);
  return in;
}

// One sample of `controller`, reset with `model`: the input's nominal terms filled from the model as
// the closed loop fills them (left empty for an input of another robot's size, which the law must
// refuse), and the output; torqueAt: its torque.
inline ControlOutput outputAt(Controller& controller, const NominalModel& model, ControlInput in) {
  if (in.q.size() == model.dof()) model.terms(in.q, in.qdot, in.nominal);
  ControlOutput out;
  controller.computeControl(in, out);
  return out;
}
inline VectorN torqueAt(Controller& controller, const NominalModel& model, const ControlInput& in) {
  return outputAt(controller, model, in).tau;
}

// The built-in controllers registered for `robot` with its own gains files.
inline ControllerRegistry builtinRegistry(const RobotDescription& robot) {
  ControllerRegistry registry("controller");
  registerBuiltinControllers(registry, robot);
  return registry;
}

// "v,v,...,v": a per-joint list of `count` equal entries, as a parameter override.
inline std::string constantList(int count, const std::string& value) {
  std::string text;
  for (int i = 0; i < count; ++i) text += (i ? "," : "") + value;
  return text;
}


}  // namespace biped::test

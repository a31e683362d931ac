// Shared helpers of the controller tests: the shipped robot's nominal model and random states
// and references near the paper's upright posture.
#pragma once

#include "biped/dynamics/biped_dynamics.hpp"
#include "controllers/controller.hpp"

#include <random>

namespace biped::test {

inline const RobotDescription& shippedRobot() {
  static const RobotDescription robot = loadRobotDescription(defaultRobotPath());
  return robot;
}

// Nominal-model dynamics (alpha = beta = 0: what the controller knows is the whole truth).
inline BipedDynamics nominalDynamics(Stance stance) { return BipedDynamics(shippedRobot(), stance, {0.0, 0.0}); }

inline Vector9 uprightPosture() {
  Vector9 q;
  q << 1.92, 1.92, 1.57, 0, 0, 0, 0, 1.57, 1.92;
  return q;
}

inline Vector9 uniformVector(std::mt19937& rng, double half_width) {
  std::uniform_real_distribution<double> u(-half_width, half_width);
  Vector9 v;
  for (int j = 0; j < kDof; ++j) v[j] = u(rng);
  return v;
}

// A state and a reference near the upright posture, with errors of a few tenths of a radian.
inline ControlInput randomInput(std::mt19937& rng, double t, double dt) {
  ControlInput in;
  in.t = t;
  in.dt = dt;
  in.q = uprightPosture() + uniformVector(rng, 0.4);
  in.qdot = uniformVector(rng, 2.0);
  in.reference.q = in.q + uniformVector(rng, 0.2);
  in.reference.qdot = in.qdot + uniformVector(rng, 1.0);
  in.reference.qddot = uniformVector(rng, 5.0);
  return in;
}

}  // namespace biped::test

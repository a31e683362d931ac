// Built against the installed package: loads the shipped nine-link robot through the installed data
// folder and prints the folder and the nominal inertia matrix at q = (0, 0.3, 0, ...), which the test
// compares with the installed `biped model` at the same state.
#include "biped/dynamics/biped_dynamics.hpp"
#include "biped/model/robot_description.hpp"
#include "biped/support/data_directory.hpp"

#include <cstdio>

int main() {
  const biped::BipedDynamics dynamics(biped::loadRobotDescription(biped::defaultRobotPath()), biped::Stance::Right,
                                      biped::UncertaintyLevels{});
  biped::VectorN q = biped::VectorN::Zero(dynamics.dof());
  q(1) = 0.3;
  biped::DynamicsTerms terms;
  dynamics.nominal(q, biped::VectorN::Zero(dynamics.dof()), terms);
  std::printf("data %s\n", biped::dataDirectory().c_str());
  for (int i = 0; i < dynamics.dof(); ++i)
    for (int j = 0; j < dynamics.dof(); ++j) std::printf("M %d %d %.17g\n", i, j, terms.M(i, j));
  return 0;
}

// Helpers shared by the gait tests: the gaits built from the registry as a user gets them (for the
// nine-link robot, whose structure the planned patterns need, and for RABBIT, which only `hold`
// serves), and a sampling grid that covers every step including its first and last instants.
#pragma once

#include "biped/model/chain_geometry.hpp"
#include "biped/model/robot_description.hpp"
#include "gaits/builtin_gaits.hpp"

#include <map>
#include <memory>
#include <string>
#include <vector>

namespace gait_test {

inline const biped::RobotDescription& robot() {
  static const biped::RobotDescription r = biped::loadRobotDescription(biped::defaultRobotPath());
  return r;
}

inline const biped::RobotDescription& rabbit() {
  static const biped::RobotDescription r = biped::loadRobotDescription(biped::rabbitRobotPath());
  return r;
}

// Every robot shipped in biped/robots/.
inline std::vector<const biped::RobotDescription*> shippedRobots() { return {&robot(), &rabbit()}; }

inline biped::gaits::GaitRegistry registryFor(const biped::RobotDescription& r) {
  biped::gaits::GaitRegistry reg("gait");
  biped::gaits::registerBuiltinGaits(reg, r);
  return reg;
}

inline const biped::gaits::GaitRegistry& registry() {
  static const biped::gaits::GaitRegistry reg = registryFor(robot());
  return reg;
}

inline std::unique_ptr<biped::gaits::Gait> make(const std::string& name,
                                                const std::map<std::string, std::string>& overrides = {}) {
  return registry().create(name, overrides);
}

// Written out here on purpose (not taken from the gait's default): the test asserts the paper.
inline biped::VectorN paperInitialVector() {
  biped::VectorN q(9);
  q << 1.92, 1.92, 1.57, 0, 0, 0, 0, 1.57, 1.92;
  return q;
}

// The planned patterns (nine-link robot only); `hold` has its own tests.
inline const std::vector<std::string>& patterns() {
  static const std::vector<std::string> names = {"steady", "gather"};
  return names;
}

// s values in [0, T] for step k: both ends and `n` interior points.
inline std::vector<double> stepGrid(const biped::gaits::Gait& g, int k, int n = 97) {
  std::vector<double> s;
  const double T = g.stepDuration(k);
  for (int i = 0; i <= n + 1; ++i) s.push_back(T * i / (n + 1));
  return s;
}

inline biped::ChainModel chainFor(biped::Stance stance) { return biped::buildChainModel(robot(), stance); }

}  // namespace gait_test

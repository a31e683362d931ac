// The forward-mode automatic differentiation of the gait designers (gait_optimizer.cpp,
// collocation_transcription.cpp): Eigen's AutoDiffScalar with its derivatives in a vector of
// fixed maximum size (no allocation per operation) through the scalar-generic dynamics. A source
// that uses it defines EIGEN_STACK_ALLOCATION_LIMIT 0 before any Eigen header: the dynamics'
// matrices of these scalars exceed Eigen's default per-object stack check.
#pragma once

#include "biped/dynamics/generic_scalar_dynamics.hpp"

#include <unsupported/Eigen/AutoDiff>

namespace biped::gaits {

template <int MaxDerivatives>
using DesignGradient = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, MaxDerivatives, 1>;
template <int MaxDerivatives>
using DesignAD = Eigen::AutoDiffScalar<DesignGradient<MaxDerivatives>>;

// theta = c v (or thetadot = c qdot) for any scalar.
template <class S>
S phaseOf(const RowN& c, const generic::Vec<S>& v) {
  S sum = S(0.0);
  for (int i = 0; i < c.size(); ++i) sum += c[i] * v[i];
  return sum;
}

}  // namespace biped::gaits

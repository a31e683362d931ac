// Fixed-size types shared by the whole project: the biped has nine generalized coordinates
// (q0 the unactuated stance-toe angle, q1..q8 the actuated joints), so every vector and matrix
// of its dynamics has a compile-time size and per-step work never allocates.
#pragma once

#include <Eigen/Core>

#include <array>
#include <string>

namespace biped {

inline constexpr int kDof = 9;    // generalized coordinates q0..q8
inline constexpr int kLinks = 9;  // rigid links

using Vector9 = Eigen::Matrix<double, kDof, 1>;
using Matrix9 = Eigen::Matrix<double, kDof, kDof>;
using Point2 = Eigen::Vector2d;

// Which leg carries the robot. The chain is always read from the stance toe tip.
enum class Stance { Right, Left };

Stance otherStance(Stance s);
std::string toString(Stance s);
// Throws std::invalid_argument naming the valid values.
Stance stanceFromString(const std::string& text);

}  // namespace biped

// Sizes and types shared by the whole project. A robot's number of generalized coordinates n
// (one per link of its single-support tree) comes from its robot file at run time, up to
// kMaxDof. Vectors and matrices have that bounded capacity inside their own storage (Eigen's
// MaxRows/MaxCols), so they never touch the heap and per-step work stays allocation-free for
// every robot.
#pragma once

#include "biped/support/enum_names.hpp"

#include <Eigen/Core>

#include <string>

namespace biped {

// Most links (= coordinates, = joints) a robot may have; a robot file with more is refused.
inline constexpr int kMaxDof = 16;

using VectorN = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxDof, 1>;
using RowN = Eigen::Matrix<double, 1, Eigen::Dynamic, Eigen::RowMajor, 1, kMaxDof>;
using MatrixN = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxDof, kMaxDof>;
using Point2 = Eigen::Vector2d;

// Which leg carries the robot. The chain is always read from the stance leg's contact point.
enum class Stance { Right, Left };
inline constexpr std::array<EnumName<Stance>, 2> kStanceNames{{{Stance::Right, "right"}, {Stance::Left, "left"}}};

Stance otherStance(Stance s);
std::string toString(Stance s);
// Throws std::invalid_argument naming the valid values.
Stance stanceFromString(const std::string& text);

}  // namespace biped

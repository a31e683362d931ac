// A Bezier polynomial b(s) = sum_k alpha_k C(M,k) s^k (1-s)^(M-k), s in [0, 1], with vector
// coefficients alpha_k (one entry per output): the shape of the virtual constraints of a gait
// planned for the zero dynamics (docs/gaits.md, "Method and choices"; Westervelt, Grizzle and
// Koditschek 2003). b(0) = alpha_0, b(1) = alpha_M, b'(0) = M (alpha_1 - alpha_0),
// b'(1) = M (alpha_M - alpha_{M-1}). Evaluation allocates nothing (de Casteljau on bounded sizes).
#pragma once

#include "biped/model/types.hpp"

namespace biped::gaits {

// Bezier coefficients: column k is alpha_k (rows: outputs, at most kMaxDof; degree at most 16).
inline constexpr int kMaxBezierDegree = 16;
using BezierCoefficients =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxDof, kMaxBezierDegree + 1>;

struct BezierValue {
  VectorN b;    // b(s)
  VectorN db;   // db/ds
  VectorN ddb;  // d2b/ds2
};

class BezierCurve {
 public:
  // Throws std::invalid_argument for a degree below 2 or above kMaxBezierDegree.
  explicit BezierCurve(BezierCoefficients alpha);

  int degree() const { return static_cast<int>(alpha_.cols()) - 1; }
  int outputs() const { return static_cast<int>(alpha_.rows()); }
  const BezierCoefficients& coefficients() const { return alpha_; }

  // b and its first two derivatives in s (s outside [0, 1] extrapolates the polynomial).
  BezierValue evaluate(double s) const;

 private:
  BezierCoefficients alpha_;
  BezierCoefficients first_differences_, second_differences_;  // of alpha_, for b' and b''
};

}  // namespace biped::gaits

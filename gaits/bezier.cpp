#include "gaits/bezier.hpp"

#include <stdexcept>
#include <string>

namespace biped::gaits {

namespace {

// sum_k c_k B_{k,m}(s), the Bernstein form of degree m, by de Casteljau's recurrence (stable,
// no binomial coefficients, no powers).
VectorN bernstein(const BezierCoefficients& c, int m, double s) {
  BezierCoefficients work = c.leftCols(m + 1);
  for (int level = m; level > 0; --level)
    for (int k = 0; k < level; ++k) work.col(k) = (1.0 - s) * work.col(k) + s * work.col(k + 1);
  return work.col(0);
}

}  // namespace

BezierCurve::BezierCurve(BezierCoefficients alpha) : alpha_(std::move(alpha)) {
  if (degree() < 2 || degree() > kMaxBezierDegree)
    throw std::invalid_argument("Bezier degree " + std::to_string(degree()) + " is not valid; valid: 2.." +
                                std::to_string(kMaxBezierDegree));
}

BezierValue BezierCurve::evaluate(double s) const {
  const int m = degree();
  // The derivative of a Bezier polynomial is the Bezier polynomial of the differences:
  // b' = m sum_k (alpha_{k+1} - alpha_k) B_{k,m-1}, b'' = m (m-1) sum_k (second differences) B_{k,m-2}.
  BezierCoefficients first(alpha_.rows(), m), second(alpha_.rows(), m - 1);
  for (int k = 0; k < m; ++k) first.col(k) = alpha_.col(k + 1) - alpha_.col(k);
  for (int k = 0; k + 1 < m; ++k) second.col(k) = first.col(k + 1) - first.col(k);
  BezierValue v;
  v.b = bernstein(alpha_, m, s);
  v.db = m * bernstein(first, m - 1, s);
  v.ddb = (m * (m - 1)) * bernstein(second, m - 2, s);
  return v;
}

}  // namespace biped::gaits

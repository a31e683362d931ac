#include "gaits/bezier.hpp"

#include <stdexcept>
#include <string>

namespace biped::gaits {

namespace {

// sum_k c_k B_{k,m}(s) for every row of c, the Bernstein form of degree m, by de Casteljau's
// recurrence (stable, no binomial coefficients, no powers) on whole columns in a stack buffer: the
// same arithmetic per entry as on Eigen's columns, without their dynamic-size temporaries (the
// state-following gait evaluates it three times a sample).
template <int Rows>
void bernsteinRows(const BezierCoefficients& c, int m, double s, VectorN& out) {
  const int rows = Rows == Eigen::Dynamic ? static_cast<int>(c.rows()) : Rows;
  double work[(kMaxBezierDegree + 1) * kMaxDof];
  const double* data = c.data();  // column-major: column k at k * rows
  for (int i = 0; i < (m + 1) * rows; ++i) work[i] = data[i];
  const double u = 1.0 - s;
  for (int level = m; level > 0; --level)
    for (int k = 0; k < level; ++k) {
      double* column = work + k * rows;
      const double* next = column + rows;
      for (int r = 0; r < rows; ++r) column[r] = u * column[r] + s * next[r];
    }
  out.resize(rows);
  for (int r = 0; r < rows; ++r) out[r] = work[r];
}

// The shipped robots' output counts (RABBIT 4, the nine-link robot 8) at compile time, so that
// the row loops unroll.
void bernstein(const BezierCoefficients& c, int m, double s, VectorN& out) {
  switch (c.rows()) {
    case 4: return bernsteinRows<4>(c, m, s, out);
    case 8: return bernsteinRows<8>(c, m, s, out);
    default: return bernsteinRows<Eigen::Dynamic>(c, m, s, out);
  }
}

}  // namespace

BezierCurve::BezierCurve(BezierCoefficients alpha) : alpha_(std::move(alpha)) {
  if (degree() < 2 || degree() > kMaxBezierDegree)
    throw std::invalid_argument("Bezier degree " + std::to_string(degree()) + " is not valid; valid: 2.." +
                                std::to_string(kMaxBezierDegree));
  // The derivative of a Bezier polynomial is the Bezier polynomial of the differences:
  // b' = m sum_k (alpha_{k+1} - alpha_k) B_{k,m-1}, b'' = m (m-1) sum_k (second differences) B_{k,m-2}.
  const int m = degree();
  first_differences_.resize(alpha_.rows(), m);
  second_differences_.resize(alpha_.rows(), m - 1);
  for (int k = 0; k < m; ++k) first_differences_.col(k) = alpha_.col(k + 1) - alpha_.col(k);
  for (int k = 0; k + 1 < m; ++k) second_differences_.col(k) = first_differences_.col(k + 1) - first_differences_.col(k);
}

BezierValue BezierCurve::evaluate(double s) const {
  const int m = degree();
  BezierValue v;
  bernstein(alpha_, m, s, v.b);
  bernstein(first_differences_, m - 1, s, v.db);
  v.db *= m;
  bernstein(second_differences_, m - 2, s, v.ddb);
  v.ddb *= m * (m - 1);
  return v;
}

}  // namespace biped::gaits

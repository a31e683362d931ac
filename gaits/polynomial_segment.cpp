// Hermite and bump segments of the Cartesian plan, evaluated with their time derivatives.

#include "gaits/polynomial_segment.hpp"

#include <Eigen/Dense>

#include <cmath>
#include <stdexcept>

namespace biped::gaits {

namespace {

double factorial(int n) {
  double f = 1.0;
  for (int i = 2; i <= n; ++i) f *= i;
  return f;
}

// d^k/dtau^k of tau^i at tau = 1.
double powerDerivativeAtOne(int i, int k) {
  if (k > i) return 0.0;
  return factorial(i) / factorial(i - k);
}

}  // namespace

PolynomialSegment PolynomialSegment::hermite(const std::vector<double>& start, const std::vector<double>& end) {
  const int n_start = static_cast<int>(start.size());
  const int n_end = static_cast<int>(end.size());
  const int degree = n_start + n_end;
  if (n_end < 1 || degree > kMaxDegree) throw std::invalid_argument("PolynomialSegment::hermite: bad number of conditions");
  PolynomialSegment p;
  // Start conditions fix the low coefficients directly: c_i = p^(i)(0) / i!.
  for (int i = 1; i <= n_start; ++i) p.coeff_[i] = start[i - 1] / factorial(i);
  // End conditions give a small linear system for the remaining coefficients.
  const int first_free = n_start + 1;
  Eigen::MatrixXd a(n_end, n_end);
  Eigen::VectorXd b(n_end);
  for (int k = 0; k < n_end; ++k) {
    double known = 0.0;
    for (int i = 1; i < first_free; ++i) known += p.coeff_[i] * powerDerivativeAtOne(i, k);
    b[k] = end[k] - known;
    for (int j = 0; j < n_end; ++j) a(k, j) = powerDerivativeAtOne(first_free + j, k);
  }
  const Eigen::VectorXd c = a.fullPivLu().solve(b);
  for (int j = 0; j < n_end; ++j) p.coeff_[first_free + j] = c[j];
  return p;
}

PolynomialSegment PolynomialSegment::bump(double amplitude, int power) {
  if (power < 1) throw std::invalid_argument("PolynomialSegment::bump: power must be >= 1");
  PolynomialSegment p;
  p.bump_amplitude_ = amplitude;
  p.bump_power_ = power;
  return p;
}

PolynomialSegment PolynomialSegment::operator+(const PolynomialSegment& other) const {
  if (bump_power_ != 0 && other.bump_power_ != 0) throw std::invalid_argument("PolynomialSegment: two bumps in one sum");
  PolynomialSegment p = bump_power_ != 0 ? *this : other;
  for (int i = 0; i <= kMaxDegree; ++i) p.coeff_[i] = coeff_[i] + other.coeff_[i];
  return p;
}

Jet PolynomialSegment::evaluate(double tau, double duration_s) const {
  // Horner for the value and the first two tau-derivatives at once.
  double v = 0.0, d1 = 0.0, d2 = 0.0;
  for (int i = kMaxDegree; i >= 1; --i) {
    d2 = d2 * tau + 2.0 * d1;
    d1 = d1 * tau + v;
    v = v * tau + coeff_[i];
  }
  // v now holds sum c_i tau^(i-1): multiply by tau once more (coeff_[0] = 0), and carry the
  // derivatives of that product.
  const double value = v * tau;
  const double dvalue = d1 * tau + v;
  const double ddvalue = d2 * tau + 2.0 * d1;
  double bump = 0.0, dbump = 0.0, ddbump = 0.0;
  if (bump_power_ != 0) {
    // b = A u^m with u = 4 tau (1 - tau), u' = 4 (1 - 2 tau), u'' = -8.
    const int m = bump_power_;
    const double u = 4.0 * tau * (1.0 - tau), du = 4.0 * (1.0 - 2.0 * tau), ddu = -8.0;
    const double u_m2 = m >= 2 ? std::pow(u, m - 2) : 0.0;
    const double u_m1 = std::pow(u, m - 1);
    bump = bump_amplitude_ * u_m1 * u;
    dbump = bump_amplitude_ * m * u_m1 * du;
    ddbump = bump_amplitude_ * m * ((m - 1) * u_m2 * du * du + u_m1 * ddu);
  }
  return {value + bump, (dvalue + dbump) / duration_s, (ddvalue + ddbump) / (duration_s * duration_s)};
}

}  // namespace biped::gaits

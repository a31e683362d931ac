// The Bezier polynomials of the virtual constraints (gaits/bezier.hpp): end points and end
// slopes from the coefficients, derivatives against finite differences, the Bernstein sum.
#include "gaits/bezier.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <random>

using namespace biped;
using namespace biped::gaits;

namespace {

BezierCurve randomCurve(int outputs, int degree, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  BezierCoefficients alpha(outputs, degree + 1);
  for (int i = 0; i < outputs; ++i)
    for (int k = 0; k <= degree; ++k) alpha(i, k) = u(rng);
  return BezierCurve(alpha);
}

double binomial(int n, int k) {
  double c = 1.0;
  for (int i = 1; i <= k; ++i) c = c * (n - k + i) / i;
  return c;
}

}  // namespace

TEST_CASE("bezier: end points, end slopes and the Bernstein sum") {
  std::mt19937 rng(7);
  for (int degree : {2, 3, 5, 6, 9}) {
    INFO("degree " << degree);
    const BezierCurve c = randomCurve(4, degree, rng);
    const BezierCoefficients& a = c.coefficients();
    const BezierValue at0 = c.evaluate(0.0), at1 = c.evaluate(1.0);
    CHECK((at0.b - a.col(0)).norm() < 1e-14);
    CHECK((at1.b - a.col(degree)).norm() < 1e-14);
    CHECK((at0.db - degree * (a.col(1) - a.col(0))).norm() < 1e-12);
    CHECK((at1.db - degree * (a.col(degree) - a.col(degree - 1))).norm() < 1e-12);
    for (double s : {0.1, 0.37, 0.5, 0.83}) {
      VectorN sum = VectorN::Zero(4);
      for (int k = 0; k <= degree; ++k)
        sum += binomial(degree, k) * std::pow(s, k) * std::pow(1.0 - s, degree - k) * a.col(k);
      CHECK((c.evaluate(s).b - sum).norm() < 1e-12);
    }
  }
}

TEST_CASE("bezier: first and second derivatives agree with central differences") {
  std::mt19937 rng(11);
  const double h = 1e-5;
  for (int degree : {2, 4, 5, 6, 8}) {
    INFO("degree " << degree);
    const BezierCurve c = randomCurve(3, degree, rng);
    for (double s : {0.0, 0.2, 0.5, 0.71, 1.0}) {
      const BezierValue v = c.evaluate(s), plus = c.evaluate(s + h), minus = c.evaluate(s - h);
      CHECK((v.db - (plus.b - minus.b) / (2 * h)).norm() < 1e-8 * (1 + v.db.norm()));
      CHECK((v.ddb - (plus.db - minus.db) / (2 * h)).norm() < 1e-7 * (1 + v.ddb.norm()));
      CHECK((v.ddb - (plus.b - 2 * v.b + minus.b) / (h * h)).norm() < 1e-4 * (1 + v.ddb.norm()));
    }
  }
}

TEST_CASE("bezier: a degree outside 2..16 is refused") {
  CHECK_THROWS_WITH(BezierCurve(BezierCoefficients::Zero(2, 2)), Catch::Contains("degree 1") && Catch::Contains("2..16"));
}

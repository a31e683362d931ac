// Polynomial pieces of the Cartesian plan: one coordinate (a hip coordinate, a toe-tip
// coordinate, a link direction) over one step, as its displacement from the value at the step's
// start, in normalized time tau = s / T in [0, 1].
//
// Storing the displacement rather than the value matters at the very start of a walk: the legs
// start straight, so the knee angle is the square root of a quantity that grows like tau^6; that
// quantity must come out of the plan with full relative precision, not as a difference of two
// numbers near 1 m. Segments are Hermite interpolants: prescribed derivatives at both ends (up to
// order 5 at a start from rest with straight knees, order 2 elsewhere), which makes the plan's
// acceleration continuous across every knot.
#pragma once

#include "gaits/jet.hpp"

#include <array>
#include <vector>

namespace biped::gaits {

class PolynomialSegment {
 public:
  static constexpr int kMaxDegree = 15;

  PolynomialSegment() = default;  // identically zero displacement

  // Hermite interpolant over tau in [0, 1] with displacement 0 at tau = 0. `start` holds the
  // derivatives d^i p / d tau^i at tau = 0 for i = 1..start.size() (the value is 0 by definition);
  // `end` holds the displacement and derivatives d^i p / d tau^i at tau = 1 for i = 0..end.size()-1.
  static PolynomialSegment hermite(const std::vector<double>& start, const std::vector<double>& end);

  // amplitude * (4 tau (1 - tau))^power: a bump that is `amplitude` at mid step, zero at both ends
  // with its first power-1 derivatives. Kept in this product form, not expanded: the expanded
  // coefficients reach thousands and their cancellation near tau = 1 would put 1e-11 of noise
  // on the velocities.
  static PolynomialSegment bump(double amplitude, int power);

  // Sum of two segments; at most one of them may hold a bump.
  PolynomialSegment operator+(const PolynomialSegment& other) const;

  // Displacement and its derivatives with respect to time for a step of `duration_s` seconds.
  Jet evaluate(double tau, double duration_s) const;
  double coefficient(int i) const { return coeff_[i]; }

 private:
  std::array<double, kMaxDegree + 1> coeff_{};  // of tau^i; coeff_[0] is always 0
  double bump_amplitude_ = 0.0;
  int bump_power_ = 0;
};

}  // namespace biped::gaits

// A scalar that carries its first and second time derivatives (second-order forward-mode
// automatic differentiation), so the joint reference q_d and its exact derivatives qdot_d and
// qddot_d come out of one evaluation of the Cartesian plan and the inverse kinematics.
//
// Why not finite differences: the controllers feed qddot_d straight into the torque law, and
// differences of an inverse-kinematics result lose half the digits. Why not Eigen's AutoDiff:
// it gives first derivatives only (nesting it for the second allocates or gets clumsy). Every
// operation below is the plain chain rule  f(x)' = f_x x',  f(x)'' = f_xx x'^2 + f_x x''.
// A Jet is three doubles: no allocation, cheap enough for a 10 kHz loop.
#pragma once

#include <cmath>

namespace biped::gaits {

struct Jet {
  double value = 0.0;
  double rate = 0.0;   // d/dt, per second
  double accel = 0.0;  // d^2/dt^2, per second^2

  static Jet constant(double v) { return {v, 0.0, 0.0}; }
};

inline Jet operator+(Jet a, Jet b) { return {a.value + b.value, a.rate + b.rate, a.accel + b.accel}; }
inline Jet operator-(Jet a, Jet b) { return {a.value - b.value, a.rate - b.rate, a.accel - b.accel}; }
inline Jet operator-(Jet a) { return {-a.value, -a.rate, -a.accel}; }
inline Jet operator+(Jet a, double c) { return {a.value + c, a.rate, a.accel}; }
inline Jet operator+(double c, Jet a) { return a + c; }
inline Jet operator-(Jet a, double c) { return {a.value - c, a.rate, a.accel}; }
inline Jet operator-(double c, Jet a) { return {c - a.value, -a.rate, -a.accel}; }
inline Jet operator*(double c, Jet a) { return {c * a.value, c * a.rate, c * a.accel}; }
inline Jet operator*(Jet a, double c) { return c * a; }
inline Jet operator*(Jet a, Jet b) {
  return {a.value * b.value, a.rate * b.value + a.value * b.rate,
          a.accel * b.value + 2.0 * a.rate * b.rate + a.value * b.accel};
}

// Applies a scalar function with known first and second derivatives f1 = f'(x), f2 = f''(x).
inline Jet chain(Jet x, double f, double f1, double f2) {
  return {f, f1 * x.rate, f2 * x.rate * x.rate + f1 * x.accel};
}

inline Jet sin(Jet x) {
  const double s = std::sin(x.value), c = std::cos(x.value);
  return chain(x, s, c, -s);
}
inline Jet cos(Jet x) {
  const double s = std::sin(x.value), c = std::cos(x.value);
  return chain(x, c, -s, -c);
}

// sqrt has an infinite slope at 0. The plan only takes it of quantities that vanish together with
// their derivatives (a knee straight at rest), so 0 maps to a zero jet; callers guarantee x >= 0.
inline Jet sqrt(Jet x) {
  if (x.value <= 0.0) return {0.0, 0.0, 0.0};
  const double r = std::sqrt(x.value);
  return {r, x.rate / (2.0 * r), x.accel / (2.0 * r) - x.rate * x.rate / (4.0 * r * r * r)};
}

inline Jet asin(Jet x) {
  const double one_minus = 1.0 - x.value * x.value;  // callers keep |x| < 1
  const double inv = 1.0 / std::sqrt(one_minus);
  return chain(x, std::asin(x.value), inv, x.value * inv / one_minus);
}

// atan2 of two jets: d/dt = (x y' - y x') / r^2; differentiating once more the x'y' terms cancel.
inline Jet atan2(Jet y, Jet x) {
  const double r2 = x.value * x.value + y.value * y.value;
  const double n = x.value * y.rate - y.value * x.rate;
  const double n_rate = x.value * y.accel - y.value * x.accel;
  const double r2_rate = 2.0 * (x.value * x.rate + y.value * y.rate);
  return {std::atan2(y.value, x.value), n / r2, (n_rate * r2 - n * r2_rate) / (r2 * r2)};
}

// A planar vector of jets (a point moving in the sagittal plane).
struct Jet2 {
  Jet x, y;
};
inline Jet2 operator+(Jet2 a, Jet2 b) { return {a.x + b.x, a.y + b.y}; }
inline Jet2 operator-(Jet2 a, Jet2 b) { return {a.x - b.x, a.y - b.y}; }
inline Jet2 operator*(double c, Jet2 a) { return {c * a.x, c * a.y}; }
inline Jet dot(Jet2 a, Jet2 b) { return a.x * b.x + a.y * b.y; }
// Unit vector of a direction angle, u(phi) = (cos phi, sin phi).
inline Jet2 unit(Jet phi) { return {cos(phi), sin(phi)}; }

// u(phi0 + delta) - u(phi0) without cancellation when delta is tiny:
// cos(a + d) - cos a = -2 sin(a + d/2) sin(d/2),  sin(a + d) - sin a = 2 cos(a + d/2) sin(d/2).
inline Jet2 unitChange(double phi0, Jet delta) {
  const Jet half = 0.5 * delta;
  const Jet s = sin(half);
  const Jet mid = half + phi0;
  return {-2.0 * (sin(mid) * s), 2.0 * (cos(mid) * s)};
}

}  // namespace biped::gaits

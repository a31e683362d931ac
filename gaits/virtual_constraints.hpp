// Virtual constraints on a phase variable (docs/gaits.md, "Method and choices"): the actuated
// joints q_1..q_{n-1} as Bezier polynomials of s = (theta - theta+) / (theta- - theta+), with the
// phase variable theta = c q linear in the coordinates (an absolute link angle is one). On the
// constraint surface the whole configuration is a function of theta:
//   q_a(theta) = b(s(theta)),  q_0(theta) = (theta - c_a q_a(theta)) / c_0,
// i.e. q(theta) = [H0; c]^-1 [b(s); theta] with H0 picking the actuated coordinates, which needs
// c_0 != 0 (theta must depend on the passive coordinate). qdot = Lambda(theta) thetadot.
#pragma once

#include "biped/model/types.hpp"
#include "gaits/bezier.hpp"

namespace biped::gaits {

class VirtualConstraints {
 public:
  // `phase`: c (n entries); b has n - 1 outputs. Throws std::invalid_argument naming what is
  // wrong: c_0 = 0, theta+ = theta-, or sizes that do not fit.
  VirtualConstraints(RowN phase, double theta_plus_rad, double theta_minus_rad, BezierCurve outputs);

  int dof() const { return static_cast<int>(phase_.size()); }
  double phase(const VectorN& q) const { return phase_.dot(q); }  // theta = c q, rad
  double phaseRate(const VectorN& qdot) const { return phase_.dot(qdot); }
  double normalizedPhase(double theta) const { return (theta - theta_plus_) / (theta_minus_ - theta_plus_); }
  const RowN& phaseRow() const { return phase_; }  // c
  double thetaPlus() const { return theta_plus_; }
  double thetaMinus() const { return theta_minus_; }
  const BezierCurve& outputs() const { return outputs_; }

  // The configuration on the surface, q(theta), and Lambda = dq/dtheta, d Lambda / d theta.
  struct SurfacePoint {
    VectorN q;
    VectorN lambda;
    VectorN dlambda;
  };
  SurfacePoint surface(double theta) const;

 private:
  RowN phase_;
  double theta_plus_, theta_minus_;
  BezierCurve outputs_;
};

}  // namespace biped::gaits

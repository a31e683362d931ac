// The hybrid zero dynamics of virtual constraints (docs/gaits.md, "Method and choices";
// Westervelt, Grizzle and Koditschek 2003), from the nominal model of a robot whose joint 0 is
// the passive absolute angle of the stance link:
//   - impact invariance: alpha_0, alpha_1 and theta+ follow from alpha_{M-1}, alpha_M and theta-
//     so that the state after the impact and the stance exchange lies on the constraint surface;
//   - the two-dimensional zero dynamics: sigma = (M qdot)_0, the angular momentum about the
//     contact, is kappa(theta) thetadot on the surface and sigmadot = -G_0 (tau_0 = 0), so
//     zeta = sigma^2 / 2 obeys zeta(theta) = zeta+ - V_Z(theta), V_Z = int kappa G_0 dtheta;
//   - the impact on the surface, sigma+ = delta sigma-, and the Poincare map
//     zeta+_{k+1} = delta^2 (zeta+_k - V_Z(theta-)): its fixed point and multiplier delta^2.
#pragma once

#include "biped/dynamics/nominal_model.hpp"
#include "gaits/virtual_constraints.hpp"

namespace biped::gaits {

// Sets columns 0 and 1 of `alpha` from columns M-1 and M and returns theta+, so that the
// surface maps into itself at impact: alpha_0 = H0 q+, alpha_1 = alpha_0 + (theta- - theta+) / M
// H0 qdot+ / (c qdot+), with q+ = Delta_q(q(theta-)), qdot+ = Delta_qdot Lambda(theta-).
// `model` is the nominal model of the stance the step ends in.
double makeImpactInvariant(const NominalModel& model, const RowN& phase, double theta_minus_rad,
                           BezierCoefficients& alpha);

// The state just after the impact and the stance exchange, in the new stance's coordinates, for
// the pre-impact state on the surface at theta- with thetadot- = 1 (velocities scale with it).
struct ImpactOnSurface {
  VectorN q_plus, qdot_plus;
};
ImpactOnSurface impactFromSurface(const NominalModel& model, const VirtualConstraints& constraints);

struct ZeroDynamics {
  double delta = 0.0;          // sigma+ = delta sigma- at the impact
  double v_z_minus = 0.0;      // V_Z(theta-), kg^2 m^4 / s^2 (the units of zeta = sigma^2 / 2)
  double v_z_max = 0.0;        // max of V_Z over the step
  double zeta_fixed = 0.0;     // fixed point zeta* = -delta^2 V_Z(theta-) / (1 - delta^2)
  double multiplier = 0.0;     // delta^2: the Poincare map's, stable below 1
  bool exists = false;         // delta^2 < 1, zeta* > 0 and zeta* > max V_Z (thetadot never 0)
};

// kappa(theta) = (M(q(theta)) Lambda(theta))_0 and G_0(q(theta)) (nominal).
double zeroDynamicsKappa(const NominalModel& model, const VirtualConstraints& constraints, double theta);
// V_Z from theta+ to theta by Simpson's rule on `intervals` (even) sub-intervals.
double zeroDynamicsPotential(const NominalModel& model, const VirtualConstraints& constraints, double theta,
                             int intervals = 200);
ZeroDynamics analyzeZeroDynamics(const NominalModel& model, const VirtualConstraints& constraints,
                                 int intervals = 200);

}  // namespace biped::gaits

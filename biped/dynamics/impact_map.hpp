// The touchdown impact: rigid, inelastic, no-slip contact of the swing toe tip with the ground.
//
// At touchdown the swing toe tip stops dead and the old stance toe leaves the ground (the usual
// single-support hypothesis: no impulse at the old pivot). Treating the robot as free in the
// plane for the instant of impact, with extended coordinates (base velocity of the old pivot,
// qdot), the impulse Lambda acts at the new contact only:
//   Me (x+ - x-) = E^T Lambda,   E x+ = 0,   x- = (0, qdot-)
// where Me is the extended mass matrix (the joints' reflected rotor inertias on their diagonal
// entries) and E the Jacobian of the new contact point. The result conserves the links' angular
// momentum about the new contact (a turn of the whole robot about a point moves q0 alone, and
// joint 0 has no rotor) and is the identity when the toe lands at rest. The velocities returned are in the old labelling; exchangeStance() then relabels them
// (relative to the new pivot, which is at rest after the impact).
#pragma once

#include "biped/model/chain_geometry.hpp"
#include "biped/model/types.hpp"

namespace biped {

struct ImpactResult {
  VectorN qdot_plus;                         // joint velocities after impact, old labels
  Point2 base_velocity = Point2::Zero();     // velocity of the old pivot after impact, m/s
  Point2 impulse_Ns = Point2::Zero();        // ground impulse on the new contact, N s
};

// `masses_kg` in tree order (the plant's actual masses at the instant of impact).
ImpactResult touchdownImpact(const ChainModel& chain, const VectorN& masses_kg, const VectorN& q,
                             const VectorN& qdot_minus);

// Angular momentum of the links about the world point `about` (kg m^2/s), with the old pivot
// moving at `base_velocity`: for checking the impact map (the rotors' part is not in it: the
// armature model has none about a point, docs/model.md).
double angularMomentumAbout(const ChainModel& chain, const VectorN& masses_kg, const VectorN& q, const VectorN& qdot,
                            const Point2& base_velocity, const Point2& about);

}  // namespace biped

// The floor the robot walks on: what the ground can supply at a point contact. One description
// for the simulation, which checks the stance contact against it every sample and at every
// touchdown, and for the gait designer, which designs a walk for it; a gait file records the
// ground it was designed for (docs/gaits.md), and a run on another ground says so in its summary.
#pragma once

#include "biped/model/types.hpp"

#include <cmath>

namespace biped {

struct Ground {
  double friction_coefficient = 0.6;  // mu (-), Coulomb friction at a contact point
  double min_normal_force_N = 0.0;    // N: a normal force below it lifts the contact off

  // Whether a force (N) or an impulse (N s) on a contact, world frame (x forward, y up), can be
  // supplied without slipping: it pushes up and |f_x| <= mu f_y.
  bool insideFrictionCone(const Point2& f) const { return f.y() > 0.0 && std::abs(f.x()) <= friction_coefficient * f.y(); }
  bool operator==(const Ground& o) const {
    return friction_coefficient == o.friction_coefficient && min_normal_force_N == o.min_normal_force_N;
  }
  bool operator!=(const Ground& o) const { return !(*this == o); }
};

}  // namespace biped

// One recorded sample of a closed-loop run as a value: what a row of its time series
// (timeseries.hpp) holds, and what reading timeseries.csv or .h5 back gives.
#pragma once

#include "biped/model/types.hpp"

#include <vector>

namespace biped {

struct SampleRecord {
  double t = 0.0;
  int step = 0;
  Stance stance = Stance::Right;
  // tau: applied to the plant (the command within the actuator limits); tau_commanded: the
  // controller's. gamma: the true Gamma = -M^{-1} Pi at the sample.
  VectorN q, q_d, qdot, qdot_d, tau, tau_commanded, gamma;
  // The controller's reported outputs (ControlOutput): empty vectors when it reports none.
  double toe_moment_required = 0.0;          // N m
  VectorN gamma_hat, weight_norm;
  std::vector<double> diagnostics;  // the controller's further diagnostics, named by diagnostic_names
  Point2 pivot_world = Point2::Zero();
  // The ground's force on the stance contact at the sample (N, world frame: x forward, y up), from
  // the actual plant with tau held: F = sum_i m_i a_com_i + m g y^.
  Point2 contact_force_N = Point2::Zero();
};

}  // namespace biped

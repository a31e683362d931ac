// The second gait designer: the direct collocation of one periodic step
// (collocation_transcription.hpp) solved by IPOPT (interior point, sparse, the exact constraint
// Jacobian, a limited-memory Hessian), warm-started from an existing gait file. The limits hold
// at every node and midpoint; the result is a gait for the `hzd` gait like the SLSQP design's
// (gait_optimizer.hpp), and its orbit record is that design's checkOrbit on a fine grid: the
// zero dynamics of the coefficients found, between the nodes as well as on them.
#pragma once

#include "biped/model/robot_description.hpp"
#include "gaits/gait_optimizer.hpp"
#include "gaits/periodic_gait_design.hpp"

#include <vector>

namespace biped::gaits {

class CollocationTranscription;

struct CollocationResult {
  PeriodicGaitDesign design;
  std::vector<double> x;               // the solution, in the transcription's layout
  double step_period_s = 0.0;          // T of the solution
  double cost = 0.0;                   // its own integral of |tau|^2 dt per m, N^2 m s
  std::vector<double> peak_torque_Nm;  // max over the nodes and midpoints of |tau_j| (0 at joint 0)
};

// Throws GaitDesignError when the request cannot be posed or the warm start does not fit it (its
// robot, its degree); a point that violates the constraints is returned with
// solver.max_violation and solver.active_constraint saying so, for the caller to refuse.
// `progress` receives IPOPT's iteration, its objective and its primal infeasibility.
CollocationResult optimizeGaitByCollocation(const RobotDescription& robot, const GaitDesignRequest& request,
                                            const PeriodicGaitDesign& warm_start, const DesignProgress& progress = {});

// The orbit of `gait` (on the nominal model, at its fixed point) sampled at the transcription's
// nodes and midpoints, equally spaced in time over its period: q, qdot, qddot, the torques of the
// nominal inverse dynamics, T, theta+, theta-, sigma+ and the coefficients.
std::vector<double> sampleGaitOnGrid(const RobotDescription& robot, const CollocationTranscription& transcription,
                                     const PeriodicGaitDesign& gait);

}  // namespace biped::gaits

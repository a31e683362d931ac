// The second gait designer: the direct collocation of one periodic step
// (collocation_transcription.hpp) solved by IPOPT (interior point, sparse, the exact constraint
// Jacobian and Lagrangian Hessian), from straight steps or warm-started from a gait file. The
// limits hold at every node and midpoint; the result is a gait for the `hzd` gait like the SLSQP
// design's (gait_optimizer.hpp). It is verified on a grid 20 times finer than its mesh (checkOrbit:
// the zero dynamics of the coefficients found, between the nodes as well as on them); where a
// constraint is exceeded there by more than 1 %, the mesh is doubled and the step solved again.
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
  double cost_of_transport = 0.0;      // its own positive joint work / (m g L), on the points
  std::vector<double> peak_torque_Nm;  // max over the nodes and midpoints of |tau_j| (0 at joint 0)
};

// Throws GaitDesignError when the request cannot be posed or the warm start does not fit it (its
// robot, its degree); a point that violates the constraints is returned with
// solver.max_violation and solver.active_constraint saying so, for the caller to refuse.
// `progress` receives IPOPT's iteration, its objective and its primal infeasibility.
CollocationResult optimizeGaitByCollocation(const RobotDescription& robot, const GaitDesignRequest& request,
                                            const PeriodicGaitDesign& warm_start, const DesignProgress& progress = {});

// The cold start: no gait to begin from. Straight steps (straightStepDesign) with the hip midway,
// a little behind and a little ahead, each played at a constant phase rate over the period the
// request's speed gives (else 0.3 sqrt(g l) per step length, l the standing hip height); the first
// whose solution holds every constraint is returned, else the least violated. With a
// torque_limit_margin, each start is first solved without it and the request then started from
// that gait's orbit.
CollocationResult optimizeGaitByCollocation(const RobotDescription& robot, const GaitDesignRequest& request,
                                            const DesignProgress& progress = {});

// A design's virtual constraints traced at the constant phase rate (theta- - theta+) / period_s,
// on the transcription's nodes and midpoints: q on the surface, qdot and qddot of that motion, the
// torques of the nominal inverse dynamics (the contact's residual left for the solver), the period,
// theta+, theta-, sigma+ and the coefficients. A start, not an orbit: nothing in it is feasible but
// the surface.
std::vector<double> traceAtConstantPhaseRate(const RobotDescription& robot, const CollocationTranscription& transcription,
                                             const PeriodicGaitDesign& design, double period_s);

// The orbit of `gait` (on the nominal model, at its fixed point) sampled at the transcription's
// nodes and midpoints, equally spaced in time over its period: q, qdot, qddot, the torques of the
// nominal inverse dynamics, T, theta+, theta-, sigma+ and the coefficients.
std::vector<double> sampleGaitOnGrid(const RobotDescription& robot, const CollocationTranscription& transcription,
                                     const PeriodicGaitDesign& gait);

}  // namespace biped::gaits

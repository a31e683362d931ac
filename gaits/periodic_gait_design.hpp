// A periodic walking gait designed for the zero dynamics (docs/gaits.md, "Gaits for the zero
// dynamics"): the virtual constraints of one step (phase variable, theta+, theta-, Bezier
// coefficients), the orbit they give on the nominal model, what was asked of the design, and
// how the solver got there. Written by `biped gait optimize`, read by the `hzd` gait; the file
// format is a TOML file of the same sections (gaits/periodic_gait_file.cpp).
#pragma once

#include "biped/model/ground.hpp"
#include "gaits/bezier.hpp"

#include <string>
#include <vector>

namespace biped::gaits {

// What the collocation minimises (docs/gaits.md, "Objectives"); the SLSQP design knows the first only.
enum class GaitObjective {
  TorqueSquared,    // the integral of |tau|^2 dt per step length (N^2 m s)
  CostOfTransport,  // the mechanical cost of transport: every joint's positive work / (m g d)
  PeakTorque,       // the largest |tau_j| over the joints and the step (N m), an epigraph variable
};

// What the design must satisfy, with defaults (the `[request]` table of a gait file, the keys of
// `biped gait optimize --config`).
struct GaitDesignRequest {
  int degree = 5;                    // of the Bezier polynomials (3..12)
  int grid_intervals = 24;           // even: Simpson's rule for V_Z, the period and the cost
  double step_length_m = 0.3;        // swing contact lands this far ahead of the stance contact
  double speed_mps = 0.0;            // > 0: the average speed is constrained to it; 0: free
  double multiplier_bound = 0.8;     // the Poincare map's multiplier delta^2 at most this
  // The floor the gait is for (biped/model/ground.hpp: the simulation's ground), recorded in the gait
  // file's [ground]; a run on another floor says so in its summary.
  Ground ground;
  // The design's bound on |F_x| / F_y at the stance contact and on the impulse's ratio: at most the
  // ground's friction coefficient (a margin below it for the controllers' transients).
  double max_friction_ratio = 0.6;
  double min_normal_force_fraction = 0.2;  // F_y >= this times the weight, all along the step
  double swing_clearance_m = 0.04;   // swing contact above 4 s (1 - s) times this (peak mid-step)
  double min_phase_rate_fraction = 0.2;    // zeta(theta) >= this^2 zeta+: thetadot never near zero
  // The old stance contact's upward speed just after the impact at least this times sqrt(g l), l
  // the standing hip height (0: it may leave the ground at zero speed and lift by accelerating).
  double min_lift_speed_fraction = 0.02;
  double max_joint_speed_radps = 10.0;     // |qdot_j| of every joint (the contact's too) along the orbit
  double max_torso_lean_rad = 0.5;         // the torso (the unpaired link) within this of vertical
  // rad: the design keeps every joint this far inside the robot file's limits (a margin for the
  // closed loop's tracking errors and the motion between the design's points).
  double joint_limit_margin_rad = 0.0;
  double max_torque_Nm = 0.0;              // > 0: |tau_j| of every actuated joint at most this (and the robot file's)
  // The design keeps every torque this fraction below its limit (the robot file's torque_limit or
  // max_torque): room for the feedback that tracks the gait in the closed loop.
  double torque_limit_margin = 0.0;
  // false: the robot file's torque limits are left out of the design (max_torque still holds), for
  // measuring the torque a gait needs (the frontier of docs/gaits.md); the gait file records it.
  bool robot_torque_limits = true;
  // Robustness of the impact to the model's uncertainty (collocation only): with robust_alpha > 0
  // the impact must also hold with the robot's actual masses at that level, frozen at
  // robust_instants instants of [0, 2 pi) s, for either leg in stance (clamped at the robot's
  // mass_floor): the impulse inside the floor's cone and the old stance contact lifting at
  // min_lift_speed_fraction (docs/gaits.md, "Robust to the masses").
  double robust_alpha = 0.0;
  int robust_instants = 4;
  GaitObjective objective = GaitObjective::TorqueSquared;
  // The collocation's mesh is doubled and the step solved again, at most this many times, while a
  // constraint on the verification grid (20 times finer) exceeds its bound by more than 1 %.
  int max_mesh_refinements = 2;
  int max_evaluations = 8000;
  double tolerance = 1e-8;           // SLSQP's relative tolerance on the cost and the variables
  double constraint_tolerance = 1e-7;  // on each scaled constraint
};

// The orbit of a design on the nominal model, at the fixed point of the Poincare map.
struct OrbitSummary {
  double delta = 0.0;           // sigma+ = delta sigma- at the impact
  double multiplier = 0.0;      // delta^2
  double zeta_plus = 0.0;       // zeta = sigma^2 / 2 just after the impact on the orbit
  double thetadot_plus_radps = 0.0;
  double step_period_s = 0.0;
  double speed_mps = 0.0;
  double step_length_m = 0.0;
  double min_normal_force_N = 0.0;
  double peak_friction_ratio = 0.0;  // max |F_x| / F_y over the step
  double impulse_friction_ratio = 0.0;  // |P_x| / P_y of the impact impulse
  double old_contact_lift_mps = 0.0;    // vertical velocity of the old stance contact after impact
  double min_swing_clearance_m = 0.0;   // min over 0.1 <= s <= 0.9 of the swing contact height
  double cost = 0.0;            // integral of |tau|^2 dt per step length, N^2 m s
  double cost_of_transport = 0.0;  // every actuated joint's positive work per step / (m g step length)
  std::vector<double> peak_torque_Nm;  // per joint (0: the passive contact, zero)
  // The verification: the orbit on `check_intervals` intervals of the phase (20 times the design's
  // mesh), each constraint at every one of its points. `between_grid_excess` names the constraints
  // exceeded there with the worst scaled excess of each kind (empty when none exceeds 1e-6);
  // `max_between_grid_excess` is the largest (scaled as the design scales them: relative for torque
  // and speed limits, of the weight for forces, of the hip height for heights, rad for angles).
  int check_intervals = 0;
  std::string between_grid_excess;
  double max_between_grid_excess = 0.0;
};

struct SolverRecord {
  std::string name;         // e.g. "NLopt 2.7.1 LD_SLSQP"
  std::string status;       // NLopt's result
  int evaluations = 0;
  int starts = 1;           // starting points tried (gait_optimizer.cpp)
  int mesh_intervals = 0;   // the grid the result was solved on (the request's, or refined from it)
  double time_s = 0.0;
  double max_violation = 0.0;  // of the scaled constraints at the result
  std::string active_constraint;  // the most violated (or most nearly active) constraint
};

struct PeriodicGaitDesign {
  std::string robot_name;
  std::string robot_path;
  std::vector<double> phase;  // c: theta = c q (n entries)
  double theta_plus_rad = 0.0, theta_minus_rad = 0.0;
  BezierCoefficients alpha;   // (n - 1) x (degree + 1)
  GaitDesignRequest request;
  OrbitSummary orbit;
  SolverRecord solver;
};

}  // namespace biped::gaits

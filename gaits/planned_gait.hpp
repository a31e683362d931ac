// The machinery shared by the built-in walking patterns: a Cartesian plan (hip position, torso
// angle, stance-foot and swing-foot orientation, swing toe-tip position) made of polynomial
// segments with continuous acceleration, and closed-form inverse kinematics per leg that turns
// it into the joint reference q_d with exact derivatives (gaits/jet.hpp).
//
// A pattern only chooses the footsteps: the world x of each step's pivot. Everything else
// follows from the settings (docs/gaits.md):
//   - the swing toe tip of step k starts where the previous stance toe tip was and lands exactly
//     on the next pivot at the planned time, at rest or (landing_speed > 0) moving straight down
//     at that speed, so that a small tracking error cannot leave it hovering just above the
//     ground; between, it rises by the clearance;
//   - the hip is midway between the two toe tips at every step boundary (shifted by the initial
//     posture's hip offset), at the walking hip height, moving with Catmull-Rom knot velocities;
//   - the stance foot keeps its planned posture (a pivot on its toe tip), the swing foot keeps
//     the mirrored posture, so it lands in exactly the posture the next stance foot needs;
//   - step 0 starts from the initial posture at rest with straight knees. There, every segment
//     has its first five derivatives zero, so the knee angle (the square root of a leg-length
//     deficit that then grows like t^6) starts with zero velocity and acceleration.
#pragma once

#include "biped/model/chain_geometry.hpp"
#include "biped/model/robot_description.hpp"
#include "gaits/gait.hpp"
#include "gaits/polynomial_segment.hpp"

#include <array>
#include <string>
#include <vector>

namespace biped::gaits {

// The planner is written for the toe-ball-ankle leg of the nine-link robot: nine coordinates in
// the tree and angle conventions of docs/model.md, "Conventions".
inline constexpr int kPlannedDof = 9;
using PlannedVector = Eigen::Matrix<double, kPlannedDof, 1>;

// Throws ParameterError, naming the robot file and what differs, unless `robot` has that
// structure (its numbers may differ): `gait` names the pattern in the message.
void requireNineLinkStructure(const RobotDescription& robot, const std::string& gait);

// The range of every chain joint the plan may use (rad). The paper gives no joint limits; these
// are the planner's own, for a human-like posture: knees bend forward only (stance knee q3 >= 0,
// swing knee q6 <= 0, opposite signs because the angles are counter-clockwise relative angles),
// hips within +-1.6 rad, ankle and ball interior angles within their anatomical range.
struct JointLimits {
  PlannedVector lower, upper;
};
const JointLimits& planningJointLimits();

struct GaitSettings {
  int steps = 6;
  double step_length_m = 0.3;
  double step_time_s = 0.8;
  double hip_height_m = 1.0;
  double hip_bob_m = 0.005;
  double swing_clearance_m = 0.03;
  double landing_speed_mps = 0.0;  // downward speed of the swing toe tip as it reaches the ground
  double torso_pitch_rad = 0.0;
  double stance_toe_angle_rad = 1.92;
  double stance_ball_angle_rad = 1.92;
  double min_knee_flexion_rad = 0.1;
  PlannedVector initial_posture = PlannedVector::Zero();
  Stance first_stance = Stance::Right;
};

// What distinguishes the patterns: the world x of the stance toe tip of each step for a number of
// steps and a step length (steps + 1 values; the last is where the final swing toe tip lands).
using PivotLayout = std::vector<double> (*)(int steps, double step_length_m);

class PlannedGait : public Gait {
 public:
  // Throws ParameterError for any request the legs cannot reach or that leaves
  // planningJointLimits(), naming the parameter and the limit.
  PlannedGait(const RobotDescription& robot, const GaitSettings& settings, PivotLayout layout);

  int stepCount() const override { return static_cast<int>(steps_.size()); }
  double stepDuration(int step) const override { return steps_.at(step).duration_s; }
  Stance stance(int step) const override { return steps_.at(step).stance; }
  Point2 pivot(int step) const override;
  GaitSample sample(int step, double s) const override;
  CartesianSample cartesian(int step, double s) const override;

  const GaitSettings& settings() const { return settings_; }
  const ChainModel& chain(Stance stance) const { return stance == Stance::Right ? right_chain_ : left_chain_; }

 private:
  // One planned coordinate over a step: its value at the step's start and the displacement.
  struct Coordinate {
    double start = 0.0;
    PolynomialSegment displacement;
  };
  struct StepPlan {
    Stance stance = Stance::Right;
    double duration_s = 0.0;
    double pivot_x = 0.0;
    Coordinate hip_x, hip_y, torso, stance_toe, stance_foot, swing_foot, swing_toe, toe_x, toe_y;
    // Leg vectors at the step's start (stance: ankle -> hip, swing: hip -> ankle) and
    // 1 - cos(knee flexion) there; see legFlexion().
    Point2 stance_leg_start = Point2::Zero(), swing_leg_start = Point2::Zero();
    double stance_deficit_start = 0.0, swing_deficit_start = 0.0;
  };
  // Everything one evaluation produces, as jets.
  struct Evaluation {
    std::array<Jet, kPlannedDof> q;
    Jet2 hip, stance_ankle, swing_ankle, swing_toe_tip;  // world frame
    Jet torso;
    Jet stance_deficit, swing_deficit;  // 1 - cos(knee flexion); negative = leg over-stretched
  };

  // Builds the plan without judging it (used again by the limit search of checkPlan()).
  struct Unchecked {};
  PlannedGait(const ChainModel& right, const ChainModel& left, const GaitSettings& settings, PivotLayout layout, Unchecked);

  // `after_end_s` > 0: that long past the step's planned end (tau = 1), the held landing posture.
  Evaluation evaluate(const StepPlan& step, double tau, double after_end_s = 0.0) const;
  void checkReachable() const;
  void checkPlan() const;
  // Dense scan for a leg longer than it can be; returns "" or where it happens.
  std::string findOverStretch() const;
  // Largest value of one setting (by bisection between `feasible` and `infeasible`) for which
  // the plan over-stretches no leg; NaN if even `feasible` over-stretches one.
  double overStretchLimit(double GaitSettings::*field, double feasible, double infeasible) const;

  GaitSettings settings_;
  PivotLayout layout_;
  std::vector<double> pivot_x_;
  ChainModel right_chain_, left_chain_;
  std::vector<StepPlan> steps_;
};

}  // namespace biped::gaits

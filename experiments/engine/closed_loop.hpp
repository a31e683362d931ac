// The closed loop: the actual plant (biped/plants/plant_backend.hpp: Simbody with ActualPlantForce, or
// the closed form with fixed-step RK4), a gait, and a controller sampled with a zero-order hold,
// over several steps with touchdown, impact and stance exchange; what it watches are monitors
// (monitor.hpp, monitors.hpp).
//
// Per control sample at t_k: read the measured state; evaluate the nominal terms there once (the
// gait, the controller and the recorded uncertainty share them), the posture and the gait's
// reference for the current step at t_k - (its actual start); ask the controller; compute the
// actual plant's response with the torque held (its acceleration, the true uncertainty, the
// ground's force on the stance contact); hold tau and integrate to t_k + h. The monitors are asked
// at each of these points and may end the run or report a touchdown. At a touchdown the impact
// map (biped/dynamics/impact_map.hpp) gives the post-impact velocities, the coordinates are
// relabelled (biped::exchangeStance), the plant continues on the tree of the other stance, the
// controller is told (it keeps what it learned) and the reference continues with the next step
// from the touchdown instant. A touchdown earlier or later than planned is recorded; beyond the
// planned end the gait holds the landing posture for at most `touchdown_grace_s`.
//
// The stance contact (joint 0, a pin at the stance toe tip or point foot) is checked every sample
// against the ground (biped/model/ground.hpp): the ground's force on it, F = sum_i m_i a_com_i +
// m g y^ of the actual plant at the sample (actual masses at t, the actual acceleration with tau
// held), must have F_y >= min_normal_force and |F_x| <= mu F_y; at a touchdown the impulse on the
// new contact must lie in the friction cone and the old contact must leave the ground (its
// vertical velocity after the impact > 0). contact_limits "stop" ends the run at the first
// violation with status lift-off, slip, impact-slip or no-lift-off; "record" only reports them
// (ContactMetrics). The actuators' torque_limit clamps the command before the plant
// (actuator_limits), a joint past its range ends the run (joint_limits); events between samples
// are located (experiments/engine/event_location.hpp).
#pragma once

#include "biped/dynamics/robot_model.hpp"
#include "controllers/controller.hpp"
#include "experiments/engine/run_result.hpp"
#include "experiments/engine/simulation_settings.hpp"
#include "gaits/gait.hpp"

#include <memory>
#include <vector>

namespace biped {

// When a run ends (s). planned_s: duration_s when set, else the gait's duration (one step in single
// support) plus touchdown_grace_s. latest_s: the same, except for a gait that follows the state,
// whose run ends at its last touchdown, ten times its duration at the latest.
struct RunEnd {
  double planned_s = 0.0, latest_s = 0.0;
};
RunEnd runEnd(const gaits::Gait& gait, const SimulationSettings& settings);

struct ClosedLoopSample;

// The closed loop one control sample at a time, for a caller that watches or drives it between
// samples (the Python module's Simulation); simulateClosedLoop runs it to its end. The robot, gait,
// controller and settings must outlive it; the controller is reset on construction.
class ClosedLoopSimulation {
 public:
  ClosedLoopSimulation(const std::shared_ptr<const RobotModel>& robot, UncertaintyLevels levels,
                       const gaits::Gait& gait, Controller& controller, const SimulationSettings& settings);
  ~ClosedLoopSimulation();
  ClosedLoopSimulation(const ClosedLoopSimulation&) = delete;
  ClosedLoopSimulation& operator=(const ClosedLoopSimulation&) = delete;

  // Runs through the next control sample (with a touchdown located before it) and holds its
  // torque to the following one, where the plant then is. False when the run ended in it (or had
  // ended): a stop, an error (never thrown, as for simulateClosedLoop) or the run's end.
  bool step();
  bool ended() const { return ended_; }

  // The plant's state: at the next control sample after step(); before a touchdown located
  // inside the interval just integrated, which the next step() applies.
  double time() const;  // s
  const VectorN& q() const;
  const VectorN& qdot() const;
  // The last sample the loop completed: its input (measured state, reference, nominal terms), the
  // controller's output and the torque applied, the stance, the step and its phase.
  const ClosedLoopSample& lastSample() const;
  const std::vector<TouchdownRecord>& touchdowns() const;  // so far

  // What the monitors watched, as simulateClosedLoop returns it; once. Before the run's end it is
  // the run so far (its status is that of what has happened, end_time the last sample's).
  SimulationResult finish();

 private:
  struct Loop;
  std::unique_ptr<Loop> loop_;
  bool ended_ = false;
  bool finished_ = false;
};

// Runs one scenario on the shared constant model. The controller is reset at the start. Never
// throws for what happens in the simulation (unphysical model, divergence): those end the run with
// status error and what was recorded up to then.
SimulationResult simulateClosedLoop(const std::shared_ptr<const RobotModel>& robot, UncertaintyLevels levels,
                                    const gaits::Gait& gait, Controller& controller, const SimulationSettings& settings);

}  // namespace biped

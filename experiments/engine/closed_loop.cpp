#include "experiments/engine/closed_loop.hpp"

#include "biped/dynamics/generic_scalar_dynamics.hpp"
#include "biped/dynamics/impact_map.hpp"
#include "biped/support/number_text.hpp"
#include "experiments/engine/monitors.hpp"

#include <chrono>
#include <cmath>

namespace biped {

namespace {

// Thrown inside the loop for a defect of the controller; the run ends with status error.
struct RunStopped : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The ground's force on the stance contact (N, world x forward, y up) from the actual plant at one
// sample: the rate of the total linear momentum plus the weight, F = sum_i m_i a_com_i + m g y^,
// with the actual masses at t and the actual acceleration qdd with tau held. The masses are
// taken as constant over the instant: with time-varying masses (Table 1's m1, m3) the
// momentum's rate would also carry sum_i (dm_i/dt) v_com_i, which is not included (the paper's
// plant equation has no such term either unless robot.mass_rate_term).
//
// `md` needs only what generic::contactForce reads, the mass-weighted centre of mass h = A^T m,
// h~ = B^T m of the distribution (planar_dynamics.cpp; A, B: the centre-of-mass coefficient rows):
// filled here from the masses, K and S left empty.
Point2 contactForce(const ChainModel& chain, const ActualMasses& masses, MassDistribution& md, double gravity_mps2,
                    const VectorN& q, const VectorN& qdot, const VectorN& qdd) {
  md.h.noalias() = chain.com_along.transpose() * masses.kg;
  if (chain.has_across) md.h_across.noalias() = chain.com_across.transpose() * masses.kg;
  const generic::Trig<double> trig = generic::trig<double>(chain, q);
  const generic::Vec2<double> f =
      generic::contactForce<double>(chain, md, masses.kg.sum(), gravity_mps2, trig, qdot, qdd);
  return Point2(f[0], f[1]);
}

std::chrono::steady_clock::time_point wallDeadline(std::chrono::steady_clock::time_point start, double limit_s) {
  if (!(limit_s > 0.0)) return std::chrono::steady_clock::time_point::max();
  return start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(limit_s));
}

// One run's loop state and its steps; simulateClosedLoop composes them.
class CoreLoop {
 public:
  CoreLoop(const std::shared_ptr<const RobotModel>& robot, UncertaintyLevels levels, const gaits::Gait& gait,
           Controller& controller, const SimulationSettings& settings);

  Verdict measure();    // the sample's time and measured state
  Verdict reference();  // the nominal terms, the posture and the gait's reference
  bool touchDown();     // applies a touchdown at the sample; false when the run ends there
  Verdict control();    // the controller and the actual plant's response to its torque
  bool atEnd() const { return at_end_; }
  void advance();       // zero-order hold: tau over [t, t + h]
  // Records a verdict that ends the run; false when it proceeds.
  bool ends(const Verdict& v);
  void stopOnCurrentException();
  SimulationResult finish();

 private:
  // Asks every monitor at one point of the sample (monitor.hpp: the first verdict that is not
  // Proceed decides; StopAfterThisSample completes the sample first).
  Verdict ask(Verdict (Monitor::*point)(const ClosedLoopSample&));

  std::chrono::steady_clock::time_point wall_start_;
  std::shared_ptr<const RobotModel> robot_;
  const gaits::Gait& gait_;
  Controller& controller_;
  const SimulationSettings& settings_;
  double h_;
  RunEnd end_;
  std::unique_ptr<PlantBackend> plant_;
  RunMonitors monitors_;
  ClosedLoopSample sample_;
  std::vector<double> diagnostics_;
  MassDistribution contact_distribution_;  // its centre-of-mass part, for the contact force
  SimulationResult result_;
  long k_ = 0;                  // the sample's index: t = k h
  long controlled_samples_ = 0;
  bool at_end_ = false;
};

CoreLoop::CoreLoop(const std::shared_ptr<const RobotModel>& robot, UncertaintyLevels levels, const gaits::Gait& gait,
                   Controller& controller, const SimulationSettings& settings)
    : wall_start_(std::chrono::steady_clock::now()),
      robot_(robot),
      gait_(gait),
      controller_(controller),
      settings_(settings),
      h_(settings.sample_period_s),
      end_(runEnd(gait, settings)) {
  const RobotDescription& description = robot->description();
  for (const LinkData& link : description.links) result_.link_names.push_back(link.name);
  const auto deadline = wallDeadline(wall_start_, settings.max_wall_time_s);
  plant_ = makePlant(settings.plant, robot, levels, {settings.integrator_accuracy, settings.plant_substeps});
  plant_->setWallDeadline(deadline);
  sample_.stance = gait.stance(0);
  sample_.pivot_world = gait.pivot(0);
  const gaits::GaitSample start = gait.sample(0, 0.0);
  plant_->setState(sample_.stance, start.q_d, start.qdot_d, 0.0);
  controller.reset(NominalModel(robot, sample_.stance, settings.stance_toe), true);
  result_.control_outputs = controller.outputs();
  result_.diagnostic_names = controller.diagnosticNames();
  diagnostics_.assign(result_.diagnostic_names.size(), 0.0);
  sample_.input.nominal = DynamicsTerms(robot->dof());
  monitors_ = standardMonitors(settings, gait, description, result_.control_outputs, deadline, end_.planned_s, end_.latest_s);
  if (monitors_.recorder) monitors_.recorder->setDiagnostics(&diagnostics_);
}

Verdict CoreLoop::ask(Verdict (Monitor::*point)(const ClosedLoopSample&)) {
  Verdict pending;
  for (const auto& monitor : monitors_.all) {
    Verdict v = ((*monitor).*point)(sample_);
    if (v.action == Verdict::Action::StopAfterThisSample) {
      if (pending.proceeds()) pending = std::move(v);
      sample_.last = true;
    } else if (!v.proceeds()) {
      return v;
    }
  }
  return pending;
}

Verdict CoreLoop::measure() {
  ControlInput& in = sample_.input;
  sample_.t = in.t = k_ * h_;
  in.dt = controlled_samples_ == 0 ? 0.0 : h_;  // time since the controller's previous sample
  in.q = plant_->q();
  in.qdot = plant_->qdot();
  at_end_ = sample_.t + 0.5 * h_ >= end_.latest_s;
  sample_.last = at_end_;
  return ask(&Monitor::measured);
}

Verdict CoreLoop::reference() {
  const BipedDynamics& dyn = plant_->dynamics();
  ControlInput& in = sample_.input;
  sample_.chain = &dyn.chain();
  dyn.nominal(in.q, in.qdot, in.nominal);
  sample_.posture = dyn.posture(in.q, PostureParts::JointsAndContact);
  // How far the step has come: the time for a time-based gait, the phase variable for one that
  // follows the state (zero_dynamics_gait.hpp).
  const double s = sample_.t - sample_.step_start;
  const bool state_gait = gait_.stateDependent();
  const gaits::GaitSample ref =
      state_gait ? gait_.sampleAtState(sample_.step, s, in.q, in.qdot, in.nominal) : gait_.sample(sample_.step, s);
  sample_.phase = state_gait ? ref.phase : s / gait_.stepDuration(sample_.step);
  in.reference.q = ref.q_d;
  in.reference.qdot = ref.qdot_d;
  in.reference.qddot = ref.qddot_d;
  return ask(&Monitor::referenced);
}

bool CoreLoop::touchDown() {
  const BipedDynamics& dyn = plant_->dynamics();
  const ChainModel& chain = dyn.chain();
  const ControlInput& in = sample_.input;
  const int step = sample_.step;
  TouchdownRecord td;
  td.step = step;
  td.t = sample_.t;
  td.planned_t = sample_.step_start + gait_.stepDuration(step);
  td.x_world = sample_.pivot_world.x() + sample_.posture.swing_contact.x();
  td.planned_x = gait_.pivot(step + 1).x();
  const ImpactResult impact = touchdownImpact(chain, dyn.actualMasses(sample_.t).kg, in.q, in.qdot);
  td.impulse_Ns = impact.impulse_Ns;
  td.old_contact_velocity_y = impact.base_velocity.y();
  td.impulse_in_friction_cone = settings_.ground.insideFrictionCone(impact.impulse_Ns);
  Verdict first;
  for (const auto& monitor : monitors_.all) {
    Verdict v = monitor->touchedDown(td, impact);
    if (first.proceeds()) first = std::move(v);
  }
  if (ends(first) || step + 1 == gait_.stepCount()) return false;  // a stop, or the walk is over
  VectorN q_new, qdot_new;
  exchangeStance(chain, in.q, impact.qdot_plus, q_new, qdot_new);
  // The new pivot is on the ground: the toe tip's height at detection (under one sample's
  // travel) is dropped.
  sample_.pivot_world = Point2(td.x_world, 0.0);
  sample_.step = step + 1;
  sample_.step_start = sample_.t;
  sample_.stance = gait_.stance(sample_.step);
  plant_->setState(sample_.stance, q_new, qdot_new, sample_.t);
  controller_.reset(NominalModel(robot_, sample_.stance, settings_.stance_toe), false);
  return true;
}

Verdict CoreLoop::control() {
  const BipedDynamics& dyn = plant_->dynamics();
  const ControlInput& in = sample_.input;
  ControlOutput& out = sample_.output;
  controller_.computeControl(in, out);
  if (out.tau.size() != in.q.size())
    throw RunStopped("the controller returned " + std::to_string(out.tau.size()) + " torques for " +
                     std::to_string(in.q.size()) + " joints" + atTime(sample_.t));
  controller_.diagnostics(diagnostics_);
  ++controlled_samples_;
  // The actual acceleration at the sample with tau held: the first stage of the advance, computed once.
  plant_->startAcceleration(out.tau, sample_.qdd_actual);
  dyn.uncertaintyFromAcceleration(in.nominal, out.tau, sample_.qdd_actual, sample_.uncertainty);
  sample_.masses = dyn.actualMasses(sample_.t);
  sample_.contact_force_N = contactForce(dyn.chain(), sample_.masses, contact_distribution_,
                                         robot_->description().gravity_mps2, in.q, in.qdot, sample_.qdd_actual);
  return ask(&Monitor::controlled);
}

void CoreLoop::advance() {
  plant_->advance(sample_.output.tau, (k_ + 1) * h_);
  ++k_;
}

bool CoreLoop::ends(const Verdict& v) {
  if (v.proceeds()) return false;
  result_.status = v.status;
  result_.error = v.reason;
  return true;
}

void CoreLoop::stopOnCurrentException() {
  result_.status = RunStatus::Error;
  try {
    throw;
  } catch (const WallTimeExceeded& e) {
    result_.status = RunStatus::WallTimeLimit;
    result_.error = "the run took more than max_wall_time = " + shortestText(settings_.max_wall_time_s) +
                    " s of wall-clock time: " + e.what();
  } catch (const UnphysicalModelError& e) {
    result_.error = std::string("unphysical actual model: ") + e.what();
  } catch (const PlantStopped& e) {
    result_.error = e.what();
  } catch (const RunStopped& e) {
    result_.error = e.what();
  } catch (const std::exception& e) {
    result_.error = std::string(e.what()) + atTime(sample_.t);
  }
}

SimulationResult CoreLoop::finish() {
  for (const auto& monitor : monitors_.all) monitor->report(result_);
  result_.end_time = sample_.t;
  result_.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start_).count();
  return std::move(result_);
}

}  // namespace

RunEnd runEnd(const gaits::Gait& gait, const SimulationSettings& settings) {
  if (settings.duration_s > 0) return {settings.duration_s, settings.duration_s};
  if (settings.mode != SimulationSettings::Mode::Walk) return {gait.stepDuration(0), gait.stepDuration(0)};
  // A gait that follows the state sets its own pace (a walk started from rest, or slowed by
  // uncertainty, takes longer than the orbit's period per step): the run ends at the last
  // touchdown, with ten times the planned duration as a cap.
  const double planned = gait.duration() + settings.touchdown_grace_s;
  return {planned, gait.stateDependent() ? 10.0 * gait.duration() + settings.touchdown_grace_s : planned};
}

SimulationResult simulateClosedLoop(const std::shared_ptr<const RobotModel>& robot, UncertaintyLevels levels,
                                    const gaits::Gait& gait, Controller& controller, const SimulationSettings& settings) {
  CoreLoop loop(robot, levels, gait, controller, settings);
  try {
    for (;;) {
      if (loop.ends(loop.measure())) break;
      const Verdict referenced = loop.reference();
      if (referenced.action == Verdict::Action::Touchdown) {
        if (loop.touchDown()) continue;  // the same instant again, on the new stance
        break;
      }
      if (loop.ends(referenced) || loop.ends(loop.control()) || loop.atEnd()) break;
      loop.advance();
    }
  } catch (...) {
    loop.stopOnCurrentException();
  }
  return loop.finish();
}

}  // namespace biped

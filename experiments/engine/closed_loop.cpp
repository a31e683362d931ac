#include "experiments/engine/closed_loop.hpp"

#include "biped/dynamics/impact_map.hpp"
#include "biped/support/number_text.hpp"
#include "experiments/engine/event_location.hpp"
#include "experiments/engine/monitors.hpp"

#include <chrono>
#include <cmath>

namespace biped {

namespace {

// Thrown inside the loop for a defect of the controller; the run ends with status error.
struct RunStopped : std::runtime_error {
  using std::runtime_error::runtime_error;
};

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
  // Acts on a Locate verdict (monitor.hpp): moves the sample to the located instant and returns
  // the asking monitor's verdict there; any other verdict is returned as it is.
  Verdict locate(Verdict v, Verdict (Monitor::*point)(const ClosedLoopSample&));
  bool touchDown();     // applies a touchdown at the sample; false when the run ends there
  Verdict control();    // the controller (at a Control sample) and the actual plant's response to the torque
  bool atEnd() const { return at_end_; }
  void advance();       // zero-order hold: tau to the next control sample
  // Records a verdict that ends the run; false when it proceeds.
  bool ends(const Verdict& v);
  // The steps above, through one control sample (and a touchdown before it); false when the run ends.
  bool runSample();
  void stopOnCurrentException();
  SimulationResult finish();

  const PlantBackend& plant() const { return *plant_; }
  const ClosedLoopSample& sample() const { return sample_; }
  const std::vector<TouchdownRecord>& touchdowns() const { return touchdowns_; }

 private:
  // Asks every monitor at one point of the sample (monitor.hpp: the first verdict that is not
  // Proceed decides; StopAfterThisSample completes the sample first), from the one after `after`.
  Verdict ask(Verdict (Monitor::*point)(const ClosedLoopSample&), const Monitor* after = nullptr);
  void computeReference();
  void computeResponse();  // the plant's acceleration with output.tau held, the uncertainty, the contact force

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
  IntervalStart interval_;  // the interval that ends at the sample (invalid before the first)
  std::vector<double> diagnostics_;
  std::vector<TouchdownRecord> touchdowns_;  // so far, for a caller that steps the loop
  BipedDynamics::ContactScratch contact_scratch_;  // the masses' centre-of-mass part, for the contact force
  VectorN torque_limit_;                   // N m per joint, the robot file's (infinite: none)
  SimulationResult result_;
  long k_ = 0;                  // the control sample's index: t = k h
  long controlled_samples_ = 0;
  double last_control_t_ = 0.0;       // s, the controller's previous sample
  bool last_control_on_grid_ = true;  // it was a sample of the grid (not a touchdown's instant)
  bool after_impact_ = false;   // the next sample is the post-impact state of a touchdown inside an interval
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
  torque_limit_.resize(description.dof());
  for (int j = 0; j < description.dof(); ++j) {
    torque_limit_[j] = description.joints[j].torque_limit_Nm;
    result_.joint_names.push_back(description.joints[j].name);
  }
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

Verdict CoreLoop::ask(Verdict (Monitor::*point)(const ClosedLoopSample&), const Monitor* after) {
  const Monitor::Point bit = point == &Monitor::measured     ? Monitor::kMeasured
                             : point == &Monitor::referenced ? Monitor::kReferenced
                                                             : Monitor::kControlled;
  Verdict pending;
  bool asking = after == nullptr;
  for (const auto& monitor : monitors_.all) {
    if (!asking) {
      asking = monitor.get() == after;
      continue;
    }
    if (!monitor->listensTo(bit)) continue;
    Verdict v = ((*monitor).*point)(sample_);
    if (v.action == Verdict::Action::StopAfterThisSample) {
      if (pending.proceeds()) pending = std::move(v);
      sample_.last = true;
    } else if (!v.proceeds()) {
      v.from = monitor.get();
      return v;
    }
  }
  return pending;
}

Verdict CoreLoop::measure() {
  ControlInput& in = sample_.input;
  // A post-impact state inside an interval: the controller is asked there only with
  // touchdown_control = sample.
  const bool held = after_impact_ && settings_.touchdown_control == SimulationSettings::TouchdownControl::Hold;
  sample_.kind = held ? ClosedLoopSample::Kind::AfterImpact : ClosedLoopSample::Kind::Control;
  sample_.t = in.t = after_impact_ ? plant_->time() : k_ * h_;
  // The time since the controller's previous sample: h on the grid (exactly, not a difference).
  const bool on_grid = !after_impact_;
  in.dt = controlled_samples_ == 0 ? 0.0 : on_grid && last_control_on_grid_ ? h_ : sample_.t - last_control_t_;
  in.q = plant_->q();
  in.qdot = plant_->qdot();
  at_end_ = !after_impact_ && sample_.t + 0.5 * h_ >= end_.latest_s;
  sample_.last = at_end_;
  return ask(&Monitor::measured);
}

void CoreLoop::computeReference() {
  const BipedDynamics& dyn = plant_->dynamics();
  ControlInput& in = sample_.input;
  sample_.chain = &dyn.chain();
  // The nominal terms, the posture and the ground's force (computeResponse) share the sample's
  // trigonometry: computed once.
  absoluteAngleTrig(dyn.chain(), in.q, sample_.trig);
  dyn.nominal(sample_.trig, in.qdot, in.nominal);
  sample_.posture = dyn.posture(sample_.trig, PostureParts::JointsAndContact);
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
}

Verdict CoreLoop::reference() {
  computeReference();
  return ask(&Monitor::referenced);
}

Verdict CoreLoop::locate(Verdict v, Verdict (Monitor::*point)(const ClosedLoopSample&)) {
  if (v.action != Verdict::Action::Locate) return v;
  Monitor& from = *v.from;
  EventWitness& witness = *v.witness;
  const BipedDynamics& dyn = plant_->dynamics();
  ControlInput& in = sample_.input;
  // The witness at both ends of the interval with the torque held over it: a root inside needs it
  // > 0 at the start and <= 0 at the end (else the event is at the sample: a new torque there, or
  // a guard armed only there, made it).
  bool inside = interval_.valid && interval_.stance == sample_.stance && sample_.kind == ClosedLoopSample::Kind::Control;
  const double value_end = inside ? witness.value({sample_.t, in.q, in.qdot, interval_.output.tau, dyn}) : 0.0;
  inside = inside && value_end <= 0.0;
  const double value_start =
      inside ? witness.value({interval_.t, interval_.q, interval_.qdot, interval_.output.tau, dyn}) : 0.0;
  inside = inside && value_start > 0.0;
  if (inside) {
    const LocatedEvent event = locateEvent(*plant_, interval_, sample_.t, value_start, value_end, witness);
    sample_.kind = ClosedLoopSample::Kind::Event;
    sample_.t = in.t = event.t;
    in.q = plant_->q();
    in.qdot = plant_->qdot();
    sample_.last = false;
    at_end_ = false;
    computeReference();
    sample_.output = interval_.output;
    computeResponse();
  }
  Verdict at = from.located(sample_);
  if (at.action != Verdict::Action::StopAfterThisSample) return at;
  // The sample is completed by the monitors after the one that asked (those before it proceeded).
  sample_.last = true;
  Verdict later = ask(point, &from);
  return later.action == Verdict::Action::Stop ? later : at;
}

bool CoreLoop::touchDown() {
  const BipedDynamics& dyn = plant_->dynamics();
  const ChainModel& chain = dyn.chain();
  const ControlInput& in = sample_.input;
  const int step = sample_.step;
  // A touchdown located inside the interval: its pre-impact state is the step's last record.
  if (sample_.kind == ClosedLoopSample::Kind::Event && ends(ask(&Monitor::controlled))) return false;
  TouchdownRecord td;
  td.step = step;
  td.t = sample_.t;
  td.planned_t = sample_.step_start + gait_.stepDuration(step);
  td.x_world = sample_.pivot_world.x() + sample_.posture.swing_contact.x();
  td.planned_x = gait_.pivot(step + 1).x();
  td.penetration_m = std::max(0.0, -sample_.posture.swing_contact.y());
  const ImpactResult impact = touchdownImpact(chain, dyn.actualMasses(sample_.t).kg, in.q, in.qdot);
  td.impulse_Ns = impact.impulse_Ns;
  td.old_contact_velocity_y = impact.base_velocity.y();
  td.impulse_in_friction_cone = settings_.ground.insideFrictionCone(impact.impulse_Ns);
  touchdowns_.push_back(td);
  Verdict first;
  for (const auto& monitor : monitors_.all) {
    Verdict v = monitor->touchedDown(td, impact);
    if (first.proceeds()) first = std::move(v);
  }
  if (ends(first) || step + 1 == gait_.stepCount()) return false;  // a stop, or the walk is over
  VectorN q_new, qdot_new;
  exchangeStance(chain, in.q, impact.qdot_plus, q_new, qdot_new);
  // The new pivot is on the ground: the toe tip's height at the impact (within the located
  // event's tolerance, or under one sample's travel when it was found at a sample) is dropped.
  sample_.pivot_world = Point2(td.x_world, 0.0);
  sample_.step = step + 1;
  sample_.step_start = sample_.t;
  sample_.stance = gait_.stance(sample_.step);
  plant_->setState(sample_.stance, q_new, qdot_new, sample_.t);
  controller_.reset(NominalModel(robot_, sample_.stance, settings_.stance_toe), false);
  // Inside an interval the torques stay held to its end, on the joints they drive (new labels).
  after_impact_ = sample_.kind == ClosedLoopSample::Kind::Event;
  if (after_impact_) {
    exchangeStanceTorque(chain, sample_.output.tau, interval_.output.tau);
    exchangeStanceTorque(chain, sample_.tau_commanded, interval_.tau_commanded);
  }
  return true;
}

void CoreLoop::computeResponse() {
  const BipedDynamics& dyn = plant_->dynamics();
  const ControlInput& in = sample_.input;
  // The actual acceleration at the sample with tau held: the first stage of the advance, computed once.
  plant_->startAcceleration(sample_.output.tau, {&sample_.trig, &in.nominal}, sample_.qdd_actual);
  dyn.uncertaintyFromAcceleration(in.nominal, sample_.output.tau, sample_.qdd_actual, sample_.uncertainty);
  sample_.masses = dyn.actualMasses(sample_.t);
  sample_.contact_force_N = dyn.contactForce(sample_.masses, sample_.trig, in.qdot, sample_.qdd_actual, contact_scratch_);
}

Verdict CoreLoop::control() {
  const ControlInput& in = sample_.input;
  ControlOutput& out = sample_.output;
  if (sample_.kind == ClosedLoopSample::Kind::Control) {
    controller_.computeControl(in, out);
    if (out.tau.size() != in.q.size())
      throw RunStopped("the controller returned " + std::to_string(out.tau.size()) + " torques for " +
                       std::to_string(in.q.size()) + " joints" + atTime(sample_.t));
    // The actuators apply what they can: the plant gets the command within torque_limit.
    sample_.tau_commanded = out.tau;
    if (settings_.actuator_limits != SimulationSettings::ActuatorLimits::None)
      out.tau = out.tau.cwiseMax(-torque_limit_).cwiseMin(torque_limit_);
    controller_.diagnostics(diagnostics_);
    ++controlled_samples_;
    last_control_t_ = sample_.t;
    last_control_on_grid_ = sample_.t == k_ * h_;
  } else {
    out = interval_.output;  // held (relabelled after an impact)
    sample_.tau_commanded = interval_.tau_commanded;
  }
  computeResponse();
  return ask(&Monitor::controlled);
}

void CoreLoop::advance() {
  // A post-impact state inside an interval goes to that interval's end: the grid does not move.
  const bool on_grid = sample_.kind == ClosedLoopSample::Kind::Control && sample_.t == k_ * h_;
  interval_.valid = true;
  interval_.t = sample_.t;
  interval_.stance = sample_.stance;
  interval_.q = sample_.input.q;
  interval_.qdot = sample_.input.qdot;
  interval_.output = sample_.output;
  interval_.tau_commanded = sample_.tau_commanded;
  after_impact_ = false;
  if (on_grid) ++k_;
  plant_->advance(sample_.output.tau, k_ * h_);
}

bool CoreLoop::ends(const Verdict& v) {
  if (v.proceeds()) return false;
  result_.status = v.status;
  result_.error = v.reason;
  return true;
}

bool CoreLoop::runSample() {
  for (;;) {
    if (ends(measure())) return false;
    const Verdict referenced = locate(reference(), &Monitor::referenced);
    if (referenced.action == Verdict::Action::Touchdown) {
      if (touchDown()) continue;  // the post-impact state at the same instant, on the new stance
      return false;
    }
    if (referenced.action == Verdict::Action::Stop) {
      ends(referenced);
      return false;
    }
    // StopAfterThisSample (a located fall): the sample is completed, and recorded, first.
    const Verdict controlled = locate(control(), &Monitor::controlled);
    if (ends(controlled.proceeds() ? referenced : controlled) || atEnd()) return false;
    advance();
    return true;
  }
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

struct ClosedLoopSimulation::Loop : CoreLoop {
  using CoreLoop::CoreLoop;
};

ClosedLoopSimulation::ClosedLoopSimulation(const std::shared_ptr<const RobotModel>& robot, UncertaintyLevels levels,
                                           const gaits::Gait& gait, Controller& controller,
                                           const SimulationSettings& settings)
    : loop_(std::make_unique<Loop>(robot, levels, gait, controller, settings)) {}

ClosedLoopSimulation::~ClosedLoopSimulation() = default;

bool ClosedLoopSimulation::step() {
  if (ended_) return false;
  try {
    ended_ = !loop_->runSample();
  } catch (...) {
    loop_->stopOnCurrentException();
    ended_ = true;
  }
  return !ended_;
}

double ClosedLoopSimulation::time() const { return loop_->plant().time(); }
const VectorN& ClosedLoopSimulation::q() const { return loop_->plant().q(); }
const VectorN& ClosedLoopSimulation::qdot() const { return loop_->plant().qdot(); }
const ClosedLoopSample& ClosedLoopSimulation::lastSample() const { return loop_->sample(); }
const std::vector<TouchdownRecord>& ClosedLoopSimulation::touchdowns() const { return loop_->touchdowns(); }

SimulationResult ClosedLoopSimulation::finish() {
  if (finished_) throw std::logic_error("ClosedLoopSimulation::finish called twice");
  finished_ = true;
  ended_ = true;
  return loop_->finish();
}

SimulationResult simulateClosedLoop(const std::shared_ptr<const RobotModel>& robot, UncertaintyLevels levels,
                                    const gaits::Gait& gait, Controller& controller, const SimulationSettings& settings) {
  ClosedLoopSimulation loop(robot, levels, gait, controller, settings);
  while (loop.step()) {
  }
  return loop.finish();
}

}  // namespace biped

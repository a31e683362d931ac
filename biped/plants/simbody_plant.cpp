#include "biped/plants/simbody_plant.hpp"

#include <sstream>

namespace biped {

SimbodyPlant::Tree::Tree(const std::shared_ptr<const RobotModel>& robot, Stance stance, UncertaintyLevels levels,
                         double accuracy)
    : model(robot, stance, levels), integrator(model.system()) {
  integrator.setAccuracy(accuracy);
}

SimbodyPlant::SimbodyPlant(const std::shared_ptr<const RobotModel>& robot, UncertaintyLevels levels, double accuracy)
    : right_(robot, Stance::Right, levels, accuracy), left_(robot, Stance::Left, levels, accuracy), current_(&right_) {}

void SimbodyPlant::readState() {
  const SimTK::State& s = current_->integrator.getState();
  q_ = current_->model.q(s);
  qdot_ = current_->model.qdot(s);
}

void SimbodyPlant::setState(Stance stance, const VectorN& q, const VectorN& qdot, double t) {
  current_ = stance == Stance::Right ? &right_ : &left_;
  current_->integrator.initialize(current_->model.makeState(q, qdot, t));
  readState();
}

// Internal steps per stepTo call before it returns to check the clock: far above a sample's
// usual few steps, so runs that meet no deadline integrate exactly as without the limit.
constexpr int kStepsBetweenClockChecks = 2000;

void SimbodyPlant::setWallDeadline(std::chrono::steady_clock::time_point deadline) {
  deadline_ = deadline;
  for (Tree* tree : {&right_, &left_})
    tree->integrator.setInternalStepLimit(deadline == std::chrono::steady_clock::time_point::max() ? 0 : kStepsBetweenClockChecks);
}

void SimbodyPlant::advance(const VectorN& tau, double t_next) {
  SimTK::RungeKuttaMersonIntegrator& integrator = current_->integrator;
  current_->model.setTorque(integrator.updAdvancedState(), tau);
  integrator.reinitialize(SimTK::Stage::Dynamics, false);
  // advanceLimit = t_next: the integrator must not step past the sample and interpolate back,
  // or the next torque would be applied to a state beyond t_next.
  while (integrator.getTime() < t_next) {
    SimTK::Integrator::SuccessfulStepStatus status;
    try {
      status = integrator.stepTo(t_next, t_next);
    } catch (const std::exception&) {
      // Simbody reports only that a step failed; the plant force kept the reason.
      const std::string why = current_->model.lastPlantError();
      if (!why.empty()) throw UnphysicalModelError(why);
      throw;
    }
    // The step limit below only pauses stepTo (the next call continues where it stopped): a
    // sample taking that many internal steps has its clock checked.
    if (status == SimTK::Integrator::ReachedStepLimit && std::chrono::steady_clock::now() > deadline_) {
      std::ostringstream os;
      os.precision(6);
      os << "the wall-time limit passed while the integrator was at t = " << integrator.getTime()
         << " s (step size " << integrator.getPreviousStepSizeTaken() << " s)";
      throw WallTimeExceeded(os.str());
    }
    if (status == SimTK::Integrator::EndOfSimulation || status == SimTK::Integrator::InvalidSuccessfulStepStatus) {
      std::ostringstream os;
      os.precision(6);
      os << "the integrator stopped at t = " << integrator.getTime() << " s";
      throw PlantStopped(os.str());
    }
  }
  readState();
}

}  // namespace biped

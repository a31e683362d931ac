#include "biped/plants/simbody_plant.hpp"

#include <sstream>

namespace biped {

SimbodyPlant::Tree::Tree(const RobotDescription& robot, Stance stance, UncertaintyLevels levels, double accuracy)
    : model(robot, stance, levels), integrator(model.system()) {
  integrator.setAccuracy(accuracy);
}

SimbodyPlant::SimbodyPlant(const RobotDescription& robot, UncertaintyLevels levels, double accuracy)
    : right_(robot, Stance::Right, levels, accuracy), left_(robot, Stance::Left, levels, accuracy), current_(&right_) {}

void SimbodyPlant::readState() {
  const SimTK::State& s = current_->integrator.getState();
  q_ = SimbodyBiped::q(s);
  qdot_ = SimbodyBiped::qdot(s);
}

void SimbodyPlant::setState(Stance stance, const VectorN& q, const VectorN& qdot, double t) {
  current_ = stance == Stance::Right ? &right_ : &left_;
  current_->integrator.initialize(current_->model.makeState(q, qdot, t));
  readState();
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

// The Simbody backend of the actual plant: one SimbodyBiped tree per stance (ActualPlantForce
// realizes the time-varying masses, friction and disturbance), each with an RK-Merson integrator
// at a relative accuracy, never allowed to step past the end of a sample.
#pragma once

#include "biped/plants/plant_backend.hpp"
#include "biped/plants/simbody_biped.hpp"

namespace biped {

class SimbodyPlant final : public PlantBackend {
 public:
  SimbodyPlant(const std::shared_ptr<const RobotModel>& robot, UncertaintyLevels levels, double accuracy);

  void setState(Stance stance, const VectorN& q, const VectorN& qdot, double t) override;
  double time() const override { return current_->integrator.getTime(); }
  const VectorN& q() const override { return q_; }
  const VectorN& qdot() const override { return qdot_; }
  const BipedDynamics& dynamics() const override { return current_->model.dynamics(); }
  void advance(const VectorN& tau, double t_next) override;
  void setWallDeadline(std::chrono::steady_clock::time_point deadline) override;

 private:
  struct Tree {
    Tree(const std::shared_ptr<const RobotModel>& robot, Stance stance, UncertaintyLevels levels, double accuracy);
    SimbodyBiped model;
    SimTK::RungeKuttaMersonIntegrator integrator;
  };
  void readState();

  Tree right_, left_;
  Tree* current_;
  VectorN q_, qdot_;
  std::chrono::steady_clock::time_point deadline_ = std::chrono::steady_clock::time_point::max();
};

}  // namespace biped

// The closed-form backend of the actual plant: classic fourth-order Runge-Kutta, a fixed number
// of equal substeps per advance, of Mbar(q, t) qdd = tau - Cbar - Gbar - Fbar - tau_d(t) with the
// barred terms from BipedDynamics (the same closed form, mass policy and errors as the Simbody
// plant's ActualPlantForce). No Simbody and no heap allocation per advance; about ten times
// cheaper than the Simbody backend (docs/performance.md, with its accuracy against Simbody).
#pragma once

#include "biped/plants/plant_backend.hpp"

#include <array>
#include <optional>

namespace biped {

class ClosedFormRk4Plant final : public PlantBackend {
 public:
  // substeps >= 1: RK4 steps per advance (throws std::invalid_argument otherwise).
  ClosedFormRk4Plant(const std::shared_ptr<const RobotModel>& robot, UncertaintyLevels levels, int substeps);

  void setState(Stance stance, const VectorN& q, const VectorN& qdot, double t) override;
  double time() const override { return t_; }
  const VectorN& q() const override { return q_; }
  const VectorN& qdot() const override { return qdot_; }
  const BipedDynamics& dynamics() const override { return *current_; }
  void advance(const VectorN& tau, double t_next) override;
  // Kept as the first RK4 stage of the next advance with the same tau.
  void startAcceleration(const VectorN& tau, KnownAtState known, VectorN& qdd) override;
  int substeps() const { return substeps_; }

 private:
  // The time-dependent terms at t_: an advance's end instant is the next one's start.
  const ActualInstant& startInstant();

  // One model per stance, the second made when the first stance exchange needs it: making one
  // parses the robot's time-varying expressions again (muParser is not shared between them), a
  // few percent of a short run, and a run in single support never needs the other.
  BipedDynamics& stanceDynamics(Stance stance);
  std::shared_ptr<const RobotModel> robot_;
  UncertaintyLevels levels_;
  std::optional<BipedDynamics> right_, left_;
  const BipedDynamics* current_;
  int substeps_;
  double t_ = 0.0;
  VectorN q_, qdot_;
  // The instants at a substep's start and end trade roles in two buffers (no instant is copied);
  // instants_[start_] is the one at t_.
  std::array<ActualInstant, 2> instants_;
  int start_ = 0;
  ActualInstant mid_instant_;
  bool start_instant_valid_ = false;  // instants_[start_] is current_'s at t_ (not after setState)
  VectorN start_tau_, start_qdd_;
  bool start_qdd_valid_ = false;  // start_qdd_ is the acceleration at the current state with start_tau_
};

}  // namespace biped

#include "biped/plants/closed_form_plant.hpp"

#include <string>

namespace biped {

ClosedFormRk4Plant::ClosedFormRk4Plant(const std::shared_ptr<const RobotModel>& robot, UncertaintyLevels levels,
                                       int substeps)
    : robot_(robot), levels_(levels), current_(nullptr), substeps_(substeps) {
  if (substeps < 1)
    throw std::invalid_argument("closed-form plant: substeps = " + std::to_string(substeps) + " is not valid; valid: >= 1");
  current_ = &stanceDynamics(Stance::Right);
}

BipedDynamics& ClosedFormRk4Plant::stanceDynamics(Stance stance) {
  std::optional<BipedDynamics>& model = stance == Stance::Right ? right_ : left_;
  if (!model) model.emplace(robot_, stance, levels_);
  return *model;
}

void ClosedFormRk4Plant::setState(Stance stance, const VectorN& q, const VectorN& qdot, double t) {
  current_ = &stanceDynamics(stance);
  q_ = q;
  qdot_ = qdot;
  t_ = t;
  start_instant_valid_ = false;
  start_qdd_valid_ = false;
}

const ActualInstant& ClosedFormRk4Plant::startInstant() {
  // The time check also covers an advance that threw halfway.
  if (!start_instant_valid_ || instants_[start_].t != t_) {
    current_->actualInstant(t_, instants_[start_]);
    start_instant_valid_ = true;
  }
  return instants_[start_];
}

void ClosedFormRk4Plant::startAcceleration(const VectorN& tau, KnownAtState known, VectorN& qdd) {
  current_->actualAcceleration(startInstant(), q_, qdot_, tau, start_qdd_, known);
  start_tau_ = tau;
  start_qdd_valid_ = true;
  qdd = start_qdd_;
}

void ClosedFormRk4Plant::advance(const VectorN& tau, double t_next) {
  const BipedDynamics& dyn = *current_;
  const double t_start = t_;
  const double dt = (t_next - t_start) / substeps_;
  // The time-dependent terms (mass expressions, disturbance) once per distinct stage time: the
  // two midpoint stages share one, and a substep's end is the next one's start.
  startInstant();
  int begin = start_, end = 1 - start_;
  const bool first_stage_known = start_qdd_valid_ && tau == start_tau_;
  start_qdd_valid_ = false;
  VectorN a1, a2, a3, a4, q_stage, v2, v3, v4;
  for (int i = 0; i < substeps_; ++i) {
    const double t0 = t_start + i * dt;
    dyn.actualInstant(t0 + 0.5 * dt, mid_instant_);
    dyn.actualInstant(i + 1 == substeps_ ? t_next : t0 + dt, instants_[end]);
    if (i == 0 && first_stage_known)
      a1 = start_qdd_;
    else
      dyn.actualAcceleration(instants_[begin], q_, qdot_, tau, a1);
    q_stage = q_ + 0.5 * dt * qdot_;
    v2 = qdot_ + 0.5 * dt * a1;
    dyn.actualAcceleration(mid_instant_, q_stage, v2, tau, a2);
    q_stage = q_ + 0.5 * dt * v2;
    v3 = qdot_ + 0.5 * dt * a2;
    dyn.actualAcceleration(mid_instant_, q_stage, v3, tau, a3);
    q_stage = q_ + dt * v3;
    v4 = qdot_ + dt * a3;
    dyn.actualAcceleration(instants_[end], q_stage, v4, tau, a4);
    q_ += (dt / 6.0) * (qdot_ + 2.0 * (v2 + v3) + v4);
    qdot_ += (dt / 6.0) * (a1 + 2.0 * (a2 + a3) + a4);
    std::swap(begin, end);  // this end is the next substep's start
  }
  t_ = t_next;
  start_ = begin;  // the last end instant is the next advance's start
}

}  // namespace biped

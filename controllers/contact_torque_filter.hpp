// A torque filter that keeps any control law's command inside what the floor and the actuators
// can take, by the nominal model (an extension of the paper; docs/controllers.md, "The contact
// torque filter").
//
// A high-gain law corrects a tracking error as fast as its gains say, whatever that asks of the
// ground: after an impact, or under a large model error, its command would make the stance
// contact slip or lift, and clamping each joint's torque to its limit turns the commanded
// acceleration in another direction (the saturated loop can diverge). The filter replaces the
// law's torque u_d of the actuated joints with the nearest torque u, in the nominal model's
// acceleration metric, whose predicted ground force stays inside a friction cone and above a
// normal-force floor, within the torque limits: at every sample the quadratic program
//
//   minimise   (u - u_d)^T W (u - u_d),   W = B^T M^-1 B   (so the acceleration change
//                                                            qdd(u) - qdd(u_d) is least in the
//                                                            kinetic-energy metric, Gauss's principle)
//   subject to F_y(u) >= floor,  |F_x(u)| <= ratio F_y(u),  |u_j| <= torque_limit_j,
//
// where F(u) = f + J M^-1 (B u + tau_0 e_0 - C - G - F) is the nominal model's ground force at
// the sampled state (M, C, G, F: ControlInput::nominal; f, J: NominalModel::contactForceMap). It
// knows only the nominal model, like every law (Assumption 1), so the ratio and floor are design
// margins against the floor's true mu and the model error. Where no torque within the limits
// satisfies the contact constraints, the nearest torque within the limits alone is applied and
// the sample is counted as relaxed. A command that already satisfies everything is applied as it
// is (the program's unconstrained optimum).
#pragma once

#include "controllers/controller.hpp"
#include "controllers/dense_qp.hpp"

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace biped {

struct ContactTorqueFilterSettings {
  double friction_ratio = 0.45;         // |F_x| <= this F_y (against the floor's mu)
  double normal_force_fraction = 0.2;   // F_y >= this times the nominal weight
};

// What the filter did at one sample.
struct ContactTorqueFilterReport {
  int active_constraints = 0;  // at the program's solution (0: the command passed unchanged)
  bool relaxed = false;        // the contact constraints could not be met within the limits
  double change_Nm = 0.0;      // |u - u_d|, Euclidean over the actuated joints
};

class ContactTorqueFilter {
 public:
  // Throws std::invalid_argument for a ratio <= 0 or a negative floor.
  explicit ContactTorqueFilter(ContactTorqueFilterSettings settings);

  // Replaces tau[1..n-1] with the filtered torque; tau[0] (the stance toe's moment: 0 when passive)
  // is kept and enters the prediction. `in.nominal` must hold the nominal terms at (in.q, in.qdot)
  // of `model`'s stance. No allocation.
  ContactTorqueFilterReport apply(const NominalModel& model, const ControlInput& in, VectorN& tau);

  const ContactTorqueFilterSettings& settings() const { return settings_; }

 private:
  ContactTorqueFilterSettings settings_;
  DenseQp qp_;
  Eigen::LLT<MatrixN> m_factor_;
  MatrixN m_inverse_, weight_;
  VectorN gradient_, acceleration_, change_;
  ContactForceMap map_;
  Eigen::Matrix<double, 2, Eigen::Dynamic, Eigen::ColMajor, 2, kMaxDof> force_per_torque_;
  QpMatrix constraints_;
  QpVector bounds_;
};

// Any law with the filter after it: what the law computes, its torque filtered. Reports the
// law's outputs and diagnostics, then three of its own: filter_active (constraints active at the
// sample), filter_relaxed (1: only the torque limits could be held) and filter_change_Nm.
class ContactTorqueFilteredController final : public Controller {
 public:
  ContactTorqueFilteredController(std::unique_ptr<Controller> law, ContactTorqueFilterSettings settings);

  void reset(const NominalModel& model, bool first_run) override;
  void computeControl(const ControlInput& in, ControlOutput& out) override;
  ControlOutputs outputs() const override { return law_->outputs(); }
  const std::vector<std::string>& diagnosticNames() const override { return names_; }
  void diagnostics(std::vector<double>& values) const override;

  const Controller& law() const { return *law_; }

 private:
  std::unique_ptr<Controller> law_;
  ContactTorqueFilter filter_;
  std::optional<NominalModel> model_;
  ContactTorqueFilterReport last_;
  std::vector<std::string> names_;
};

}  // namespace biped

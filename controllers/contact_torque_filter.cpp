#include "controllers/contact_torque_filter.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace biped {

ContactTorqueFilter::ContactTorqueFilter(ContactTorqueFilterSettings settings) : settings_(settings) {
  if (!(settings_.friction_ratio > 0.0) || !std::isfinite(settings_.friction_ratio))
    throw std::invalid_argument("contact torque filter: friction ratio " + std::to_string(settings_.friction_ratio) +
                                " is not valid; valid: a positive number");
  if (!(settings_.normal_force_fraction >= 0.0) || !std::isfinite(settings_.normal_force_fraction))
    throw std::invalid_argument("contact torque filter: normal force fraction " +
                                std::to_string(settings_.normal_force_fraction) + " is not valid; valid: >= 0");
}

ContactTorqueFilterReport ContactTorqueFilter::apply(const NominalModel& model, const ControlInput& in, VectorN& tau) {
  const int n = model.dof();
  const int na = n - 1;
  const DynamicsTerms& terms = in.nominal;
  const double mu = settings_.friction_ratio;
  const double floor_N = settings_.normal_force_fraction * model.chain().mass_nominal_kg.sum() * model.robot().gravity_mps2;
  const auto admissible = [&](const Eigen::Vector2d& f) { return f[1] >= floor_N && std::abs(f[0]) <= mu * f[1]; };
  // Most commands need nothing: the predicted force at the command itself first (one solve with
  // M), the program only when it or a torque limit is out of bounds.
  m_factor_.compute(terms.M);
  acceleration_ = tau - terms.C - terms.G - terms.F;
  m_factor_.solveInPlace(acceleration_);
  model.contactForceMap(in.q, in.qdot, map_);
  bool within_limits = true;
  for (int j = 1; j < n; ++j) within_limits = within_limits && std::abs(tau[j]) <= model.torqueLimit(j);
  if (within_limits && admissible(map_.f + map_.J * acceleration_)) return {};
  m_inverse_ = m_factor_.solve(MatrixN::Identity(n, n));
  // The force map of the actuated torques, and the program in the change d = u - u_d (minimise
  // d^T W d): the constraints written at the command's own force.
  const Eigen::Vector2d force_at_command = map_.f + map_.J * acceleration_;
  force_per_torque_.noalias() = map_.J * m_inverse_.rightCols(na);
  weight_ = m_inverse_.bottomRightCorner(na, na);
  const VectorN command = tau.tail(na);
  gradient_.setZero(na);

  int limited = 0;
  for (int j = 0; j < na; ++j) limited += std::isfinite(model.torqueLimit(j + 1)) ? 1 : 0;
  const auto solve = [&](bool with_contact) {
    const int m = (with_contact ? 3 : 0) + 2 * limited;
    constraints_.setZero(na, m);
    bounds_.resize(m);
    int c = 0;
    if (with_contact) {
      // F_y >= floor; mu F_y - F_x >= 0; mu F_y + F_x >= 0 (as c^T u >= b).
      constraints_.col(0) = force_per_torque_.row(1).transpose();
      bounds_[0] = floor_N - force_at_command[1];
      constraints_.col(1) = (mu * force_per_torque_.row(1) - force_per_torque_.row(0)).transpose();
      bounds_[1] = force_at_command[0] - mu * force_at_command[1];
      constraints_.col(2) = (mu * force_per_torque_.row(1) + force_per_torque_.row(0)).transpose();
      bounds_[2] = -force_at_command[0] - mu * force_at_command[1];
      c = 3;
    }
    for (int j = 0; j < na; ++j) {
      const double limit = model.torqueLimit(j + 1);
      if (!std::isfinite(limit)) continue;
      constraints_(j, c) = 1.0;  // u_d + d >= -limit
      bounds_[c++] = -limit - command[j];
      constraints_(j, c) = -1.0;
      bounds_[c++] = -limit + command[j];
    }
    return qp_.solve(weight_, gradient_, constraints_, bounds_, change_);
  };
  ContactTorqueFilterReport report;
  DenseQpResult result = solve(true);
  if (result.status != DenseQpResult::Status::Optimal) {
    report.relaxed = true;
    result = solve(false);  // a box in a positive definite metric: always feasible
  }
  report.active_constraints = result.active;
  report.change_Nm = change_.norm();
  if (result.active > 0) tau.tail(na) += change_;
  return report;
}

ContactTorqueFilteredController::ContactTorqueFilteredController(std::unique_ptr<Controller> law,
                                                                 ContactTorqueFilterSettings settings)
    : law_(std::move(law)), filter_(settings) {
  if (!law_) throw std::invalid_argument("contact torque filter: no control law to filter");
  names_ = law_->diagnosticNames();
  for (const char* name : {"filter_active", "filter_relaxed", "filter_change_Nm"}) names_.emplace_back(name);
}

void ContactTorqueFilteredController::reset(const NominalModel& model, bool first_run) {
  law_->reset(model, first_run);
  model_.emplace(model);
}

void ContactTorqueFilteredController::computeControl(const ControlInput& in, ControlOutput& out) {
  law_->computeControl(in, out);
  last_ = filter_.apply(*model_, in, out.tau);
}

void ContactTorqueFilteredController::diagnostics(std::vector<double>& values) const {
  law_->diagnostics(values);
  values.push_back(last_.active_constraints);
  values.push_back(last_.relaxed ? 1.0 : 0.0);
  values.push_back(last_.change_Nm);
}

}  // namespace biped

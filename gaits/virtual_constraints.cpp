#include "gaits/virtual_constraints.hpp"

#include <stdexcept>
#include <string>

namespace biped::gaits {

VirtualConstraints::VirtualConstraints(RowN phase, double theta_plus_rad, double theta_minus_rad, BezierCurve outputs)
    : phase_(std::move(phase)), theta_plus_(theta_plus_rad), theta_minus_(theta_minus_rad), outputs_(std::move(outputs)) {
  if (phase_.size() < 2 || outputs_.outputs() != phase_.size() - 1)
    throw std::invalid_argument("virtual constraints: " + std::to_string(outputs_.outputs()) +
                                " Bezier outputs for a phase variable over " + std::to_string(phase_.size()) +
                                " coordinates; there must be one output per actuated joint (n - 1)");
  if (phase_[0] == 0.0)
    throw std::invalid_argument("virtual constraints: the phase variable does not depend on q0 (c_0 = 0), so the "
                                "configuration is not a function of it; use an absolute angle such as the stance "
                                "link's");
  if (!(theta_minus_ != theta_plus_))
    throw std::invalid_argument("virtual constraints: theta+ = theta- = " + std::to_string(theta_plus_) +
                                " rad; the phase must move over a step");
}

VirtualConstraints::SurfacePoint VirtualConstraints::surface(double theta) const {
  const int n = dof();
  const double span = theta_minus_ - theta_plus_;
  const BezierValue b = outputs_.evaluate(normalizedPhase(theta));
  const Eigen::Map<const RowN> c_a(phase_.data() + 1, n - 1);
  SurfacePoint p;
  p.q.resize(n);
  p.lambda.resize(n);
  p.dlambda.resize(n);
  p.q.tail(n - 1) = b.b;
  p.lambda.tail(n - 1) = b.db / span;
  p.dlambda.tail(n - 1) = b.ddb / (span * span);
  // c q = theta on the surface: q_0 = (theta - c_a q_a) / c_0, and its derivatives in theta.
  p.q[0] = (theta - c_a.dot(p.q.tail(n - 1))) / phase_[0];
  p.lambda[0] = (1.0 - c_a.dot(p.lambda.tail(n - 1))) / phase_[0];
  p.dlambda[0] = -c_a.dot(p.dlambda.tail(n - 1)) / phase_[0];
  return p;
}

}  // namespace biped::gaits

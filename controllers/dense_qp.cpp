#include "controllers/dense_qp.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace biped {

void DenseQp::directions(const QpMatrix& C, int p, VectorN& z, VectorN& r) {
  const int n = static_cast<int>(C.rows());
  z.noalias() = g_inverse_ * C.col(p);
  r.resize(q_);
  if (q_ == 0) return;
  n_.resize(n, q_);
  for (int j = 0; j < q_; ++j) n_.col(j) = C.col(active_[j]);
  g_inverse_n_.noalias() = g_inverse_ * n_;
  s_.noalias() = n_.transpose() * g_inverse_n_;
  s_factor_.compute(s_);
  // r = (N^T G^-1 N)^-1 N^T G^-1 n+ and z = G^-1 n+ - G^-1 N r: the step that keeps the active
  // constraints at equality while the new one moves towards its bound.
  r.noalias() = g_inverse_n_.transpose() * C.col(p);
  r = s_factor_.solve(r);
  z.noalias() -= g_inverse_n_ * r;
}

DenseQpResult DenseQp::solve(const MatrixN& G, const VectorN& a, const QpMatrix& C, const QpVector& b, VectorN& x) {
  const int n = static_cast<int>(G.rows());
  const int m = static_cast<int>(C.cols());
  if (G.cols() != n || a.size() != n || (m > 0 && C.rows() != n) || b.size() != m)
    throw std::invalid_argument("dense QP: sizes disagree (G " + std::to_string(G.rows()) + "x" +
                                std::to_string(G.cols()) + ", a " + std::to_string(a.size()) + ", C " +
                                std::to_string(C.rows()) + "x" + std::to_string(m) + ", b " +
                                std::to_string(b.size()) + ")");
  llt_.compute(G);
  if (llt_.info() != Eigen::Success) throw std::invalid_argument("dense QP: G is not positive definite");
  g_inverse_ = llt_.solve(MatrixN::Identity(n, n));
  x.noalias() = -g_inverse_ * a;
  q_ = 0;
  multipliers_.setZero(m);
  u_.resize(1);
  DenseQpResult result;
  const int max_iterations = 10 * (m + n) + 10;
  VectorN z(n), r;
  const auto finish = [&](DenseQpResult::Status status) {
    result.status = status;
    result.active = q_;
    for (int j = 0; j < q_; ++j) multipliers_[active_[j]] = u_[j];
    return result;
  };
  const auto isActive = [&](int i) {
    for (int j = 0; j < q_; ++j)
      if (active_[j] == i) return true;
    return false;
  };
  const auto drop = [&](int k) {
    for (int j = k; j + 1 <= q_; ++j) {
      if (j + 1 < q_) active_[j] = active_[j + 1];
      u_[j] = u_[j + 1];  // the last moved is the multiplier of the constraint being added
    }
    --q_;
    u_.conservativeResize(q_ + 1);
  };
  for (;;) {
    // Step 1: the most violated constraint, each measured in the units of x (divided by |c_i|).
    int p = -1;
    double worst = 0.0;
    for (int i = 0; i < m; ++i) {
      if (isActive(i)) continue;
      const double norm = C.col(i).norm();
      if (norm == 0.0) {
        if (b[i] > 0.0) return finish(DenseQpResult::Status::Infeasible);  // 0 >= b_i > 0
        continue;
      }
      const double slack = C.col(i).dot(x) - b[i];
      const double tolerance = 1e-10 * std::max({1.0, std::abs(b[i]), norm * x.norm()});
      if (slack < -tolerance && slack / norm < worst) {
        worst = slack / norm;
        p = i;
      }
    }
    if (p < 0) {
      // The active constraints too, at equality to rounding: a program that is infeasible only by
      // a near dependence of its constraints can drive the iterates far out, where they are not.
      for (int j = 0; j < q_; ++j) {
        const int i = active_[j];
        const double tolerance = 1e-8 * std::max({1.0, std::abs(b[i]), C.col(i).norm() * x.norm()});
        if (C.col(i).dot(x) - b[i] < -tolerance) return finish(DenseQpResult::Status::Infeasible);
      }
      return finish(DenseQpResult::Status::Optimal);
    }
    u_.conservativeResize(q_ + 1);
    u_[q_] = 0.0;
    const double reference = C.col(p).dot(g_inverse_ * C.col(p));  // n+^T G^-1 n+: the curvature's scale
    // Step 2: move towards constraint p's bound, dropping active constraints whose multipliers
    // would turn negative, until p can be added.
    for (;;) {
      if (++result.iterations > max_iterations) return finish(DenseQpResult::Status::IterationLimit);
      directions(C, p, z, r);
      double t_partial = std::numeric_limits<double>::infinity();
      int k = -1;
      for (int j = 0; j < q_; ++j)
        if (r[j] > 0.0 && u_[j] / r[j] < t_partial) {
          t_partial = u_[j] / r[j];
          k = j;
        }
      const double curvature = z.dot(C.col(p));  // n+^T H n+ >= 0
      double t_full = std::numeric_limits<double>::infinity();
      if (curvature > 1e-10 * reference) t_full = -(C.col(p).dot(x) - b[p]) / curvature;
      if (k < 0 && !std::isfinite(t_full)) return finish(DenseQpResult::Status::Infeasible);
      if (!std::isfinite(t_full)) {
        // n+ lies in the span of the active normals: a step in the dual space only.
        u_.head(q_) -= t_partial * r;
        u_[q_] += t_partial;
        drop(k);
        continue;
      }
      const double t = std::min(t_partial, t_full);
      x += t * z;
      u_.head(q_) -= t * r;
      u_[q_] += t;
      if (t_full <= t_partial) {
        active_[q_] = p;
        ++q_;
        break;
      }
      drop(k);
    }
  }
}

}  // namespace biped

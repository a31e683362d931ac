// A small dense strictly convex quadratic program, solved exactly by the dual active-set method
// of Goldfarb and Idnani ("A numerically stable dual method for solving strictly convex quadratic
// programs", Math. Programming 27, 1983):
//
//   minimise   1/2 x^T G x + a^T x      (G symmetric positive definite, n x n)
//   subject to c_i^T x >= b_i           (i = 0..m-1, the columns of C)
//
// The dual method starts from the unconstrained minimum and adds the most violated constraint
// at a time, dropping others as their multipliers would turn negative, so it needs no feasible
// start and ends at the exact optimum after finitely many steps (or proves that no point
// satisfies the constraints). For the per-sample torque filter (contact_torque_filter.hpp): n is
// at most the robot's joint count, m a few dozen, and nothing is allocated (bounded capacities).
// Each step recomputes the active set's projections from a Cholesky factor of G (no updating of
// factors: at these sizes the plain form is as fast and easier to trust).
#pragma once

#include "biped/model/types.hpp"

#include <Eigen/Cholesky>

#include <array>

namespace biped {

inline constexpr int kMaxQpConstraints = 2 * kMaxDof + 8;

using QpMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxDof, kMaxQpConstraints>;
using QpVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxQpConstraints, 1>;

struct DenseQpResult {
  enum class Status {
    Optimal,
    Infeasible,      // no x satisfies the constraints (x: the last iterate, not feasible)
    IterationLimit,  // a numerical cycle (not seen; x: the last iterate)
  };
  Status status = Status::Optimal;
  int iterations = 0;  // constraints added or dropped
  int active = 0;      // constraints active at the solution
};

class DenseQp {
 public:
  // G: n x n, positive definite; a: n; C: n x m; b: m. `x` receives the solution (size n).
  // Throws std::invalid_argument for sizes that disagree or exceed the capacities, and when G is
  // not positive definite.
  DenseQpResult solve(const MatrixN& G, const VectorN& a, const QpMatrix& C, const QpVector& b, VectorN& x);

  // The multipliers of the constraints at the solution (size m, zero for the inactive ones).
  const QpVector& multipliers() const { return multipliers_; }

 private:
  // z = H n+ and r = N* n+ for the active set in active_[0..q) (Goldfarb and Idnani's eq. (3.3)):
  // z the primal step direction in the null space of the active constraints, r the change of
  // their multipliers.
  void directions(const QpMatrix& C, int p, VectorN& z, VectorN& r);

  Eigen::LLT<MatrixN> llt_;
  MatrixN g_inverse_;
  std::array<int, kMaxDof> active_{};  // constraint indices, at most n of them
  int q_ = 0;
  QpVector u_;  // multipliers of the active constraints (entries 0..q-1) and of the one being added (q)
  QpVector multipliers_;
  // Scratch of directions(): N (n x q), Ginv N, N^T Ginv N and its factor.
  MatrixN n_, g_inverse_n_, s_;
  Eigen::LDLT<MatrixN> s_factor_;
};

}  // namespace biped

// The Cholesky factorization M = L L^T of a small symmetric positive definite matrix and its
// solve, at a compile-time size N (fixed_size.hpp), with the results of Eigen's LLT to the bit.
//
// Why: the closed loop factors a 9x9 mass matrix five times a sample (four plant stages and the
// true uncertainty). Eigen's LLT runs its general code there (dynamic-size blocks, a matrix-vector
// product kernel per column, triangular solves in panels that do not unroll): about 3 900
// instructions a factorization and solve, a third of the loop, for about 400 multiply-adds of
// arithmetic (docs/performance.md). Any other order of the same arithmetic changes results at the
// last bit, and rounding-sensitive runs (high adaptation gains, diverging walks) then end
// elsewhere, so this kernel performs Eigen 3.4's operations in Eigen 3.4's order (its
// llt_inplace::unblocked for sizes below 32, triangular_solve_vector with panels of
// EIGEN_TUNE_TRIANGULAR_PANEL_WIDTH = 8 and the matrix-vector kernels it calls, for SSE2 packets
// of two doubles without FMA), as straight-line code. tests/biped/test_fixed_cholesky.cpp checks
// every result against Eigen's bit for bit, for every size up to kMaxDof.
#pragma once

#include "biped/model/fixed_size.hpp"

#include <Eigen/Core>

#include <array>
#include <cmath>

namespace biped {

template <int N>
class FixedCholesky {
 public:
  // False when M is not positive definite: as Eigen's LLT, when a pivot is <= 0 (a NaN pivot is
  // not caught there either). Reads the lower triangle of m (n x n, column-major).
  template <class Matrix>
  bool compute(const Matrix& m) {
    n_ = static_cast<int>(m.rows());
    const int n = size();
    const double* a = m.data();
    const Eigen::Index stride = m.outerStride();
#pragma GCC unroll 16
    for (int k = 0; k < n; ++k) {
      // x = A_kk - |L_k,0..k-1|^2, the squared norm summed in order.
      double x = a[k + k * stride];
      if (k > 0) {
        double squares = l(k, 0) * l(k, 0);
#pragma GCC unroll 16
        for (int j = 1; j < k; ++j) squares = squares + l(k, j) * l(k, j);
        x -= squares;
      }
      if (x <= 0.0) return false;
      x = std::sqrt(x);
      l(k, k) = x;
      // L_ik = (A_ik - sum_j L_ij L_kj) / L_kk, the sum from 0 in order (the matrix-vector kernel
      // per row, or a dot product for the last row: the same sum).
#pragma GCC unroll 16
      for (int i = k + 1; i < n; ++i) {
        double v = a[i + k * stride];
        if (k > 0) {
          double sum = 0.0;
#pragma GCC unroll 16
          for (int j = 0; j < k; ++j) sum = l(i, j) * l(k, j) + sum;
          v = -sum + v;
        }
        l(i, k) = v / x;
      }
    }
    return true;
  }

  // x = M^{-1} b: L y = b forward, then L^T x = y backward (x may be b).
  template <class In, class Out>
  void solve(const In& b, Out& x) const {
    const int n = size();
    std::array<double, kMax> y;
    for (int i = 0; i < n; ++i) y[i] = b[i];
    forward(y);
    backward(y);
    x.resize(n);
    for (int i = 0; i < n; ++i) x[i] = y[i];
  }

 private:
  static constexpr int kMax = kMaxOf<N>;
  static constexpr int kPanel = 8;  // EIGEN_TUNE_TRIANGULAR_PANEL_WIDTH

  // The loops' bound at compile time where the size is fixed, so that they unroll.
  int size() const { return N == Eigen::Dynamic ? n_ : N; }
  double& l(int i, int j) { return l_[i + j * kMax]; }
  double l(int i, int j) const { return l_[i + j * kMax]; }

  // Column-major L y = b in panels: inside a panel each solved y_i is subtracted from the rows
  // below it one at a time; the rows below the panel get the panel's sum (the matrix-vector kernel:
  // from 0, in order) at once.
  void forward(std::array<double, kMax>& y) const {
    const int n = size();
#pragma GCC unroll 2
    for (int pi = 0; pi < n; pi += kPanel) {
      const int width = n - pi < kPanel ? n - pi : kPanel;
#pragma GCC unroll 8
      for (int k = 0; k < width; ++k) {
        const int i = pi + k;
        if (y[i] != 0.0) {
          y[i] /= l(i, i);
#pragma GCC unroll 8
          for (int r = i + 1; r < pi + width; ++r) y[r] -= y[i] * l(r, i);
        }
      }
#pragma GCC unroll 16
      for (int r = pi + width; r < n; ++r) {
        double sum = 0.0;
#pragma GCC unroll 8
        for (int j = pi; j < pi + width; ++j) sum = l(r, j) * y[j] + sum;
        y[r] = -sum + y[r];
      }
    }
  }

  // sum_t U_i,s+t y_s+t over `count` entries as Eigen's vectorized sum adds them: two packets of
  // two lanes, the packets' lanes summed, then the odd entry. U = L^T: U_ij = L_ji.
  [[gnu::always_inline]] double packetSum(int i, int s, int count, const std::array<double, kMax>& y) const {
    const auto p = [&](int t) { return l(s + t, i) * y[s + t]; };
    if (count < 2) return p(0);
    const int pairs = count / 2 * 2, quads = count / 4 * 4;
    double r0a = p(0), r0b = p(1);
    if (pairs > 2) {
      double r1a = p(2), r1b = p(3);
#pragma GCC unroll 4
      for (int t = 4; t < quads; t += 4) {
        r0a = r0a + p(t), r0b = r0b + p(t + 1);
        r1a = r1a + p(t + 2), r1b = r1b + p(t + 3);
      }
      r0a = r0a + r1a, r0b = r0b + r1b;
      if (pairs > quads) r0a = r0a + p(quads), r0b = r0b + p(quads + 1);
    }
    double sum = r0a + r0b;
    if (pairs < count) sum = sum + p(pairs);
    return sum;
  }

  // Row-major L^T x = y from the last row, in panels: the rows of a panel first get the solved
  // part to their right (the row-major matrix-vector kernel: two lanes over pairs of columns,
  // then the odd column), then each row its panel's part (packetSum), then its division.
  void backward(std::array<double, kMax>& y) const {
    const int n = size();
#pragma GCC unroll 2
    for (int pi = n; pi > 0; pi -= kPanel) {
      const int width = pi < kPanel ? pi : kPanel;
      const int right = n - pi;
      if (right > 0) {
#pragma GCC unroll 8
        for (int i = pi - width; i < pi; ++i) {
          double lane0 = 0.0, lane1 = 0.0;
          int j = 0;
#pragma GCC unroll 8
          for (; j + 2 <= right; j += 2) {
            lane0 = l(pi + j, i) * y[pi + j] + lane0;
            lane1 = l(pi + j + 1, i) * y[pi + j + 1] + lane1;
          }
          double sum = lane0 + lane1;
          for (; j < right; ++j) sum += l(pi + j, i) * y[pi + j];
          y[i] += -sum;
        }
      }
#pragma GCC unroll 8
      for (int k = 0; k < width; ++k) {
        const int i = pi - k - 1;
        if (k > 0) y[i] -= packetSum(i, i + 1, k, y);
        if (y[i] != 0.0) y[i] /= l(i, i);
      }
    }
  }

  int n_ = 0;
  std::array<double, kMax * kMax> l_;  // L on and below the diagonal, column-major (column j at j * kMax)
};

}  // namespace biped

// Compile-time sizes for the hot kernels. Every robot's vectors are VectorN/MatrixN (runtime size,
// bounded capacity); the kernels that run per integration stage (closed-form dynamics, the
// factorizations, forward kinematics, the impact map) are templates on the size N and are
// instantiated with N fixed for the shipped robots' sizes (RABBIT 5, the nine-link 9), where Eigen
// unrolls them, and with N = Dynamic for any other robot. At a fixed size the results are, to the
// last bit, those of code written for that size alone (the nine-link robot's of 0c69ff8: the test
// baseline:nine_link_results_unchanged); the general path agrees with them to rounding.
#pragma once

#include "biped/model/types.hpp"

#include <type_traits>

namespace biped {

template <int N>
inline constexpr int kMaxOf = N == Eigen::Dynamic ? kMaxDof : N;
template <int N>
using VecT = Eigen::Matrix<double, N, 1, Eigen::ColMajor, kMaxOf<N>, 1>;
template <int N>
using MatT = Eigen::Matrix<double, N, N, Eigen::ColMajor, kMaxOf<N>, kMaxOf<N>>;
template <int N>
using RowT = Eigen::Matrix<double, 1, N, Eigen::RowMajor, 1, kMaxOf<N>>;

// f(std::integral_constant<int, N>{}) with N = n for the sizes compiled fixed, Dynamic otherwise.
template <class F>
decltype(auto) dispatchSize(int n, F&& f) {
  switch (n) {
    case 5: return f(std::integral_constant<int, 5>{});
    case 9: return f(std::integral_constant<int, 9>{});
    default: return f(std::integral_constant<int, Eigen::Dynamic>{});
  }
}

// Views of the runtime-sized storage as size-N objects (no copy).
template <int N>
[[gnu::always_inline]] inline Eigen::Map<const MatT<N>> fixedView(const MatrixN& m) {
  return Eigen::Map<const MatT<N>>(m.data(), m.rows(), m.cols());
}
template <int N>
[[gnu::always_inline]] inline Eigen::Map<const VecT<N>> fixedView(const VectorN& v) {
  return Eigen::Map<const VecT<N>>(v.data(), v.size());
}
template <int N>
[[gnu::always_inline]] inline Eigen::Map<MatT<N>> fixedView(MatrixN& m) {
  return Eigen::Map<MatT<N>>(m.data(), m.rows(), m.cols());
}
// Row i of an n x n matrix (stride n between its entries).
template <int N>
[[gnu::always_inline]] inline Eigen::Map<const RowT<N>, 0, Eigen::InnerStride<>> fixedRow(const MatrixN& m, int i) {
  return Eigen::Map<const RowT<N>, 0, Eigen::InnerStride<>>(m.data() + i, 1, m.cols(), Eigen::InnerStride<>(m.rows()));
}

}  // namespace biped

// Products with the angle map A (phi = A q + b) at compile-time size N (fixed_size.hpp), by the
// tree's structure: sums along the tree, no multiplications. The runtime-sized functions of
// chain_geometry.hpp and the kernels of the closed-form dynamics share them.
#pragma once

#include "biped/model/chain_geometry.hpp"
#include "biped/model/fixed_size.hpp"

namespace biped::angle_map {

// The size as a compile-time constant where there is one, so that the loops unroll.
template <int N>
int size(const ChainModel& chain) {
  return N == Eigen::Dynamic ? chain.n : N;
}

// A x: y_i = y_parent(i) + sign_i x_i. (A plain chain, parent(i) = i - 1, is the common case:
// its loops have no indirection and unroll at a fixed size.)
template <int N, class X>
VecT<N> times(const ChainModel& chain, const X& x) {
  const int n = size<N>(chain);
  VecT<N> y = fixedView<N>(chain.angle_sign).cwiseProduct(x);
  if (chain.is_chain) {
    for (int i = 1; i < n; ++i) y[i] = y[i - 1] + y[i];
  } else {
    for (int i = 1; i < n; ++i) y[i] = y[chain.parent[i]] + y[i];
  }
  return y;
}

// A^T v: (A^T v)_j = sign_j (sum of v over link j and its descendants), leaves first.
template <int N, class V>
VecT<N> transposeTimes(const ChainModel& chain, const V& v) {
  const int n = size<N>(chain);
  VecT<N> acc = v;
  if (chain.is_chain) {
    for (int i = n - 1; i > 0; --i) acc[i - 1] = acc[i - 1] + acc[i];
  } else {
    for (int i = n - 1; i > 0; --i) acc[chain.parent[i]] = acc[chain.parent[i]] + acc[i];
  }
  return acc.cwiseProduct(fixedView<N>(chain.angle_sign));
}

// A^T X A: (A^T X A)(j, k) = s_j s_k sum over i in sub(j), l in sub(k) of X(i, l): subtree sums
// along the rows (columns of X), then down the columns; then the signs.
template <int N, class X>
void congruence(const ChainModel& chain, const X& x, MatrixN& out) {
  const int n = size<N>(chain);
  MatT<N> rows = x;
  if (chain.is_chain) {
    for (int k = n - 1; k > 0; --k) rows.col(k - 1) += rows.col(k);
    for (int j = n - 1; j > 0; --j) rows.row(j - 1) += rows.row(j);
  } else {
    for (int k = n - 1; k > 0; --k) rows.col(chain.parent[k]) += rows.col(k);
    for (int j = n - 1; j > 0; --j) rows.row(chain.parent[j]) += rows.row(j);
  }
  out = rows.cwiseProduct(fixedView<N>(chain.sign_outer));
}

}  // namespace biped::angle_map

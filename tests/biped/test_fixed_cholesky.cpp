// FixedCholesky (biped/model/fixed_cholesky.hpp) is the closed loop's factorization and solve of
// the mass matrix: it must give Eigen's LLT results to the bit (the baseline's results depend on
// it), at the compiled fixed sizes and on the runtime-sized path, for every size up to kMaxDof,
// and refuse exactly the matrices Eigen refuses.
#include "biped/model/fixed_cholesky.hpp"

#include <catch2/catch.hpp>

#include <Eigen/Cholesky>

#include <cstring>
#include <random>

using namespace biped;

namespace {

// A random symmetric positive definite matrix of size n with entries over several magnitudes,
// like a mass matrix's, and sometimes a nearly singular one.
MatrixN randomPositiveDefinite(std::mt19937& rng, int n) {
  std::uniform_real_distribution<double> u(-1.0, 1.0), scale(-3.0, 1.0);
  MatrixN a(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) a(i, j) = u(rng) * std::pow(10.0, scale(rng));
  MatrixN m = a * a.transpose();
  m.diagonal().array() += std::pow(10.0, scale(rng) - 2.0);
  return m;
}

VectorN randomVector(std::mt19937& rng, int n) {
  std::uniform_real_distribution<double> u(-100.0, 100.0);
  std::bernoulli_distribution zero(0.1);  // exact zeros take Eigen's skip of the division
  VectorN b(n);
  for (int i = 0; i < n; ++i) b[i] = zero(rng) ? 0.0 : u(rng);
  return b;
}

bool sameBits(const VectorN& a, const VectorN& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), sizeof(double) * a.size()) == 0;
}

// Every case at compile-time size N (Dynamic: the runtime-sized path) and size n.
template <int N>
void checkAgainstEigen(std::mt19937& rng, int n, int cases) {
  for (int c = 0; c < cases; ++c) {
    MatrixN m = randomPositiveDefinite(rng, n);
    if (c % 10 == 9) m(n - 1, n - 1) = -m(n - 1, n - 1);  // not positive definite
    const VectorN b = randomVector(rng, n);
    const Eigen::LLT<MatT<N>> llt(fixedView<N>(m));
    FixedCholesky<N> cholesky;
    const bool factored = cholesky.compute(fixedView<N>(m));
    REQUIRE(factored == (llt.info() == Eigen::Success));
    if (!factored) continue;
    VectorN expected, x;
    expected = llt.solve(fixedView<N>(b));
    cholesky.solve(fixedView<N>(b), x);
    INFO("size " << n << ", case " << c << ": " << x.transpose() << " against Eigen's " << expected.transpose());
    REQUIRE(sameBits(x, expected));
  }
}

}  // namespace

TEST_CASE("FixedCholesky solves to the bit as Eigen's LLT at the compiled sizes") {
  std::mt19937 rng(11);
  checkAgainstEigen<5>(rng, 5, 3000);
  checkAgainstEigen<9>(rng, 9, 3000);
}

TEST_CASE("FixedCholesky solves to the bit as Eigen's LLT at every runtime size") {
  std::mt19937 rng(12);
  for (int n = 1; n <= kMaxDof; ++n) checkAgainstEigen<Eigen::Dynamic>(rng, n, 300);
}

TEST_CASE("FixedCholesky refuses what is not positive definite") {
  MatrixN m = MatrixN::Identity(3, 3);
  FixedCholesky<Eigen::Dynamic> cholesky;
  CHECK(cholesky.compute(m));
  m(1, 1) = 0.0;
  CHECK_FALSE(cholesky.compute(m));
  m(1, 1) = -1.0;
  CHECK_FALSE(cholesky.compute(m));
}

// The self-recurrent wavelet neural network (SRWNN) of Section 2.2 of the paper, eqs. (2)-(4):
// the uncertainty observer of one actuated joint in the IABC law.
//
// Structure (Section 4): N_i = 2 inputs (the joint's position and velocity), N_w = 1 product
// node, N_i * N_w = 2 mother-wavelet nodes with self-feedback, one output. Per sample N:
//   u_jk(N) = x_k(N) + phi_jk(N-1) theta_jk                       (eq. 3, the memory)
//   z_jk(N) = (u_jk(N) - m_jk) / d_jk,   phi(z) = -z exp(-z^2/2)
//   Phi_j(N) = prod_k phi(z_jk(N))
//   y(N) = sum_j w_j Phi_j(N) + sum_k a_k x_k(N)                    (eq. 2)
// with the weights ordered as eq. (4): [a_1 a_2 m_11 m_12 d_11 d_12 theta_11 theta_12 w_1].
//
// The gradient dy/dW (Theta_w of eq. 18, needed by the adaptation law 23) follows
// docs/controllers.md, "The SRWNN, eqs. (2)-(4)". P_jk = prod_{l != k} phi(z_jl) is formed as a
// product, never as Phi_j / phi(z_jk), so a wavelet node at exactly zero is harmless. Two forms:
//   Truncated (default): the memory phi_jk(N-1) is a constant of sample N (the table there);
//   Recursive: the exact sensitivity of y(N) to m, d and theta through the whole history
//     (real-time recurrent learning), s(N) = dphi_jk(N)/dp carried from sample to sample.
//     For theta it is s_jk(N) = phi'(z)(phi_jk(N-1) + theta s_jk(N-1)) / d; the same reasoning
//     gives the terms for m and d, which the truncated form also drops.
// Both are exact derivatives of what they claim (tests/controllers/test_srwnn.cpp).
//
// Everything is fixed-size: a sample costs no allocation.
#pragma once

#include "biped/support/enum_names.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <string>

namespace biped {

enum class SrwnnDerivative { Truncated, Recursive };
inline constexpr std::array<EnumName<SrwnnDerivative>, 2> kSrwnnDerivativeNames{
    {{SrwnnDerivative::Truncated, "truncated"}, {SrwnnDerivative::Recursive, "recursive"}}};
// "truncated" | "recursive"; throws std::invalid_argument naming the valid values.
SrwnnDerivative srwnnDerivativeFromString(const std::string& text);

class Srwnn {
 public:
  static constexpr int kInputs = 2;    // N_i
  static constexpr int kWavelets = 1;  // N_w (product nodes)
  static constexpr int kWeights = 3 * kWavelets * kInputs + kWavelets + kInputs;  // 9, eq. (4)

  using Input = Eigen::Matrix<double, kInputs, 1>;
  using Weights = Eigen::Matrix<double, kWeights, 1>;
  using NodeValues = Eigen::Matrix<double, kWavelets, kInputs>;  // one entry per wavelet node jk

  // Positions in the weight vector, eq. (4). j: product node, k: input (both from 0).
  static constexpr int a(int k) { return k; }
  static constexpr int m(int j, int k) { return kInputs + j * kInputs + k; }
  static constexpr int d(int j, int k) { return kInputs + kWavelets * kInputs + j * kInputs + k; }
  static constexpr int theta(int j, int k) { return kInputs + 2 * kWavelets * kInputs + j * kInputs + k; }
  static constexpr int w(int j) { return kInputs + 3 * kWavelets * kInputs + j; }

  static double motherWavelet(double z);            // phi(z) = -z exp(-z^2/2)
  static double motherWaveletDerivative(double z);  // phi'(z) = (z^2 - 1) exp(-z^2/2)
  // Both at once: they share their Gaussian, one exp (what compute() evaluates per node).
  struct Wavelet {
    double phi, dphi;
  };
  static Wavelet motherWaveletWithDerivative(double z);

  explicit Srwnn(SrwnnDerivative mode = SrwnnDerivative::Truncated);

  SrwnnDerivative derivativeMode() const { return mode_; }
  const Weights& weights() const { return weights_; }
  // The caller keeps every d_jk nonzero (the adaptation's floor, srwnn_adaptation.hpp).
  void setWeights(const Weights& weights) { weights_ = weights; }

  // Forget the past: phi_jk(N-1) = 0 (no feedback at the first sample) and zero sensitivities.
  void clearMemory();
  // phi_jk(N-1) as given (tests, and resuming a network); sensitivities are cleared.
  void setMemory(const NodeValues& previous_phi);
  const NodeValues& memory() const { return previous_phi_; }

  // One sample N of the recurrence: y(N) and its gradient with the current weights and memory,
  // then the memory (and, in the recursive form, the sensitivities) advance to N. Run it once
  // per controller sample.
  double step(const Input& x);
  // Output and gradient of the last step.
  double output() const { return output_; }
  const Weights& gradient() const { return gradient_; }

  // y(N) and its gradient for input x without advancing the memory (what step would return).
  double evaluate(const Input& x, Weights* gradient) const;

 private:
  struct Sample;
  void compute(const Input& x, Sample& out) const;

  SrwnnDerivative mode_;
  Weights weights_ = Weights::Zero();
  NodeValues previous_phi_ = NodeValues::Zero();
  // d phi_jk(N-1) / d{m_jk, d_jk, theta_jk}; stay zero in the truncated form.
  NodeValues sensitivity_m_ = NodeValues::Zero();
  NodeValues sensitivity_d_ = NodeValues::Zero();
  NodeValues sensitivity_theta_ = NodeValues::Zero();
  double output_ = 0.0;
  Weights gradient_ = Weights::Zero();
};

}  // namespace biped

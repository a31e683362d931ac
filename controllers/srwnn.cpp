#include "controllers/srwnn.hpp"

#include <cmath>
#include <stdexcept>

namespace biped {

SrwnnDerivative srwnnDerivativeFromString(const std::string& text) {
  return parseEnum(kSrwnnDerivativeNames, text, "SRWNN derivative");
}

Srwnn::Wavelet Srwnn::motherWaveletWithDerivative(double z) {
  const double gaussian = std::exp(-0.5 * z * z);
  return {-z * gaussian, (z * z - 1.0) * gaussian};
}

double Srwnn::motherWavelet(double z) { return motherWaveletWithDerivative(z).phi; }

double Srwnn::motherWaveletDerivative(double z) { return motherWaveletWithDerivative(z).dphi; }

Srwnn::Srwnn(SrwnnDerivative mode) : mode_(mode) {}

void Srwnn::clearMemory() { setMemory(NodeValues::Zero()); }

void Srwnn::setMemory(const NodeValues& previous_phi) {
  previous_phi_ = previous_phi;
  sensitivity_m_.setZero();
  sensitivity_d_.setZero();
  sensitivity_theta_.setZero();
}

// Everything one sample produces: the output, the gradient, and the node values and
// sensitivities that become the memory of the next sample.
struct Srwnn::Sample {
  double y = 0.0;
  Weights gradient = Weights::Zero();
  NodeValues phi = NodeValues::Zero();
  NodeValues sensitivity_m = NodeValues::Zero();
  NodeValues sensitivity_d = NodeValues::Zero();
  NodeValues sensitivity_theta = NodeValues::Zero();
};

void Srwnn::compute(const Input& x, Sample& out) const {
  const Weights& W = weights_;
  NodeValues z, dphi;
  for (int j = 0; j < kWavelets; ++j) {
    for (int k = 0; k < kInputs; ++k) {
      const double theta_jk = W[theta(j, k)], d_jk = W[d(j, k)];
      const double u = x[k] + previous_phi_(j, k) * theta_jk;  // eq. (3)
      z(j, k) = (u - W[m(j, k)]) / d_jk;
      const Wavelet wavelet = motherWaveletWithDerivative(z(j, k));
      out.phi(j, k) = wavelet.phi;
      dphi(j, k) = wavelet.dphi;
      // dz/dp through this sample and, in the recursive form, through the memory; the carried
      // sensitivities are zero in the truncated form, which leaves the table of docs/controllers.md.
      const double dz_dm = (theta_jk * sensitivity_m_(j, k) - 1.0) / d_jk;
      const double dz_dd = (theta_jk * sensitivity_d_(j, k) - z(j, k)) / d_jk;
      const double dz_dtheta = (previous_phi_(j, k) + theta_jk * sensitivity_theta_(j, k)) / d_jk;
      out.sensitivity_m(j, k) = dphi(j, k) * dz_dm;
      out.sensitivity_d(j, k) = dphi(j, k) * dz_dd;
      out.sensitivity_theta(j, k) = dphi(j, k) * dz_dtheta;
    }
  }
  out.y = 0.0;
  for (int k = 0; k < kInputs; ++k) {
    out.y += W[a(k)] * x[k];
    out.gradient[a(k)] = x[k];
  }
  for (int j = 0; j < kWavelets; ++j) {
    double Phi_j = 1.0;
    for (int k = 0; k < kInputs; ++k) Phi_j *= out.phi(j, k);
    out.y += W[w(j)] * Phi_j;
    out.gradient[w(j)] = Phi_j;
    for (int k = 0; k < kInputs; ++k) {
      double P_jk = 1.0;  // product over the other nodes of product node j
      for (int l = 0; l < kInputs; ++l)
        if (l != k) P_jk *= out.phi(j, l);
      const double w_P = W[w(j)] * P_jk;
      out.gradient[m(j, k)] = w_P * out.sensitivity_m(j, k);
      out.gradient[d(j, k)] = w_P * out.sensitivity_d(j, k);
      out.gradient[theta(j, k)] = w_P * out.sensitivity_theta(j, k);
    }
  }
}

double Srwnn::evaluate(const Input& x, Weights* gradient) const {
  Sample s;
  compute(x, s);
  if (gradient) *gradient = s.gradient;
  return s.y;
}

double Srwnn::step(const Input& x) {
  Sample s;
  compute(x, s);
  output_ = s.y;
  gradient_ = s.gradient;
  previous_phi_ = s.phi;
  if (mode_ == SrwnnDerivative::Recursive) {
    sensitivity_m_ = s.sensitivity_m;
    sensitivity_d_ = s.sensitivity_d;
    sensitivity_theta_ = s.sensitivity_theta;
  }
  return output_;
}

}  // namespace biped

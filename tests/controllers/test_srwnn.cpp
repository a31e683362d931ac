// The SRWNN of eqs. (2)-(4): its output against a literal transcription of the equations, and
// all nine partial derivatives against central finite differences, in both derivative forms,
// with and without memory.
#include "controllers/srwnn.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

using biped::Srwnn;
using biped::SrwnnDerivative;

namespace {

Srwnn::Weights weights(double a1, double a2, double m11, double m12, double d11, double d12, double t11, double t12,
                       double w1) {
  Srwnn::Weights W;
  W << a1, a2, m11, m12, d11, d12, t11, t12, w1;
  return W;
}

// Eqs. (2)-(3) written out for N_i = 2, N_w = 1, independently of the class.
double literalOutput(const Srwnn::Weights& W, const Srwnn::Input& x, double prev_phi1, double prev_phi2) {
  const auto phi = [](double z) { return -z * std::exp(-z * z / 2); };
  const double u1 = x[0] + prev_phi1 * W[6], u2 = x[1] + prev_phi2 * W[7];
  const double z1 = (u1 - W[2]) / W[4], z2 = (u2 - W[3]) / W[5];
  return W[8] * phi(z1) * phi(z2) + W[0] * x[0] + W[1] * x[1];
}

struct Case {
  const char* label;
  Srwnn::Weights W;
  Srwnn::Input x;
  Srwnn::NodeValues memory;
};

std::vector<Case> cases() {
  Srwnn::NodeValues none = Srwnn::NodeValues::Zero(), some;
  some << 0.37, -0.21;
  // Inputs near the translations, so that every wavelet is in its sensitive range (|z| ~ 1).
  return {
      {"initial-like weights, no memory", weights(0.3, -0.8, 0.5, -0.2, 0.7, 0.4, 0, 0, 0.9), {0.9, -0.5}, none},
      {"theta != 0, no memory yet", weights(-0.5, 0.1, 1.6, 0.6, 0.25, 1.3, 0.8, -0.6, -1.7), {1.92, 0.4}, none},
      {"theta != 0 with memory", weights(-0.5, 0.1, 1.6, 0.6, 0.25, 1.3, 0.8, -0.6, -1.7), {1.92, 0.4}, some},
      {"large weights with memory", weights(2.5, -3.0, 0.87, -0.2, 0.45, 0.3, -1.9, 2.4, 4.0), {1.57, -0.05}, some},
      // z_11 = 0 exactly: phi_11 = 0, so dividing Phi by phi would fail; the product form does not.
      {"a wavelet node at exactly zero", weights(0.2, 0.3, 0.75, 0.1, 0.5, 0.6, 0, 0.4, 1.1), {0.75, -0.3}, some},
  };
}

Srwnn network(const Case& c, SrwnnDerivative mode) {
  Srwnn net(mode);
  net.setWeights(c.W);
  net.setMemory(c.memory);
  return net;
}

void requireClose(double value, double reference, double tolerance, const std::string& what) {
  INFO(what << ": value " << value << ", reference " << reference);
  REQUIRE(std::abs(value - reference) <= tolerance * std::max(1.0, std::abs(reference)));
}

const char* kWeightNames[Srwnn::kWeights] = {"a1", "a2", "m11", "m12", "d11", "d12", "theta11", "theta12", "w1"};

}  // namespace

TEST_CASE("The weight vector is ordered as eq. (4)") {
  CHECK(Srwnn::kWeights == 9);
  CHECK(Srwnn::a(0) == 0);
  CHECK(Srwnn::a(1) == 1);
  CHECK(Srwnn::m(0, 0) == 2);
  CHECK(Srwnn::m(0, 1) == 3);
  CHECK(Srwnn::d(0, 0) == 4);
  CHECK(Srwnn::d(0, 1) == 5);
  CHECK(Srwnn::theta(0, 0) == 6);
  CHECK(Srwnn::theta(0, 1) == 7);
  CHECK(Srwnn::w(0) == 8);
}

TEST_CASE("The mother wavelet and its derivative") {
  for (double z : {-2.5, -1.0, -0.3, 0.0, 0.4, 1.0, 3.0}) {
    CHECK(Srwnn::motherWavelet(z) == Approx(-z * std::exp(-z * z / 2)).margin(1e-15));
    const double h = 1e-6;
    const double fd = (Srwnn::motherWavelet(z + h) - Srwnn::motherWavelet(z - h)) / (2 * h);
    CHECK(Srwnn::motherWaveletDerivative(z) == Approx(fd).margin(1e-9));
  }
}

TEST_CASE("SRWNN output is eqs. (2)-(3), and the memory is the last node output") {
  for (const Case& c : cases()) {
    INFO(c.label);
    Srwnn net = network(c, SrwnnDerivative::Truncated);
    const double expected = literalOutput(c.W, c.x, c.memory(0, 0), c.memory(0, 1));
    CHECK(net.evaluate(c.x, nullptr) == Approx(expected).epsilon(1e-14).margin(1e-15));
    CHECK(net.step(c.x) == Approx(expected).epsilon(1e-14).margin(1e-15));
    CHECK(net.output() == Approx(expected).epsilon(1e-14).margin(1e-15));
    // The next sample's memory: phi_jk(N) of this sample.
    const double z1 = (c.x[0] + c.memory(0, 0) * c.W[6] - c.W[2]) / c.W[4];
    const double z2 = (c.x[1] + c.memory(0, 1) * c.W[7] - c.W[3]) / c.W[5];
    CHECK(net.memory()(0, 0) == Approx(Srwnn::motherWavelet(z1)).margin(1e-15));
    CHECK(net.memory()(0, 1) == Approx(Srwnn::motherWavelet(z2)).margin(1e-15));
  }
}

TEST_CASE("Truncated gradient: all nine partials match central differences with the memory held fixed") {
  const double h = 1e-6;
  for (const Case& c : cases()) {
    Srwnn net = network(c, SrwnnDerivative::Truncated);
    Srwnn::Weights gradient;
    net.evaluate(c.x, &gradient);
    for (int i = 0; i < Srwnn::kWeights; ++i) {
      Srwnn plus = net, minus = net;
      Srwnn::Weights Wp = c.W, Wm = c.W;
      Wp[i] += h;
      Wm[i] -= h;
      plus.setWeights(Wp);
      minus.setWeights(Wm);
      const double fd = (plus.evaluate(c.x, nullptr) - minus.evaluate(c.x, nullptr)) / (2 * h);
      requireClose(gradient[i], fd, 1e-7, std::string(c.label) + ", dy/d" + kWeightNames[i]);
    }
    // step() reports the same gradient as evaluate() for the same sample.
    net.step(c.x);
    CHECK((net.gradient() - gradient).cwiseAbs().maxCoeff() == 0.0);
  }
}

TEST_CASE("Recursive gradient: all nine partials match central differences of an unrolled multi-step run") {
  // A run of 12 samples around each case's input, from an empty memory: the sensitivities start
  // at zero too, so the recursive gradient is the exact derivative of y(N) in the weights.
  std::vector<Srwnn::Input> inputs;
  const auto unrolled = [&](const Srwnn::Weights& W, SrwnnDerivative mode, Srwnn::Weights* gradient) {
    Srwnn net(mode);
    net.setWeights(W);
    net.clearMemory();
    for (const auto& x : inputs) net.step(x);
    if (gradient) *gradient = net.gradient();
    return net.output();
  };
  const double h = 1e-6;
  for (const Case& c : cases()) {
    inputs.clear();
    for (int n = 0; n < 12; ++n) inputs.push_back(c.x + 0.3 * Srwnn::Input(std::sin(0.7 * n), std::cos(0.5 * n)));
    Srwnn::Weights recursive, truncated;
    unrolled(c.W, SrwnnDerivative::Recursive, &recursive);
    unrolled(c.W, SrwnnDerivative::Truncated, &truncated);
    double largest_truncation_error = 0.0;
    for (int i = 0; i < Srwnn::kWeights; ++i) {
      Srwnn::Weights Wp = c.W, Wm = c.W;
      Wp[i] += h;
      Wm[i] -= h;
      const double fd =
          (unrolled(Wp, SrwnnDerivative::Recursive, nullptr) - unrolled(Wm, SrwnnDerivative::Recursive, nullptr)) /
          (2 * h);
      requireClose(recursive[i], fd, 1e-7, std::string(c.label) + ", unrolled dy/d" + kWeightNames[i]);
      largest_truncation_error = std::max(largest_truncation_error, std::abs(truncated[i] - fd));
    }
    // With feedback the truncated form is an approximation (which is why both exist); without
    // feedback the two coincide.
    const bool feedback = c.W[Srwnn::theta(0, 0)] != 0.0 || c.W[Srwnn::theta(0, 1)] != 0.0;
    INFO(c.label << ": truncated vs unrolled " << largest_truncation_error);
    if (feedback)
      CHECK(largest_truncation_error > 1e-4);
    else
      CHECK(largest_truncation_error < 1e-8);
  }
}

TEST_CASE("clearMemory removes the feedback of the past samples") {
  Srwnn net(SrwnnDerivative::Recursive);
  net.setWeights(weights(0.1, 0.2, 0.3, -0.1, 0.6, 0.8, 0.9, -0.7, 1.2));
  const Srwnn::Input x(1.2, -0.4);
  const double first = net.step(x);
  CHECK(net.step(x) != first);  // the memory changes the second sample
  net.clearMemory();
  CHECK(net.step(x) == first);
}

TEST_CASE("Derivative mode names") {
  CHECK(biped::srwnnDerivativeFromString("truncated") == SrwnnDerivative::Truncated);
  CHECK(biped::srwnnDerivativeFromString("recursive") == SrwnnDerivative::Recursive);
  CHECK_THROWS_WITH(biped::srwnnDerivativeFromString("exact"), Catch::Contains("valid: truncated, recursive"));
}

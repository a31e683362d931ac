#include "controllers/srwnn_adaptation.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace biped {

RobustModification robustModificationFromString(const std::string& text) {
  return parseEnum(kRobustModificationNames, text, "robust modification");
}

AdaptationNormalization adaptationNormalizationFromString(const std::string& text) {
  return parseEnum(kAdaptationNormalizationNames, text, "adaptation normalization");
}

Srwnn::Weights adaptationRate(const Srwnn::Weights& W, const Srwnn::Weights& Theta, double z2,
                              const AdaptationSettings& settings) {
  Srwnn::Weights rate = settings.lambda * z2 * Theta;
  if (settings.normalization == AdaptationNormalization::Normalized) rate /= 1.0 + Theta.squaredNorm();
  switch (settings.modification) {
    case RobustModification::Sigma: rate -= settings.sigma * settings.lambda * W; break;
    case RobustModification::EModification: rate -= settings.sigma * settings.lambda * std::abs(z2) * W; break;
    case RobustModification::Projection: break;  // advanceWeights keeps W in K_W
  }
  return rate;
}

Srwnn::Weights advanceWeights(const Srwnn::Weights& W, const Srwnn::Weights& rate, double dt,
                              const AdaptationSettings& settings) {
  Srwnn::Weights next = W + dt * rate;
  if (settings.modification == RobustModification::Projection) {
    const double norm = next.norm();
    if (norm > settings.weight_bound) next *= settings.weight_bound / norm;
  }
  for (int j = 0; j < Srwnn::kWavelets; ++j)
    for (int k = 0; k < Srwnn::kInputs; ++k) {
      double& d = next[Srwnn::d(j, k)];
      if (!(d >= settings.d_floor)) d = settings.d_floor;  // also catches NaN
    }
  return next;
}

Srwnn::Weights drawInitialWeights(const SrwnnInitialization& init, double d_floor, SeededUniform& uniform) {
  const auto inRange = [&] { return init.weight_min + (init.weight_max - init.weight_min) * uniform.next(); };
  Srwnn::Weights W;
  for (int k = 0; k < Srwnn::kInputs; ++k) W[Srwnn::a(k)] = inRange();
  for (int j = 0; j < Srwnn::kWavelets; ++j)
    for (int k = 0; k < Srwnn::kInputs; ++k) W[Srwnn::m(j, k)] = inRange();
  for (int j = 0; j < Srwnn::kWavelets; ++j)
    for (int k = 0; k < Srwnn::kInputs; ++k)
      W[Srwnn::d(j, k)] = std::max(d_floor, init.d_max * (1.0 - uniform.next()));  // (0, d_max]
  for (int j = 0; j < Srwnn::kWavelets; ++j)
    for (int k = 0; k < Srwnn::kInputs; ++k) W[Srwnn::theta(j, k)] = init.theta;
  for (int j = 0; j < Srwnn::kWavelets; ++j) W[Srwnn::w(j)] = inRange();
  return W;
}

}  // namespace biped

// How an SRWNN's weights start and learn: the seeded initialization of Section 4 and the
// adaptation law (23) of Theorem 1 with the robust modifications of Remark 1.
//
//   sigma          (eq. 23):  W' = lambda Theta Z2 - sigma lambda W
//   e-modification (Remark 1): W' = lambda Theta Z2 - sigma lambda |Z2| W   (leakage that fades
//                               with the error; sigma is its gain)
//   projection     (Remark 1): W' = lambda Theta Z2, with W kept in K_W = {||W|| <= k_w} by the
//                               projection after each step
//
// Normalization (an option, not the paper's; default none): `normalized` divides the gradient
// term by 1 + |Theta|^2, the normalized gradient law of adaptive control (Ioannou and Sun, ch. 4):
//   W' = lambda Theta Z2 / (1 + Theta^T Theta) - (the leakage above, not normalized)
// so the effective gain lambda / (1 + |Theta|^2) falls where the gradient is large and a large
// lambda cannot make the Euler step of the gradient term arbitrarily stiff.
//
// The law is continuous-time; the controller is sampled, so it is integrated with forward Euler
// over each sample interval: W(N) = W(N-1) + dt_N W'(N-1), where W'(N-1) is the rate at the
// previous sample (its weights, gradient and Z2) and dt_N the time between the samples. With
// Z2 = 0 this gives W(N) = (1 - sigma lambda dt)^N W(0) exactly for a constant period, i.e.
// exp(-sigma lambda t) to first order in sigma lambda dt (1e-5 dt for the paper's gains).
//
// After each step every dilation d_jk is raised to at least d_floor (a floor, not a
// projection of the whole vector): z = (u - m) / d and the gradient scale as 1 / d, so d near
// zero would make the network and the law stiff, and d <= 0 would be meaningless. In projection
// mode the radial projection onto K_W comes first and the floor last, so the floor always holds
// and ||W|| exceeds k_w by at most d_floor sqrt(N_w N_i).
#pragma once

#include "controllers/srwnn.hpp"

#include <cstdint>
#include <random>
#include <string>

namespace biped {

enum class RobustModification { Sigma, EModification, Projection };
inline constexpr std::array<EnumName<RobustModification>, 3> kRobustModificationNames{
    {{RobustModification::Sigma, "sigma"}, {RobustModification::EModification, "e-modification"},
     {RobustModification::Projection, "projection"}}};
// "sigma" | "e-modification" | "projection"; throws std::invalid_argument naming the valid ones.
RobustModification robustModificationFromString(const std::string& text);

enum class AdaptationNormalization { None, Normalized };
inline constexpr std::array<EnumName<AdaptationNormalization>, 2> kAdaptationNormalizationNames{
    {{AdaptationNormalization::None, "none"}, {AdaptationNormalization::Normalized, "normalized"}}};
// "none" | "normalized"; throws std::invalid_argument naming the valid ones.
AdaptationNormalization adaptationNormalizationFromString(const std::string& text);

struct AdaptationSettings {
  double lambda = 0.01;  // lambda_l, the adaptation gain of this network
  double sigma = 0.001;  // leakage gain (sigma and e-modification)
  RobustModification modification = RobustModification::Sigma;
  AdaptationNormalization normalization = AdaptationNormalization::None;  // None: eq. (23) as printed
  double weight_bound = 100.0;  // k_w, radius of K_W (projection)
  double d_floor = 0.01;        // lower bound of every d_jk
};

// dW/dt at weights W, gradient Theta = dy/dW and Z2 of the network's joint.
Srwnn::Weights adaptationRate(const Srwnn::Weights& W, const Srwnn::Weights& Theta, double z2,
                              const AdaptationSettings& settings);

// One forward-Euler step of length dt (s), then the projection (if chosen) and the d floor.
Srwnn::Weights advanceWeights(const Srwnn::Weights& W, const Srwnn::Weights& rate, double dt,
                              const AdaptationSettings& settings);

// Initial weights (Section 4): a_k, m_jk, w_j uniform in [weight_min, weight_max); d_jk uniform in
// (0, d_max], raised to the floor; theta_jk = theta (0: no feedback at the start).
struct SrwnnInitialization {
  double weight_min = -1.0;
  double weight_max = 1.0;
  double d_max = 1.0;
  double theta = 0.0;
};

// A reproducible source of uniform numbers: std::mt19937_64 (its sequence is fixed by the C++
// standard) mapped to [0, 1) by its top 53 bits, so a seed gives the same weights with any
// standard library (std::uniform_real_distribution is implementation-defined).
class SeededUniform {
 public:
  explicit SeededUniform(std::uint64_t seed) : engine_(seed) {}
  double next() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }  // in [0, 1)

 private:
  std::mt19937_64 engine_;
};

// Draws one network's weights, in eq. (4) order (theta is not drawn).
Srwnn::Weights drawInitialWeights(const SrwnnInitialization& init, double d_floor, SeededUniform& uniform);

}  // namespace biped

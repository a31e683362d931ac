// The default gains of the built-in controllers, read from data files
// (controllers/gains/paper.toml: the paper's Section 4 values; controllers/gains/stance_toe.toml:
// the actuated-toe extension's) so that they are data, not code.
// The loader is strict: a missing or unknown key, a list that is not eight numbers, or a value
// of the wrong type is an error naming the file and the key.
#pragma once

#include "controllers/srwnn_adaptation.hpp"
#include "controllers/stance_toe.hpp"
#include "controllers/underactuation.hpp"

#include <stdexcept>
#include <string>

namespace biped {

class GainsFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ControllerGainDefaults {
  ActuatedVector Kp, Kd;                // [ctc]
  ActuatedVector K1, K2, lambda;        // [iabc]
  double sigma = 0.0;                   // [iabc]
  SrwnnInitialization initialization;   // [srwnn_init]
  // From the second file (stance_toe.toml): the joint-0 law's gains, used with an actuated toe.
  StanceToeGains toe_ctc, toe_iabc;     // [ctc], [iabc] (iabc also for backstepping)
};

ControllerGainDefaults loadControllerGains(const std::string& path, const std::string& stance_toe_path);

// controllers/gains/paper.toml and controllers/gains/stance_toe.toml of the source tree
// (resolved at build time).
std::string defaultControllerGainsPath();
std::string defaultStanceToeGainsPath();

}  // namespace biped

// The default gains of the built-in controllers, per robot, read from data files so that they are
// data, not code: controllers/gains/<robot>.toml (for the nine-link robot, the paper's Section 4
// values) and controllers/gains/<robot>_stance_toe.toml (the actuated-toe extension's).
// Per-joint gains are keyed by the robot's joint names. The loader is strict: a missing or unknown
// key, a file for another robot, a joint missing or not of the robot, or a value of the wrong type
// is a GainsFileError "FILE:LINE: KEY.PATH: message" (biped/support/toml_reader.hpp).
#pragma once

#include "controllers/srwnn_adaptation.hpp"
#include "controllers/stance_toe.hpp"
#include "biped/model/robot_description.hpp"
#include "controllers/underactuation.hpp"

#include <stdexcept>
#include <string>

namespace biped {

class GainsFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ControllerGainDefaults {
  ActuatedVector Kp, Kd;                // [ctc], actuated joints in order
  ActuatedVector K1, K2, lambda;        // [iabc]
  double sigma = 0.0;                   // [iabc]
  SrwnnInitialization initialization;   // [srwnn_init]
  // From the second file (<robot>_stance_toe.toml): the joint-0 law's gains, used with an actuated toe.
  StanceToeGains toe_ctc, toe_iabc;     // [ctc], [iabc] (iabc also for backstepping)
};

ControllerGainDefaults loadControllerGains(const RobotDescription& robot, const std::string& path,
                                           const std::string& stance_toe_path);

// controllers/gains/<robot name>.toml and controllers/gains/<robot name>_stance_toe.toml of the
// source tree (resolved at build time).
std::string defaultControllerGainsPath(const RobotDescription& robot);
std::string defaultStanceToeGainsPath(const RobotDescription& robot);

}  // namespace biped

// Preconditions every built-in law checks at each sample, with messages that say what is wrong.
#pragma once

#include "controllers/controller.hpp"

#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>

namespace biped {

// Throws std::logic_error before the first reset and std::invalid_argument for a sample of the
// wrong size (state, reference or nominal terms) or a negative or non-finite dt. `law` names the controller in the message.
inline void checkSample(const std::optional<NominalModel>& model, const ControlInput& in, const char* law) {
  if (!model) throw std::logic_error(std::string(law) + ": computeControl called before reset");
  if (in.q.size() != model->dof() || in.qdot.size() != model->dof() || in.reference.q.size() != model->dof())
    throw std::invalid_argument(std::string(law) + ": the sample has " + std::to_string(in.q.size()) +
                                " joint values for a robot with " + std::to_string(model->dof()) + " joints");
  if (in.nominal.M.rows() != model->dof())
    throw std::invalid_argument(std::string(law) + ": the sample's nominal terms are for " +
                                std::to_string(in.nominal.M.rows()) + " joints, not " + std::to_string(model->dof()) +
                                " (fill ControlInput::nominal with NominalModel::terms)");
  if (!(in.dt >= 0.0) || !std::isfinite(in.dt))
    throw std::invalid_argument(std::string(law) + ": control period dt = " + std::to_string(in.dt) +
                                " s at t = " + std::to_string(in.t) + " s; it must be finite and >= 0");
}

// Throws std::invalid_argument when the law's per-joint gains do not fit the robot: `gains` has
// one entry per actuated joint (n - 1).
inline void checkGainCount(const NominalModel& model, long gains, const char* law) {
  if (gains != model.dof() - 1)
    throw std::invalid_argument(std::string(law) + ": its gains are for " + std::to_string(gains) +
                                " actuated joints, but robot '" + model.robot().name + "' has " +
                                std::to_string(model.dof() - 1) + " (controllers/gains/<robot>.toml)");
}

}  // namespace biped

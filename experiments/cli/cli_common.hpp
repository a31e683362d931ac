// Pieces shared by the `biped` subcommands: options taking vectors of joint values.
#pragma once

#include "biped/model/types.hpp"
#include "experiments/engine/json_values.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace biped {

// Adds an option taking one comma-separated number per joint (e.g. --q 1.92,1.92,...).
CLI::Option* addJointVectorOption(CLI::App& app, const std::string& name, std::vector<double>& target,
                                  const std::string& description);
// Throws CLI::ValidationError naming `option` unless `v` has one value per joint of a robot with
// `dof` joints.
VectorN toJointVector(const std::vector<double>& v, int dof, const std::string& option);


}  // namespace biped

// Pieces shared by the `biped` subcommands: options taking vectors of joint values.
#pragma once

#include "biped/model/types.hpp"
#include "experiments/engine/json_values.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace biped {

// Adds an option taking nine comma-separated numbers (e.g. --q 1.92,1.92,...).
CLI::Option* addVector9Option(CLI::App& app, const std::string& name, std::vector<double>& target,
                              const std::string& description);
Vector9 toVector9(const std::vector<double>& v);


}  // namespace biped

// Pieces shared by the `biped` subcommands: parsing nine-vectors, JSON conversions, loading the
// robot with the options every command offers.
#pragma once

#include "biped/types.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace biped {

// Adds an option taking nine comma-separated numbers (e.g. --q 1.92,1.92,...).
CLI::Option* addVector9Option(CLI::App& app, const std::string& name, std::vector<double>& target,
                              const std::string& description);
Vector9 toVector9(const std::vector<double>& v);

nlohmann::ordered_json toJson(const Vector9& v);
nlohmann::ordered_json toJson(const Matrix9& m);  // list of rows
nlohmann::ordered_json toJson(const Point2& p);

}  // namespace biped

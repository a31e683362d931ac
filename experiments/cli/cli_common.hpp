// Pieces shared by the `biped` subcommands: options taking vectors of joint values.
#pragma once

#include "biped/model/types.hpp"
#include "biped/support/numeric_check.hpp"
#include "experiments/engine/json_values.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace biped {

// Adds an option taking one comma-separated number per joint (e.g. --q 1.92,1.92,...), each a
// finite number in [lo, hi].
CLI::Option* addJointVectorOption(CLI::App& app, const std::string& name, std::vector<double>& target,
                                  const std::string& description, double lo, double hi);

// The one numeric check (biped/support/numeric_check.hpp) as a CLI11 validator: a plain decimal
// number (no hex, nan, inf), finite, in [lo, hi] (or (lo, hi]); the message gives the value and
// the range in shortest form ("--beta: value = 'nan' is not a number; valid: [0, 1000]").
CLI::Validator numberIn(double lo, double hi, LowerBound lower = LowerBound::Inclusive);
// The same for a whole number (integer options: CLI11 alone would read 0x10 as 16).
CLI::Validator integerIn(double lo, double hi);

// Throws CLI::ValidationError naming `option` unless `path` is a directory a file can be written
// in, or its nearest existing ancestor is (the run creates the rest): checked before a run spends
// its time (`--out` of simulate, reproduce and sweep). Creates nothing.
void requireWritableDirectory(const std::string& path, const std::string& option);
// The same for an output file: its directory must exist (or be creatable) and be writable.
void requireWritableFile(const std::string& path, const std::string& option);
// Throws CLI::ValidationError naming `option` unless `v` has one value per joint of a robot with
// `dof` joints.
VectorN toJointVector(const std::vector<double>& v, int dof, const std::string& option);


}  // namespace biped

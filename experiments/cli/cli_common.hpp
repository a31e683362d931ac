// Pieces shared by the `biped` subcommands: the scenario options every command that runs
// scenarios takes (as the session's ScenarioRequest), options taking vectors of joint values, and
// the numeric checks as CLI11 validators.
#pragma once

#include "biped/model/types.hpp"
#include "biped/support/data_directory.hpp"
#include "biped/support/numeric_check.hpp"
#include "biped/support/writable_path.hpp"
#include "experiments/engine/session.hpp"

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

namespace biped {

// --config, --set, --plugin, --robot, --seed; `controller` and `gait` are set by commands that offer them.
struct ScenarioOptions {
  std::string config;  // empty: experiments/scenarios/paper.toml
  std::string robot;   // empty: the scenario's
  std::string controller, gait;
  std::vector<std::string> sets, plugins;
  long seed = -1;  // < 0: the scenario's
};

void addScenarioOptions(CLI::App& cmd, ScenarioOptions& o);
// The request of the options (each --set parsed as key=value): the file, then robot, controller
// and gait, then every --set in order, then --seed.
ScenarioRequest scenarioRequest(const ScenarioOptions& o);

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
// An option that names a data file (--robot, --config, a sweep file, --warm-start): the file as
// given, a path under the data folder or a shipped name (biped/support/data_directory.hpp,
// resolveDataFile), replaced by the file found; apply with ->transform(), which may change the value.
CLI::Validator dataFile(DataFileKind kind);

// Throws CLI::ValidationError naming `option` unless `v` has one value per joint of a robot with
// `dof` joints.
VectorN toJointVector(const std::vector<double>& v, int dof, const std::string& option);

// Writes a command's text output to `path`; a failure is a CLI::ValidationError of `option`.
void writeOutputFile(const std::string& path, const std::string& text, const std::string& option = "--out");

}  // namespace biped

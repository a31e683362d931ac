// `biped gait`: plans a walking pattern and writes its joint reference as CSV (and, on request,
// an SVG of stick figures of the plan), so a person can look at a gait before a controller
// tracks it. Options and columns: docs/gaits.md.
#pragma once

#include <CLI/CLI.hpp>

namespace biped {

// Registers the `gait` subcommand, its options and its callback on `app`. Errors (unknown
// pattern or parameter, unreachable request, unwritable file) leave the callback as
// CLI::ValidationError, so CLI11's usual handling prints them and exits non-zero.
void addGaitCommand(CLI::App& app);

}  // namespace biped

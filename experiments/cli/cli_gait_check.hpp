// `biped gait check`: a gait file's orbit on the actual robot at uncertainty levels, the masses
// frozen at instants of their variation, each leg in stance (gaits/frozen_mass_orbits.hpp): what
// any controller that tracks the gait must get from the actuators and the floor, and which limit
// binds. Options: docs/gaits.md ("The orbit on the actual robot").
#pragma once

#include <CLI/CLI.hpp>

namespace biped {

// Adds `check` under the `gait` subcommand.
void addGaitCheckCommand(CLI::App& gait_command);

}  // namespace biped

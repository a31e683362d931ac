// Controllers by name: the built-in laws (with their typed, documented parameters, defaults from
// the gains file) and whatever plugins add (plugin_loader.hpp), all in one Registry<Controller>.
//
//   ControllerRegistry registry("controller");
//   registerBuiltinControllers(registry, robot);
//   auto controller = registry.create("iabc", {{"seed", "7"}, {"derivative", "recursive"}});
#pragma once

#include "biped/support/registry.hpp"
#include "controllers/controller.hpp"
#include "controllers/controller_gains.hpp"

#include <string>

namespace biped {

using ControllerRegistry = Registry<Controller>;

// Adds ctc, iabc and backstepping for `robot` (one gain per actuated joint) with the defaults of
// `gains_path` and, for the actuated-toe gains toe_kp, toe_kd, of `stance_toe_gains_path` (empty:
// the robot's files in controllers/gains/). Throws GainsFileError for a defective or missing file,
// including defaults outside a parameter's valid range (e.g. a negative gain).
void registerBuiltinControllers(ControllerRegistry& registry, const RobotDescription& robot,
                                std::string gains_path = "", std::string stance_toe_gains_path = "");
// The same for the nine-link robot of the paper (biped/robots/nine_link.toml).
void registerBuiltinControllers(ControllerRegistry& registry);

}  // namespace biped

// Controllers by name: the built-in laws (with their typed, documented parameters, defaults from
// the gains file) and whatever plugins add (plugin_loader.hpp), all in one Registry<Controller>.
//
//   ControllerRegistry registry("controller");
//   registerBuiltinControllers(registry);
//   auto controller = registry.create("iabc", {{"seed", "7"}, {"derivative", "recursive"}});
#pragma once

#include "biped/support/registry.hpp"
#include "controllers/controller.hpp"
#include "controllers/controller_gains.hpp"

#include <string>

namespace biped {

using ControllerRegistry = Registry<Controller>;

// Adds ctc, iabc and backstepping with the defaults of `gains_path` and, for the actuated-toe
// gains toe_kp, toe_kd, of `stance_toe_gains_path`. Throws GainsFileError for a defective file,
// including defaults outside a parameter's valid range (e.g. a negative gain).
void registerBuiltinControllers(ControllerRegistry& registry,
                                const std::string& gains_path = defaultControllerGainsPath(),
                                const std::string& stance_toe_gains_path = defaultStanceToeGainsPath());

}  // namespace biped

// A defective plugin for tests/controllers/test_plugins.cpp: registers one controller, then
// throws, so the loader must add nothing.
#include "controllers/plugin_api.hpp"

#include <stdexcept>

BIPED_CONTROLLER_PLUGIN_ABI

BIPED_CONTROLLER_PLUGIN_EXPORT void biped_register_controllers(biped::ControllerRegistry& registry) {
  registry.add({"half_registered", "never visible", {}, [](const biped::ParameterSet&) {
                  return std::unique_ptr<biped::Controller>();
                }});
  throw std::runtime_error("gains table not found");
}

// A defective plugin for tests/controllers/test_plugins.cpp: registers the same name twice, so
// the registry refuses inside the plugin's registration.
#include "controllers/plugin_api.hpp"

BIPED_CONTROLLER_PLUGIN_ABI

BIPED_CONTROLLER_PLUGIN_EXPORT void biped_register_controllers(biped::ControllerRegistry& registry) {
  const auto none = [](const biped::ParameterSet&) { return std::unique_ptr<biped::Controller>(); };
  registry.add({"twin", "first", {}, none});
  registry.add({"twin", "second", {}, none});
}

// A defective plugin for tests/controllers/test_plugins.cpp: built for another ABI version.
#include "controllers/plugin_api.hpp"

BIPED_CONTROLLER_PLUGIN_EXPORT int biped_controller_plugin_abi_version() { return biped::kControllerPluginAbiVersion + 1; }
BIPED_CONTROLLER_PLUGIN_EXPORT void biped_register_controllers(biped::ControllerRegistry&) {}

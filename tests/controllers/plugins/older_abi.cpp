// A defective plugin for tests/controllers/test_plugins.cpp: of the kind built for biped before
// the ABI tag, which exported the project's interface version alone, as a number.
#include "controllers/plugin_api.hpp"

BIPED_CONTROLLER_PLUGIN_EXPORT int biped_controller_plugin_abi_version() { return 3; }
BIPED_CONTROLLER_PLUGIN_EXPORT void biped_register_controllers(biped::ControllerRegistry&) {}

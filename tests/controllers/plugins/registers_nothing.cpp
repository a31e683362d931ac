// A defective plugin for tests/controllers/test_plugins.cpp: valid symbols, but it registers no
// controller (a plugin that forgot its registry.add is a mistake worth reporting).
#include "controllers/plugin_api.hpp"

BIPED_CONTROLLER_PLUGIN_ABI

BIPED_CONTROLLER_PLUGIN_EXPORT void biped_register_controllers(biped::ControllerRegistry&) {}

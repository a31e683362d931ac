// A defective plugin for tests/controllers/test_plugins.cpp: no ABI tag.
#include "controllers/plugin_api.hpp"

BIPED_CONTROLLER_PLUGIN_EXPORT void biped_register_controllers(biped::ControllerRegistry&) {}

// A defective plugin for tests/controllers/test_plugins.cpp: its registration aborts (a failed
// assert), which no try/catch in the loader can stop.
#include "controllers/plugin_api.hpp"

#include <cstdlib>

BIPED_CONTROLLER_PLUGIN_ABI

BIPED_CONTROLLER_PLUGIN_EXPORT void biped_register_controllers(biped::ControllerRegistry&) { std::abort(); }

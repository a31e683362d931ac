// A defective plugin for tests/controllers/test_plugins.cpp: its load-time code ends the process
// with exit(3), as a library that "handles" a missing resource that way does.
#include "controllers/plugin_api.hpp"

#include <cstdlib>

BIPED_CONTROLLER_PLUGIN_ABI

__attribute__((constructor)) static void exitWhenLoaded() { std::exit(3); }

BIPED_CONTROLLER_PLUGIN_EXPORT void biped_register_controllers(biped::ControllerRegistry&) {}

// A defective plugin for tests/controllers/test_plugins.cpp: its load-time code (a constructor
// run by dlopen, before any biped symbol is looked up) dies of SIGSEGV, as a plugin with a bad
// global object does; the loader must refuse it without dying itself.
#include "controllers/plugin_api.hpp"

#include <csignal>

BIPED_CONTROLLER_PLUGIN_ABI

__attribute__((constructor)) static void crashWhenLoaded() { std::raise(SIGSEGV); }

BIPED_CONTROLLER_PLUGIN_EXPORT void biped_register_controllers(biped::ControllerRegistry&) {}

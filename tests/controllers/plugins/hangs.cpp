// A defective plugin for tests/controllers/test_plugins.cpp: its registration never returns (a
// lock that is never released, a loop waiting for a device).
#include "controllers/plugin_api.hpp"

#include <unistd.h>

BIPED_CONTROLLER_PLUGIN_ABI

BIPED_CONTROLLER_PLUGIN_EXPORT void biped_register_controllers(biped::ControllerRegistry&) {
  for (;;) ::pause();
}

// A defective plugin for tests/controllers/test_plugins.cpp: an ordinary plugin source compiled
// with Eigen's static alignment at 32 bytes (what -mavx gives), so VectorN has another layout
// than in the program and the ABI tag of its compilation says so (tests/controllers/CMakeLists.txt).
#include "controllers/plugin_api.hpp"

BIPED_CONTROLLER_PLUGIN_ABI

BIPED_CONTROLLER_PLUGIN_EXPORT void biped_register_controllers(biped::ControllerRegistry&) {}

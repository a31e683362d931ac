// A defective plugin for tests/controllers/test_plugins.cpp: no registration function.
#include "controllers/plugin_api.hpp"

BIPED_CONTROLLER_PLUGIN_ABI

// A defective plugin for tests/controllers/test_plugins.cpp: registers a fresh name and one that
// is built in ("ctc"), so the loader must add neither.
#include "controllers/plugin_api.hpp"

BIPED_CONTROLLER_PLUGIN_ABI

BIPED_CONTROLLER_PLUGIN_EXPORT void biped_register_controllers(biped::ControllerRegistry& registry) {
  const auto none = [](const biped::ParameterSet&) { return std::unique_ptr<biped::Controller>(); };
  registry.add({"fresh_name", "never visible", {}, none});
  registry.add({"ctc", "clashes with the built-in", {}, none});
}

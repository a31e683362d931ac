// Loading controller plugins (plugin_api.hpp) into a registry with dlopen.
#pragma once

#include "controllers/controller_registry.hpp"

#include <stdexcept>
#include <string>
#include <vector>

namespace biped {

// A plugin that cannot be used; what() names the file and says why.
class PluginError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Loads the shared library at `path`, checks its ABI version, calls its registration function
// and adds what it registered to `registry`; returns the names added. All or nothing: if the
// file is missing or not a shared library, a symbol is missing, the version differs, the
// registration throws or registers nothing, or a name is already in `registry`, nothing is
// added and PluginError says which. A loaded library stays loaded for the life of the process
// (the registered factories are its code).
std::vector<std::string> loadControllerPlugin(const std::string& path, ControllerRegistry& registry);

}  // namespace biped

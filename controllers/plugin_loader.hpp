// Loading controller plugins (plugin_api.hpp) into a registry with dlopen.
#pragma once

#include "controllers/controller_registry.hpp"

#include <chrono>
#include <stdexcept>
#include <string>
#include <vector>

namespace biped {

// How long a plugin's trial load in a separate process may take: loading takes milliseconds; a
// plugin still loading after this hangs.
inline constexpr std::chrono::milliseconds kPluginLoadTimeout{30000};

// A plugin that cannot be used; what() names the file and says why.
class PluginError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Loads the shared library at `path`, checks its ABI tag (plugin_api.hpp), calls its registration
// function and adds what it registered to `registry`; returns the names added. All or nothing: if
// the file is missing or not a shared library, a symbol is missing, the plugin was built for an
// older biped or its ABI tag differs from the program's, the registration throws or registers
// nothing, or a name is already in `registry`, nothing is added and PluginError says which. The
// whole load is first done in a child process (biped/support/child_process.hpp): a plugin that
// crashes, aborts, exits or does not finish within `load_timeout` there is refused with the
// signal or status and never loaded into this process. A loaded library stays loaded for the life
// of the process (the registered factories are its code).
std::vector<std::string> loadControllerPlugin(const std::string& path, ControllerRegistry& registry,
                                              std::chrono::milliseconds load_timeout = kPluginLoadTimeout);

// How a plugin's ABI tag differs from the program's, field by field ("built with Eigen 3.4.1, this
// program with 3.4.0; ..."; a field only one of them has is named too); "" when they agree.
std::string controllerPluginAbiMismatch(const std::string& plugin_tag, const std::string& program_tag);

}  // namespace biped

#include "controllers/plugin_loader.hpp"

#include "controllers/plugin_api.hpp"

#include "biped/support/elf_check.hpp"

#include <dlfcn.h>

#include <filesystem>
#include <system_error>
#include <vector>

namespace biped {

namespace {

// Closes the library unless the load succeeded. Declared before anything holding the plugin's
// code (registered factories, its exceptions), so those are destroyed first.
class LibraryHandle {
 public:
  explicit LibraryHandle(void* handle) : handle_(handle) {}
  LibraryHandle(const LibraryHandle&) = delete;
  LibraryHandle& operator=(const LibraryHandle&) = delete;
  ~LibraryHandle() {
    if (handle_) dlclose(handle_);
  }
  void* get() const { return handle_; }
  void keepLoaded() { handle_ = nullptr; }

 private:
  void* handle_;
};

void* findSymbol(void* handle, const char* name, const std::string& where, const std::string& hint) {
  dlerror();  // clear any earlier error
  void* symbol = dlsym(handle, name);
  if (!symbol) {
    const char* error = dlerror();
    throw PluginError(where + ": does not export '" + name + "' (" + (error ? error : "null symbol") + "); " + hint);
  }
  return symbol;
}

}  // namespace

std::vector<std::string> loadControllerPlugin(const std::string& path, ControllerRegistry& registry) {
  const std::string where = "controller plugin '" + path + "'";
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw PluginError(where + ": no such file");
  if (!std::filesystem::is_regular_file(path, ec))
    throw PluginError(where + ": not a regular file" +
                      (std::filesystem::is_directory(path, ec) ? std::string(" (a directory)") : std::string()));
  // Checked before dlopen, which dies of SIGBUS on a truncated file instead of failing.
  if (const auto why = whyNotACompleteSharedObject(path))
    throw PluginError(where + ": cannot be loaded as a shared library: " + *why);

  // An absolute path: dlopen searches the library path, not the working directory, for a bare name.
  const std::string absolute = std::filesystem::absolute(path, ec).string();
  dlerror();
  LibraryHandle library(dlopen(absolute.c_str(), RTLD_NOW | RTLD_LOCAL));
  if (!library.get()) {
    const char* error = dlerror();
    throw PluginError(where + ": cannot be loaded as a shared library: " + (error ? error : "unknown dlopen error"));
  }

  const auto abi = reinterpret_cast<ControllerPluginAbiFunction>(findSymbol(
      library.get(), kControllerPluginAbiSymbol, where,
      "is it a biped controller plugin? Its source must expand BIPED_CONTROLLER_PLUGIN_ABI (controllers/plugin_api.hpp)"));
  const int version = abi();
  if (version != kControllerPluginAbiVersion)
    throw PluginError(where + ": built for controller plugin ABI version " + std::to_string(version) +
                      ", this program has version " + std::to_string(kControllerPluginAbiVersion) +
                      "; rebuild the plugin against this program's headers");

  const auto register_controllers = reinterpret_cast<ControllerPluginRegisterFunction>(
      findSymbol(library.get(), kControllerPluginRegisterSymbol, where,
                 "a plugin must define BIPED_CONTROLLER_PLUGIN_EXPORT void biped_register_controllers("
                 "biped::ControllerRegistry&)"));

  // Register into a scratch registry first, so that a failure leaves `registry` untouched.
  ControllerRegistry scratch(registry.kind());
  try {
    register_controllers(scratch);
  } catch (const std::exception& e) {
    throw PluginError(where + ": registration failed: " + e.what());
  } catch (...) {
    throw PluginError(where + ": registration failed with an exception that is not a std::exception");
  }
  if (scratch.entries().empty()) throw PluginError(where + ": registered no " + registry.kind());
  for (const auto& e : scratch.entries())
    if (registry.contains(e.name))
      throw PluginError(where + ": registers " + registry.kind() + " '" + e.name +
                        "', which is already registered (built in or by an earlier plugin)");

  std::vector<std::string> names;
  for (const auto& e : scratch.entries()) {
    registry.add(e);
    names.push_back(e.name);
  }
  library.keepLoaded();
  return names;
}

}  // namespace biped

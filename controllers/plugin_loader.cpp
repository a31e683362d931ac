#include "controllers/plugin_loader.hpp"

#include "controllers/plugin_api.hpp"

#include "biped/support/child_process.hpp"
#include "biped/support/elf_check.hpp"

#include <dlfcn.h>

#include <filesystem>
#include <sstream>
#include <system_error>
#include <utility>
#include <vector>

namespace biped {

namespace {

// Closes the library unless the load succeeded. Declared before anything holding the plugin's
// code (registered factories, its exceptions), so those are destroyed first.
class LibraryHandle {
 public:
  LibraryHandle() = default;
  LibraryHandle(const LibraryHandle&) = delete;
  LibraryHandle& operator=(const LibraryHandle&) = delete;
  ~LibraryHandle() {
    if (handle_) dlclose(handle_);
  }
  void* get() const { return handle_; }
  void open(void* handle) { handle_ = handle; }
  void keepLoaded() { handle_ = nullptr; }

 private:
  void* handle_ = nullptr;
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

// The tag of this program's compilation, to which a plugin's must be equal field by field.
constexpr ControllerPluginAbiTag kProgramAbiTag = controllerPluginAbiTag();

// What plugins exported before the ABI tag: `int biped_controller_plugin_abi_version()`, the
// project's interface version alone.
constexpr const char* kVersionNumberAbiSymbol = "biped_controller_plugin_abi_version";

using AbiTagFields = std::vector<std::pair<std::string, std::string>>;  // (field, value) in the tag's order

AbiTagFields abiTagFields(const std::string& tag) {
  AbiTagFields fields;
  std::istringstream in(tag);
  for (std::string item; std::getline(in, item, ';');) {
    const std::size_t equals = item.find('=');
    fields.emplace_back(item.substr(0, equals), equals == std::string::npos ? std::string() : item.substr(equals + 1));
  }
  return fields;
}

const std::string* fieldValue(const AbiTagFields& fields, const std::string& field) {
  for (const auto& [name, value] : fields)
    if (name == field) return &value;
  return nullptr;
}

// Refuses a plugin of the kind that exported a version number, and one whose ABI tag differs
// from this program's, naming what differs.
void checkAbiTag(void* library, const std::string& where) {
  const auto version_number = reinterpret_cast<int (*)()>(dlsym(library, kVersionNumberAbiSymbol));
  if (version_number && !dlsym(library, kControllerPluginAbiSymbol))
    throw PluginError(where + ": built for an older biped: it exports its plugin ABI version as a number (" +
                      std::to_string(version_number()) + ", '" + kVersionNumberAbiSymbol +
                      "'), this program expects an ABI tag ('" + kControllerPluginAbiSymbol +
                      "'); rebuild the plugin against this installation's headers");
  const auto plugin_tag = reinterpret_cast<ControllerPluginAbiFunction>(findSymbol(
      library, kControllerPluginAbiSymbol, where,
      "is it a biped controller plugin? Its source must expand BIPED_CONTROLLER_PLUGIN_ABI (controllers/plugin_api.hpp)"));
  const char* tag = plugin_tag();
  const std::string mismatch = controllerPluginAbiMismatch(tag ? tag : "", kProgramAbiTag.text);
  if (!mismatch.empty()) throw PluginError(where + ": " + mismatch + "; rebuild the plugin against this installation's headers");
}

// Opens the library into `library`, checks its ABI tag and registers what it registers into
// `scratch` (so that a failure leaves `registry` untouched), refusing names `registry` has.
void loadAndRegister(const std::string& absolute, const std::string& where, const ControllerRegistry& registry,
                     LibraryHandle& library, ControllerRegistry& scratch) {
  dlerror();
  library.open(dlopen(absolute.c_str(), RTLD_NOW | RTLD_LOCAL));
  if (!library.get()) {
    const char* error = dlerror();
    throw PluginError(where + ": cannot be loaded as a shared library: " + (error ? error : "unknown dlopen error"));
  }

  checkAbiTag(library.get(), where);

  const auto register_controllers = reinterpret_cast<ControllerPluginRegisterFunction>(
      findSymbol(library.get(), kControllerPluginRegisterSymbol, where,
                 "a plugin must define BIPED_CONTROLLER_PLUGIN_EXPORT void biped_register_controllers("
                 "biped::ControllerRegistry&)"));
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
}

std::string durationText(std::chrono::milliseconds duration) {
  return duration.count() % 1000 == 0 ? std::to_string(duration.count() / 1000) + " s"
                                      : std::to_string(duration.count()) + " ms";
}

// The whole load done first in a child process: a plugin whose load-time code (its global
// objects' constructors, __attribute__((constructor)), its registration) crashes, aborts, exits
// or hangs is refused, saying which, and this process never runs that code.
void probeInChildProcess(const std::string& absolute, const std::string& where, const ControllerRegistry& registry,
                         std::chrono::milliseconds timeout) {
  const ChildProcessOutcome probe = runInChildProcess(
      [&] {
        LibraryHandle library;
        ControllerRegistry scratch(registry.kind());
        try {
          loadAndRegister(absolute, where, registry, library, scratch);
        } catch (const PluginError& e) {
          return std::string(e.what());
        }
        return std::string();
      },
      timeout);
  const std::string load_time_code =
      "its load-time code (a global object's constructor, __attribute__((constructor)) or biped_register_controllers)";
  switch (probe.ending) {
    case ChildProcessOutcome::Ending::returned:
      if (!probe.report.empty()) throw PluginError(probe.report);
      return;
    case ChildProcessOutcome::Ending::crashed:
      throw PluginError(where + ": crashed with " + signalDescription(probe.signal) +
                        " while being loaded in a separate process, in " + load_time_code +
                        "; it was not loaded into this one. Fix or rebuild the plugin");
    case ChildProcessOutcome::Ending::exited:
      throw PluginError(where + ": ended the separate process loading it with exit status " +
                        std::to_string(probe.exit_status) + "; does " + load_time_code +
                        " call exit? It was not loaded into this one");
    case ChildProcessOutcome::Ending::timed_out:
      throw PluginError(where + ": did not finish loading within " + durationText(timeout) +
                        " in a separate process; does " + load_time_code + " hang? It was not loaded into this one");
    case ChildProcessOutcome::Ending::not_started:
      break;
  }
  throw PluginError(where + ": cannot be tried in a separate process before loading (" + probe.report +
                    "); not loaded");
}

}  // namespace

std::string controllerPluginAbiMismatch(const std::string& plugin_tag, const std::string& program_tag) {
  const AbiTagFields plugin = abiTagFields(plugin_tag), program = abiTagFields(program_tag);
  std::string differences;
  const auto add = [&differences](const std::string& difference) {
    differences += (differences.empty() ? "" : "; ") + difference;
  };
  for (const auto& [field, value] : program) {
    const std::string* plugin_value = fieldValue(plugin, field);
    if (!plugin_value)
      add("its ABI tag has no field '" + field + "' (this program's: " + value + ")");
    else if (*plugin_value != value)
      add("built with " + field + " " + *plugin_value + ", this program with " + value);
  }
  for (const auto& [field, value] : plugin)
    if (!fieldValue(program, field)) add("its ABI tag has a field this program does not know ('" + field + "' = " + value + ")");
  return differences;
}

std::vector<std::string> loadControllerPlugin(const std::string& path, ControllerRegistry& registry,
                                              std::chrono::milliseconds load_timeout) {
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
  probeInChildProcess(absolute, where, registry, load_timeout);

  LibraryHandle library;
  ControllerRegistry scratch(registry.kind());
  loadAndRegister(absolute, where, registry, library, scratch);
  std::vector<std::string> names;
  for (const auto& e : scratch.entries()) {
    registry.add(e);
    names.push_back(e.name);
  }
  library.keepLoaded();
  return names;
}

}  // namespace biped

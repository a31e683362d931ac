#include "controllers/plugin_loader.hpp"

#include "controllers/plugin_api.hpp"

#include <dlfcn.h>
#include <elf.h>
#include <fcntl.h>
#include <link.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstring>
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

// The ELF machine this program runs as (a plugin for another cannot load).
#if defined(__x86_64__)
constexpr std::uint16_t kNativeMachine = EM_X86_64;
#elif defined(__aarch64__)
constexpr std::uint16_t kNativeMachine = EM_AARCH64;
#elif defined(__i386__)
constexpr std::uint16_t kNativeMachine = EM_386;
#else
constexpr std::uint16_t kNativeMachine = EM_NONE;  // not checked
#endif

// Does [offset, offset + count * size) lie inside a file of `file_size` bytes (no overflow)?
bool inside(std::uint64_t offset, std::uint64_t count, std::uint64_t size, std::uint64_t file_size) {
  if (offset > file_size) return false;
  if (size != 0 && count > (file_size - offset) / size) return false;
  return true;
}

std::string range(std::uint64_t offset, std::uint64_t bytes) {
  return "bytes " + std::to_string(offset) + ".." + std::to_string(offset + bytes);
}

// dlopen maps the file and touches its headers and segments: a file cut short (a copy that did
// not finish, `head -c`) makes it read past the end of the mapping, and the process dies of
// SIGBUS inside dlopen. So check, before dlopen, that the file is a complete shared object of
// this machine: the ELF header, and that the program headers, every segment's file range, the
// section headers and every section's file range lie inside the file. Returns "" when it is,
// else why not.
std::string notACompleteSharedObject(const std::string& path) {
  using Ehdr = ElfW(Ehdr);
  using Phdr = ElfW(Phdr);
  using Shdr = ElfW(Shdr);
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return std::string("cannot be opened: ") + std::strerror(errno);
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) return std::string("cannot be read: ") + std::strerror(errno);
  if (!S_ISREG(st.st_mode)) return "not a regular file";
  const std::uint64_t size = static_cast<std::uint64_t>(st.st_size);
  auto readAt = [fd](std::uint64_t offset, void* into, std::size_t bytes) {
    std::size_t done = 0;
    while (done < bytes) {
      const ssize_t n = ::pread(fd, static_cast<char*>(into) + done, bytes - done, static_cast<off_t>(offset + done));
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) return false;
      done += static_cast<std::size_t>(n);
    }
    return true;
  };
  if (size == 0) return "the file is empty (0 bytes), not a shared library";
  unsigned char ident[EI_NIDENT] = {};
  if (size < SELFMAG || !readAt(0, ident, SELFMAG) || std::memcmp(ident, ELFMAG, SELFMAG) != 0)
    return "not an ELF file (it does not start with \\x7fELF; a text file or another format named like a library?)";
  if (size < sizeof(Ehdr))
    return "truncated: " + std::to_string(size) + " bytes, shorter than an ELF header (" + std::to_string(sizeof(Ehdr)) +
           " bytes); an incomplete copy? Copy or rebuild the plugin";
  Ehdr eh{};
  if (!readAt(0, &eh, sizeof eh)) return "cannot read its ELF header";
  const int native_class = sizeof(void*) == 8 ? ELFCLASS64 : ELFCLASS32;
  if (eh.e_ident[EI_CLASS] != native_class)
    return std::string("a ") + (eh.e_ident[EI_CLASS] == ELFCLASS32 ? "32-bit" : eh.e_ident[EI_CLASS] == ELFCLASS64 ? "64-bit" : "unknown-class") +
           " ELF file; this program is " + (native_class == ELFCLASS64 ? "64-bit" : "32-bit");
  const int native_data = __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__ ? ELFDATA2LSB : ELFDATA2MSB;
  if (eh.e_ident[EI_DATA] != native_data) return "an ELF file of the other byte order than this program's";
  if (eh.e_ident[EI_VERSION] != EV_CURRENT || eh.e_version != EV_CURRENT) return "an ELF file of an unknown version";
  if (eh.e_type != ET_DYN)
    return std::string("an ELF ") + (eh.e_type == ET_EXEC ? "executable" : eh.e_type == ET_REL ? "object file (.o)" : "file") +
           ", not a shared object; build the plugin as a shared library (CMake: add_library(NAME MODULE ...))";
  if (kNativeMachine != EM_NONE && eh.e_machine != kNativeMachine)
    return "built for another machine (ELF e_machine " + std::to_string(eh.e_machine) + ", this program's is " +
           std::to_string(kNativeMachine) + ")";
  const std::string cut = ", the file has " + std::to_string(size) +
                          " bytes: truncated (an incomplete copy?); copy or rebuild the plugin";
  if (eh.e_ehsize < sizeof(Ehdr)) return "a malformed ELF header (e_ehsize " + std::to_string(eh.e_ehsize) + ")";
  if (eh.e_phnum == 0) return "an ELF file without program headers: nothing to load";
  if (eh.e_phentsize != sizeof(Phdr)) return "malformed program headers (entry size " + std::to_string(eh.e_phentsize) + ")";
  if (!inside(eh.e_phoff, eh.e_phnum, eh.e_phentsize, size))
    return "its program headers lie at " + range(eh.e_phoff, std::uint64_t(eh.e_phnum) * eh.e_phentsize) + cut;
  if (eh.e_shoff != 0 || eh.e_shnum != 0) {
    if (eh.e_shnum != 0 && eh.e_shentsize != sizeof(Shdr))
      return "malformed section headers (entry size " + std::to_string(eh.e_shentsize) + ")";
    if (!inside(eh.e_shoff, eh.e_shnum, eh.e_shentsize, size))
      return "its section headers lie at " + range(eh.e_shoff, std::uint64_t(eh.e_shnum) * eh.e_shentsize) + cut;
  }
  std::vector<Phdr> ph(eh.e_phnum);
  if (!readAt(eh.e_phoff, ph.data(), ph.size() * sizeof(Phdr))) return "cannot read its program headers";
  bool dynamic = false;
  for (std::size_t i = 0; i < ph.size(); ++i) {
    if (ph[i].p_type == PT_DYNAMIC) dynamic = true;
    if (!inside(ph[i].p_offset, 1, ph[i].p_filesz, size))
      return "its segment " + std::to_string(i) + " lies at " + range(ph[i].p_offset, ph[i].p_filesz) + cut;
    if (ph[i].p_type == PT_LOAD && ph[i].p_filesz > ph[i].p_memsz)
      return "a malformed segment " + std::to_string(i) + " (more bytes in the file than in memory)";
  }
  if (!dynamic) return "an ELF file without a dynamic segment: not a shared library";
  std::vector<Shdr> sh(eh.e_shnum);
  if (!sh.empty() && !readAt(eh.e_shoff, sh.data(), sh.size() * sizeof(Shdr))) return "cannot read its section headers";
  for (std::size_t i = 0; i < sh.size(); ++i)
    if (sh[i].sh_type != SHT_NOBITS && sh[i].sh_type != SHT_NULL && !inside(sh[i].sh_offset, 1, sh[i].sh_size, size))
      return "its section " + std::to_string(i) + " lies at " + range(sh[i].sh_offset, sh[i].sh_size) + cut;
  return "";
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
  const std::string why = notACompleteSharedObject(path);
  if (!why.empty()) throw PluginError(where + ": cannot be loaded as a shared library: " + why);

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

#include "biped/support/data_directory.hpp"

#include <dlfcn.h>

#include <cstdlib>
#include <stdexcept>
#include <system_error>
#include <vector>

#ifndef BIPED_DATA_SUBDIR
#error "BIPED_DATA_SUBDIR (the data folder relative to the install prefix) must be defined by the build"
#endif

namespace biped {
namespace fs = std::filesystem;

namespace {

bool holdsData(const fs::path& dir) {
  std::error_code ec;
  return fs::is_directory(dir / "biped" / "robots", ec);
}

// The executable or shared object this function was linked into. dladdr names a shared object by
// the absolute path it was loaded from; for the main program it gives argv[0], which may be
// relative or a bare name found on PATH, so the kernel's /proc/self/exe is used instead.
fs::path containingBinary() {
  std::error_code ec;
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&containingBinary), &info) != 0 && info.dli_fname != nullptr) {
    const fs::path named(info.dli_fname);
    if (named.is_absolute()) {
      const fs::path canonical = fs::canonical(named, ec);
      if (!ec) return canonical;
    }
  }
  const fs::path self = fs::canonical("/proc/self/exe", ec);
  return ec ? fs::path() : self;
}

fs::path findDataDirectory() {
  std::error_code ec;
  if (const char* env = std::getenv("BIPED_DATA_DIR"); env != nullptr && *env != '\0') {
    if (!holdsData(env))
      throw std::runtime_error(std::string("BIPED_DATA_DIR='") + env +
                               "' does not hold biped's data (no biped/robots/ folder in it); set it to the installed "
                               "data folder (<prefix>/" BIPED_DATA_SUBDIR ") or unset it");
    return fs::canonical(env, ec);
  }
  const fs::path subdir(BIPED_DATA_SUBDIR);
  const fs::path binary = containingBinary();
  std::string looked;
  std::vector<fs::path> candidates;
  if (subdir.is_absolute()) {
    candidates.push_back(subdir);
  } else if (!binary.empty()) {
    fs::path dir = binary.parent_path();
    for (int level = 0; level < 4 && !dir.empty(); ++level, dir = dir.parent_path()) {
      candidates.push_back(dir / subdir);
      if (dir == dir.root_path()) break;
    }
  }
  for (const fs::path& c : candidates) {
    if (holdsData(c)) return fs::canonical(c, ec);
    looked += (looked.empty() ? "" : ", ") + c.string();
  }
  throw std::runtime_error("cannot find biped's data folder (robots, gains, scenarios) for " +
                           (binary.empty() ? std::string("this program") : binary.string()) + "; looked in " +
                           (looked.empty() ? std::string("no place") : looked) +
                           "; set BIPED_DATA_DIR to the folder that holds biped/robots/ (installed: <prefix>/" BIPED_DATA_SUBDIR
                           ", a build tree: the source tree)");
}

}  // namespace

const fs::path& dataDirectory() {
  static const fs::path dir = findDataDirectory();
  return dir;
}

std::string dataPath(const std::string& relative) { return (dataDirectory() / relative).string(); }

std::string dataRelativePath(const std::string& path) {
  const std::string root = dataDirectory().string() + "/";
  return path.rfind(root, 0) == 0 ? path.substr(root.size()) : path;
}

std::string shippedFileOr(const std::string& path) {
  if (path.empty() || fs::path(path).is_absolute()) return path;
  std::error_code ec;
  const fs::path shipped = dataDirectory() / path;
  return fs::exists(shipped, ec) ? shipped.string() : path;
}

}  // namespace biped

#include "biped/support/data_directory.hpp"

#include "biped/support/name_suggestion.hpp"

#include <dlfcn.h>

#include <algorithm>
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

namespace {

const char* folderOf(DataFileKind kind) {
  switch (kind) {
    case DataFileKind::Robot: return "biped/robots";
    case DataFileKind::Scenario: return "experiments/scenarios";
    case DataFileKind::Sweep: return "experiments/sweeps";
    case DataFileKind::GaitFile: return "gaits/periodic";
  }
  return "";
}

const char* nounOf(DataFileKind kind) {
  switch (kind) {
    case DataFileKind::Robot: return "robot";
    case DataFileKind::Scenario: return "scenario";
    case DataFileKind::Sweep: return "sweep";
    case DataFileKind::GaitFile: return "gait file";
  }
  return "";
}

// The shipped files of a kind by name (file stem), sorted: what a bare name may be.
std::vector<std::string> shippedNames(DataFileKind kind) {
  std::vector<std::string> names;
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(dataDirectory() / folderOf(kind), ec))
    if (e.path().extension() == ".toml" && e.path().stem().extension().empty()) names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

bool isFile(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec);
}

}  // namespace

std::optional<std::string> shippedFile(DataFileKind kind, const std::string& name_or_path) {
  const fs::path given(name_or_path);
  if (name_or_path.empty() || given.is_absolute()) return std::nullopt;
  if (const fs::path in_data = dataDirectory() / given; isFile(in_data)) return in_data.string();
  if (!given.has_parent_path() && given.extension() != ".toml")
    if (const fs::path named = dataDirectory() / folderOf(kind) / (name_or_path + ".toml"); isFile(named))
      return named.string();
  return std::nullopt;
}

std::string resolveDataFile(DataFileKind kind, const std::string& name_or_path) {
  if (name_or_path.empty()) throw std::invalid_argument(std::string("an empty ") + nounOf(kind) + " name");
  // Whatever is there, a FIFO or a device too: the file readers refuse those, saying what they are.
  std::error_code ec;
  if (fs::exists(name_or_path, ec)) return name_or_path;
  if (const std::optional<std::string> shipped = shippedFile(kind, name_or_path)) return *shipped;
  std::string looked = fs::absolute(name_or_path, ec).string();
  if (fs::path(name_or_path).is_relative()) looked += ", " + (dataDirectory() / name_or_path).string();
  const std::vector<std::string> names = shippedNames(kind);
  throw std::invalid_argument("no " + std::string(nounOf(kind)) + " '" + name_or_path + "' (looked for " + looked +
                              "); give a file, a path under the data folder, or the name of a shipped " + nounOf(kind) +
                              ": " + (names.empty() ? std::string("none shipped") : validNamesText(name_or_path, names)));
}

}  // namespace biped

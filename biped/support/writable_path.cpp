#include "biped/support/writable_path.hpp"

#include <unistd.h>

#include <filesystem>
#include <fstream>

namespace biped {

namespace {

// Writes and removes a probe file in `dir`; "" or the reason it cannot.
std::string probeWritable(const std::filesystem::path& dir) {
  const std::filesystem::path probe = dir / (".biped-write-probe-" + std::to_string(::getpid()));
  {
    std::ofstream out(probe, std::ios::binary | std::ios::trunc);
    if (!out || !(out << "probe") || !out.flush()) return "cannot write a file in " + dir.string();
  }
  std::error_code ec;
  std::filesystem::remove(probe, ec);
  return "";
}

}  // namespace

void requireWritableDirectory(const std::string& path, const std::string& what) {
  namespace fs = std::filesystem;
  const auto fail = [&](const std::string& why) { return OutputPathError(what + ": cannot write in '" + path + "': " + why); };
  // An empty path would be the current directory to the check and nothing to the writers.
  if (path.empty()) throw OutputPathError(what + ": the path is empty; give a directory (\".\" for this one)");
  // The directory itself, or the nearest ancestor that exists (the run creates the rest): a
  // directory, and a file can be written in it.
  fs::path at = fs::path(path).lexically_normal();
  if (at.empty()) at = ".";
  std::error_code ec;
  while (!fs::exists(at, ec)) {
    if (ec && ec != std::errc::no_such_file_or_directory) throw fail(ec.message());
    if (!at.has_parent_path() || at.parent_path() == at) {
      at = ".";
      break;
    }
    at = at.parent_path();
  }
  if (!fs::is_directory(at, ec)) throw fail("'" + at.string() + "' is not a directory");
  if (const std::string why = probeWritable(at); !why.empty()) throw fail(why);
}

}  // namespace biped

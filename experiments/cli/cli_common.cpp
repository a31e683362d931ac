#include "experiments/cli/cli_common.hpp"

#include <unistd.h>

#include <filesystem>
#include <fstream>

namespace biped {

CLI::Option* addJointVectorOption(CLI::App& app, const std::string& name, std::vector<double>& target,
                                  const std::string& description, double lo, double hi) {
  return app.add_option(name, target, description + " (comma-separated, one number per joint 0..n-1)")
      ->delimiter(',')
      ->expected(1, kMaxDof)
      ->check(numberIn(lo, hi));
}

CLI::Validator numberIn(double lo, double hi, LowerBound lower) {
  return CLI::Validator(
      [lo, hi, lower](std::string& value) -> std::string {
        try {
          requireNumber(value, "", "value", lo, hi, lower);
        } catch (const NumericInputError& e) {
          return e.what();
        }
        return "";
      },
      "NUMBER in " + rangeText(lo, hi, lower));
}

CLI::Validator integerIn(double lo, double hi) {
  return CLI::Validator(
      [lo, hi](std::string& value) -> std::string {
        try {
          requireInteger(value, "", "value", lo, hi);
        } catch (const NumericInputError& e) {
          return e.what();
        }
        return "";
      },
      "INTEGER in " + rangeText(lo, hi));
}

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

void requireWritableDirectory(const std::string& path, const std::string& option) {
  namespace fs = std::filesystem;
  // The directory itself, or the nearest ancestor that exists (the run creates the rest): a
  // directory, and a file can be written in it. Nothing is created here.
  fs::path at = fs::path(path).lexically_normal();
  if (at.empty()) at = ".";
  std::error_code ec;
  while (!fs::exists(at, ec)) {
    if (ec && ec != std::errc::no_such_file_or_directory)
      throw CLI::ValidationError(option, "cannot write in '" + path + "': " + ec.message());
    if (!at.has_parent_path() || at.parent_path() == at) {
      at = ".";
      break;
    }
    at = at.parent_path();
  }
  if (!fs::is_directory(at, ec))
    throw CLI::ValidationError(option, "cannot write in '" + path + "': '" + at.string() + "' is not a directory");
  if (const std::string why = probeWritable(at); !why.empty())
    throw CLI::ValidationError(option, "cannot write in '" + path + "': " + why);
}

void requireWritableFile(const std::string& path, const std::string& option) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw CLI::ValidationError(option, "'" + path + "' is a directory; give a file name");
  requireWritableDirectory(fs::path(path).has_parent_path() ? fs::path(path).parent_path().string() : ".", option);
}

VectorN toJointVector(const std::vector<double>& v, int dof, const std::string& option) {
  if (v.size() != static_cast<std::size_t>(dof))
    throw CLI::ValidationError(option + ": expected " + std::to_string(dof) + " values (joints 0.." +
                               std::to_string(dof - 1) + " of the robot), got " + std::to_string(v.size()));
  VectorN out(dof);
  for (int i = 0; i < dof; ++i) out[i] = v[i];
  return out;
}

}  // namespace biped

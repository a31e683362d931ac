// Whole-file reads for the loaders (robot, scenario, sweep, results) and the tests: one place
// that opens in binary mode (no newline translation, so a row's bytes are what was written).
// Only regular files are read (a FIFO would block, /dev/urandom never ends, /dev/zero is not a
// configuration), and only up to a size limit; a refusal names the path.
#pragma once

#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>

namespace biped {

// Configuration files (robot, scenario, sweep, gait, gains, design): at most 16 MiB.
constexpr std::size_t kMaxConfigurationFileBytes = std::size_t{16} << 20;
// Data files read back (results.jsonl, timeseries, summaries): at most 4 GiB.
constexpr std::size_t kMaxDataFileBytes = std::size_t{4} << 30;

// A path that exists but is not a regular file, or is larger than the limit.
class TextFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The file's bytes, or nothing when it does not exist or cannot be opened (callers say what the
// file was for). Throws TextFileError, naming the path, for a FIFO, device, directory or socket,
// and for a file above `max_bytes`.
std::optional<std::string> readTextFile(const std::string& path, std::size_t max_bytes = kMaxDataFileBytes);
// readTextFile with the configuration limit.
std::optional<std::string> readConfigurationFile(const std::string& path);

}  // namespace biped

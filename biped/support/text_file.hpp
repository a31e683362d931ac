// Whole-file reads for the loaders (robot, scenario, sweep, results) and the tests: one place
// that opens in binary mode (no newline translation, so a row's bytes are what was written).
#pragma once

#include <optional>
#include <string>

namespace biped {

// The file's bytes, or nothing when it cannot be opened (callers say what the file was for).
std::optional<std::string> readTextFile(const std::string& path);

}  // namespace biped

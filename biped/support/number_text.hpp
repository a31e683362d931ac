// The shortest text that reads back as the same double ("0.01", not "0.01000000000000000021"),
// for messages and for defaults written as text.
#pragma once

#include <charconv>
#include <string>

namespace biped {

inline std::string shortestText(double v) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, v);
  return std::string(buffer, result.ptr);
}

}  // namespace biped

// The shortest text that reads back as the same double ("0.01", not "0.01000000000000000021"),
// for messages and for defaults written as text.
#pragma once

#include <charconv>
#include <sstream>
#include <string>

namespace biped {

inline std::string shortestText(double v) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, v);
  return std::string(buffer, result.ptr);
}

// 17 significant digits ("0.29999999999999999"): the text the parameter echoes and constant
// expressions have always had (configurations and run ids depend on it).
inline std::string seventeenDigitText(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}

}  // namespace biped

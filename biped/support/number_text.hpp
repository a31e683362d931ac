// The shortest text that reads back as the same double ("0.3", not "0.29999999999999999";
// std::to_chars): the one way a number becomes text in messages, help texts, echoed
// configurations, run ids and files written for people. Data files with a fixed precision
// (timeseries.csv) say so where they are written.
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

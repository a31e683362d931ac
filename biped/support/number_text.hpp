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

// The most bytes one number of a CSV written with ten significant digits ("%.10g", precision 10)
// takes with its separator: "-1.234567891e-100" and a comma. The size guards of the gait CSV and
// of timeseries.csv bound a file by it before writing.
constexpr double kMaxCsvNumberBytes = 18.0;

}  // namespace biped

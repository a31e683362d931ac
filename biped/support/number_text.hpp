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

// v with ten significant digits exactly as "%.10g" writes it (std::to_chars is specified as
// printf), written at `out`, which has room for kDataTextBytes; returns the end. The data files'
// writers format millions of numbers: through a stream each one costs the locale's and the
// stream's machinery, several times the conversion itself.
constexpr int kDataTextBytes = 24;
inline char* writeDataText(char* out, double v) {
  return std::to_chars(out, out + kDataTextBytes, v, std::chars_format::general, 10).ptr;
}

}  // namespace biped

// One check for every number that comes from outside (command line, robot, scenario, sweep, gait
// and gains files): the text is a plain decimal number (no hex, nan or inf; an underflow to zero
// or a subnormal is a number), the value is finite and within a physically sensible range, and a
// refusal names where it came from (file, key or option), the value and the valid range.
#pragma once

#include "biped/support/number_text.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace biped {

class NumericInputError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

enum class LowerBound { Inclusive, Exclusive };

// "[lo, hi]", "(lo, hi]", ">= lo", "<= hi" or "any finite number"; bounds beyond +-1e299 are open.
// Numbers as shortestText (never a 300-digit 1.797...e308).
inline std::string rangeText(double lo, double hi, LowerBound lower = LowerBound::Inclusive);

// Parses a decimal number: [+-] digits [. digits] [(e|E) [+-] digits] (or .digits). Returns "" and
// sets `out`, or the reason it is refused: "is not a number" (empty, trailing text, hex such as
// 0x10, nan, inf) or "is too large (beyond +-1.7976931348623157e308)". An underflow (1e-400) reads
// as 0 or a subnormal, as the nearest double.
inline std::string parseDecimal(const std::string& text, double& out);

// `value` if finite and in range, else throws NumericInputError
//   "<where>: <key> = <value> is not finite; valid: <range>" or "... is out of range; valid: <range>"
// (`where`: the file or command, may be empty; `key`: the key or option as the user wrote it).
inline double requireFinite(double value, const std::string& where, const std::string& key, double lo, double hi,
                     LowerBound lower = LowerBound::Inclusive);
// Text: parseDecimal, then requireFinite; the message quotes the text as given.
inline double requireNumber(const std::string& text, const std::string& where, const std::string& key, double lo, double hi,
                     LowerBound lower = LowerBound::Inclusive);
// As requireNumber, and a whole number ("is not an integer").
inline double requireInteger(const std::string& text, const std::string& where, const std::string& key, double lo, double hi);

// Definitions (header-only: used by every library, no link order to get right).


namespace numeric_check_detail {

inline bool digit(char c) { return c >= '0' && c <= '9'; }

// [+-] (digits [. digits*] | . digits) [(e|E) [+-] digits]
inline bool decimalSyntax(const std::string& s) {
  std::size_t i = 0;
  const std::size_t n = s.size();
  if (i < n && (s[i] == '+' || s[i] == '-')) ++i;
  std::size_t mantissa_digits = 0;
  while (i < n && digit(s[i])) ++i, ++mantissa_digits;
  if (i < n && s[i] == '.') {
    ++i;
    while (i < n && digit(s[i])) ++i, ++mantissa_digits;
  }
  if (mantissa_digits == 0) return false;
  if (i < n && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    if (i < n && (s[i] == '+' || s[i] == '-')) ++i;
    std::size_t exponent_digits = 0;
    while (i < n && digit(s[i])) ++i, ++exponent_digits;
    if (exponent_digits == 0) return false;
  }
  return i == n;
}

inline std::string prefix(const std::string& where) { return where.empty() ? "" : where + ": "; }

}  // namespace numeric_check_detail

inline std::string rangeText(double lo, double hi, LowerBound lower) {
  const bool has_lo = lo > -1e299, has_hi = hi < 1e299;
  const bool open = lower == LowerBound::Exclusive;
  if (!has_lo && !has_hi) return "any finite number";
  if (has_lo && has_hi) return (open ? "(" : "[") + shortestText(lo) + ", " + shortestText(hi) + "]";
  if (has_lo) return (open ? "> " : ">= ") + shortestText(lo);
  return "<= " + shortestText(hi);
}

inline std::string parseDecimal(const std::string& text, double& out) {
  if (!numeric_check_detail::decimalSyntax(text)) return "is not a number";
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size()) return "is not a number";
  if (!std::isfinite(v) || (errno == ERANGE && std::fabs(v) > 1.0))
    return "is too large (beyond +-" + shortestText(1.7976931348623157e308) + ")";
  out = v;  // ERANGE with a tiny v: an underflow, the nearest double (0 or a subnormal)
  return "";
}

inline double requireFinite(double value, const std::string& where, const std::string& key, double lo, double hi,
                     LowerBound lower) {
  const std::string valid = "; valid: " + rangeText(lo, hi, lower);
  if (!std::isfinite(value)) throw NumericInputError(numeric_check_detail::prefix(where) + key + " = " + shortestText(value) + " is not finite" + valid);
  const bool below = lower == LowerBound::Exclusive ? !(value > lo) : value < lo;
  if (below || value > hi) throw NumericInputError(numeric_check_detail::prefix(where) + key + " = " + shortestText(value) + " is out of range" + valid);
  return value;
}

inline double requireNumber(const std::string& text, const std::string& where, const std::string& key, double lo, double hi,
                     LowerBound lower) {
  double v = 0.0;
  const std::string why = parseDecimal(text, v);
  const std::string valid = "; valid: " + rangeText(lo, hi, lower);
  if (!why.empty()) throw NumericInputError(numeric_check_detail::prefix(where) + key + " = '" + text + "' " + why + valid);
  const bool below = lower == LowerBound::Exclusive ? !(v > lo) : v < lo;
  if (below || v > hi) throw NumericInputError(numeric_check_detail::prefix(where) + key + " = " + text + " is out of range" + valid);
  return v;
}

inline double requireInteger(const std::string& text, const std::string& where, const std::string& key, double lo, double hi) {
  const double v = requireNumber(text, where, key, lo, hi);
  if (v != std::floor(v))
    throw NumericInputError(numeric_check_detail::prefix(where) + key + " = " + text + " is not an integer; valid: integer in " + rangeText(lo, hi));
  return v;
}

}  // namespace biped

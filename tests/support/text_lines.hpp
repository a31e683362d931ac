// Where a piece of text sits in a file's text, as the TOML readers report it: the line number
// (from 1), so that tests of their messages can say which line a refusal must name.
#pragma once

#include <algorithm>
#include <cstddef>
#include <stdexcept>
#include <string>

namespace biped::test {

// The line of the first character of the first occurrence of `pattern` in `text` that is not a
// newline (a pattern may start at the end of the line before), as text.
inline std::string lineOf(const std::string& text, const std::string& pattern) {
  const std::size_t at = text.find(pattern);
  if (at == std::string::npos) throw std::invalid_argument("lineOf: '" + pattern + "' is not in the text");
  const std::size_t first = text.find_first_not_of('\n', at);
  return std::to_string(1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(first), '\n'));
}

}  // namespace biped::test

// Output directories checked before a run spends its time: `--out` of simulate, reproduce and
// sweep, the Python module's out= and Run.write().
#pragma once

#include <stdexcept>
#include <string>

namespace biped {

// what(): "<what>: cannot write in '<path>': <why>".
class OutputPathError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// Throws OutputPathError naming `what` (the option or argument) unless `path` is a directory a file
// can be written in, or its nearest existing ancestor is (the run creates the rest). Creates
// nothing (a probe file is written and removed).
void requireWritableDirectory(const std::string& path, const std::string& what);

}  // namespace biped

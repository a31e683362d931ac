// Running a helper program (the plot and animation scripts, a probe for ffmpeg) through the
// shell: words quoted so that a path with spaces or quotes stays one word, and the exit status.
#pragma once

#include <string>
#include <vector>

namespace biped {

// `s` as one shell word: unchanged when it has only safe characters, else in single quotes.
std::string shellQuoted(const std::string& s);
// The words as one command line, each quoted as needed (also the "how to reproduce" line).
std::string shellCommand(const std::vector<std::string>& words);
// Exit status of a shell command, -1 when it did not exit normally.
int runShellCommand(const std::string& command);

}  // namespace biped

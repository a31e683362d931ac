// `biped` as a user runs it: a child process (BIPED_EXECUTABLE, the binary under test) with the
// given arguments through the shell, its stdout and stderr together, and its exit status.
#pragma once

#include <catch2/catch.hpp>

#include <sys/wait.h>

#include <cstdio>
#include <string>

namespace biped::test {

struct Outcome {
  int status = -1;     // exit status, -1 when it did not exit normally
  std::string output;  // stdout and stderr
};

inline Outcome runBiped(const std::string& arguments) {
  const std::string command = std::string(BIPED_EXECUTABLE) + " " + arguments + " 2>&1";
  Outcome o;
  FILE* pipe = popen(command.c_str(), "r");
  REQUIRE(pipe);
  char buffer[4096];
  while (std::fgets(buffer, sizeof buffer, pipe)) o.output += buffer;
  const int status = pclose(pipe);
  o.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return o;
}

}  // namespace biped::test

// Running a piece of work in a forked child process, so that a crash, an abort, an exit or a hang
// inside it ends the child and is reported here, instead of taking this process (a sweep, the
// Python interpreter) down with it.
//
// What it is for: code this program cannot vouch for that runs on first contact, such as a
// plugin's load-time constructors and registration. The child is a copy of this process made by
// fork(); it runs `work`, sends back the text `work` returns through a pipe and ends with
// _exit (no atexit handlers, no flush of this process's buffers). In the child the crash signals
// have their default action (a sanitizer's handlers would turn a crash into an exit) and
// standard output goes to /dev/null (the work runs again here if the probe passes; its output
// would appear twice).
#pragma once

#include <chrono>
#include <functional>
#include <string>

namespace biped {

struct ChildProcessOutcome {
  enum class Ending {
    returned,   // work returned; `report` is what it returned
    crashed,    // ended by a signal (`signal`)
    exited,     // ended by exit() or _exit() inside work, with `exit_status`
    timed_out,  // still running at the deadline; killed
    not_started // fork or pipe failed; `report` says why
  };
  Ending ending = Ending::not_started;
  std::string report;
  int signal = 0;
  int exit_status = 0;
};

// Runs `work` in a child process and waits for it at most `timeout`.
ChildProcessOutcome runInChildProcess(const std::function<std::string()>& work, std::chrono::milliseconds timeout);

// "signal 11 (SIGSEGV, segmentation fault)".
std::string signalDescription(int signal);

}  // namespace biped

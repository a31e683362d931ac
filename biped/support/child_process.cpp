#include "biped/support/child_process.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace biped {

namespace {

// Signals that end a process with a crash; their handlers are reset to the default in the child.
constexpr int kCrashSignals[] = {SIGSEGV, SIGBUS, SIGABRT, SIGFPE, SIGILL, SIGTRAP, SIGSYS};

// What a child may report: a message, not a data channel.
constexpr std::size_t kMaximumReportBytes = 64 * 1024;
constexpr char kReturnedMark = 'R';

void writeAll(int fd, const std::string& text) {
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;
    done += static_cast<std::size_t>(n);
  }
}

[[noreturn]] void runChild(const std::function<std::string()>& work, int report_fd) {
  for (const int s : kCrashSignals) ::signal(s, SIG_DFL);
  sigset_t none;  // no signal blocked: a parent thread's mask is not the child's business
  sigemptyset(&none);
  ::sigprocmask(SIG_SETMASK, &none, nullptr);
  if (const int null = ::open("/dev/null", O_WRONLY); null >= 0) {
    ::dup2(null, STDOUT_FILENO);
    ::close(null);
  }
  std::string report;
  try {
    report = work();
  } catch (const std::exception& e) {
    report = std::string("an exception escaped: ") + e.what();
  } catch (...) {
    report = "an exception that is not a std::exception escaped";
  }
  // The mark says the work returned: a child that calls exit(0) inside it sends nothing.
  writeAll(report_fd, kReturnedMark + report.substr(0, kMaximumReportBytes));
  ::close(report_fd);
  ::_exit(0);
}

int millisecondsUntil(std::chrono::steady_clock::time_point deadline) {
  const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
  return left.count() < 0 ? 0 : static_cast<int>(std::min<long long>(left.count(), 1000000));
}

}  // namespace

std::string signalDescription(int signal) {
  const char* abbreviation = ::sigabbrev_np(signal);
  const char* description = ::sigdescr_np(signal);
  std::string text = "signal " + std::to_string(signal);
  if (abbreviation) text += std::string(" (SIG") + abbreviation + (description ? std::string(", ") + description : "") + ")";
  return text;
}

ChildProcessOutcome runInChildProcess(const std::function<std::string()>& work, std::chrono::milliseconds timeout) {
  ChildProcessOutcome outcome;
  int channel[2];
  if (::pipe2(channel, O_CLOEXEC) != 0) {
    outcome.report = std::string("cannot create a pipe: ") + std::strerror(errno);
    return outcome;
  }
  const pid_t child = ::fork();
  if (child < 0) {
    outcome.report = std::string("cannot start a process: ") + std::strerror(errno);
    ::close(channel[0]);
    ::close(channel[1]);
    return outcome;
  }
  if (child == 0) {
    ::close(channel[0]);
    runChild(work, channel[1]);
  }
  ::close(channel[1]);

  const auto deadline = std::chrono::steady_clock::now() + timeout;
  bool timed_out = false;
  char buffer[4096];
  for (;;) {
    pollfd readable{channel[0], POLLIN, 0};
    const int ready = ::poll(&readable, 1, millisecondsUntil(deadline));
    if (ready < 0 && errno == EINTR) continue;
    if (ready == 0) {
      timed_out = true;
      break;
    }
    const ssize_t n = ::read(channel[0], buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;  // the child closed its end: it ended or is ending
    if (outcome.report.size() <= kMaximumReportBytes) outcome.report.append(buffer, static_cast<std::size_t>(n));
  }
  ::close(channel[0]);
  if (timed_out) ::kill(child, SIGKILL);

  int status = 0;
  while (::waitpid(child, &status, 0) < 0 && errno == EINTR) {
  }
  if (timed_out) {
    outcome.ending = ChildProcessOutcome::Ending::timed_out;
  } else if (WIFSIGNALED(status)) {
    outcome.ending = ChildProcessOutcome::Ending::crashed;
    outcome.signal = WTERMSIG(status);
  } else if (WEXITSTATUS(status) != 0 || outcome.report.empty() || outcome.report[0] != kReturnedMark) {
    outcome.ending = ChildProcessOutcome::Ending::exited;
    outcome.exit_status = WEXITSTATUS(status);
    outcome.report.clear();
  } else {
    outcome.ending = ChildProcessOutcome::Ending::returned;
    outcome.report.erase(0, 1);
  }
  return outcome;
}

}  // namespace biped

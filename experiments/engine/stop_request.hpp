// Ending runs early from outside them: SIGINT (Ctrl-C) and SIGTERM (a cluster's scheduler, `kill`).
//
// A StopRequest is a flag a signal handler may set. `biped simulate` hands one to its run
// (SimulationSettings::stop_request): the run then ends at its next control sample as it does at
// max_wall_time, with status interrupted, and its partial results are written as usual. A sweep
// checks one between runs: it takes no new run and lets the running ones finish.
#pragma once

#include <atomic>

namespace biped {

class StopRequest {
 public:
  // Async-signal-safe (a lock-free atomic store).
  void request(int signal) noexcept { signal_.store(signal, std::memory_order_relaxed); }
  // The signal that asked for the stop; 0 while none did.
  int signal() const noexcept { return signal_.load(std::memory_order_relaxed); }
  bool requested() const noexcept { return signal() != 0; }

 private:
  std::atomic<int> signal_{0};
  static_assert(std::atomic<int>::is_always_lock_free);
};

// While alive, SIGINT and SIGTERM (or SIGINT alone: `sigint_only`, for the Python interpreter,
// whose SIGTERM is its own) set `request` instead of ending the process; the previous handlers
// are restored after. SA_RESETHAND: a second signal takes the previous way (for a user who means
// it; the writers are atomic, so it leaves complete old or new files). One at a time in a process.
class StopOnSignals {
 public:
  explicit StopOnSignals(StopRequest& request, bool sigint_only = false);
  ~StopOnSignals();
  StopOnSignals(const StopOnSignals&) = delete;
  StopOnSignals& operator=(const StopOnSignals&) = delete;

 private:
  bool sigint_only_;
};

// "SIGINT", "SIGTERM" (a stop signal's name for messages).
const char* stopSignalName(int signal);

}  // namespace biped

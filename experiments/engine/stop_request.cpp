#include "experiments/engine/stop_request.hpp"

#include <csignal>
#include <stdexcept>

namespace biped {

namespace {

std::atomic<StopRequest*> g_request{nullptr};
struct sigaction g_previous_int {}, g_previous_term {};

extern "C" void onStopSignal(int signal) {
  if (StopRequest* request = g_request.load()) request->request(signal);
}

}  // namespace

StopOnSignals::StopOnSignals(StopRequest& request, bool sigint_only) : sigint_only_(sigint_only) {
  StopRequest* none = nullptr;
  if (!g_request.compare_exchange_strong(none, &request))
    throw std::logic_error("StopOnSignals: another one is active in this process");
  struct sigaction action {};
  action.sa_handler = onStopSignal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESETHAND | SA_RESTART;
  sigaction(SIGINT, &action, &g_previous_int);
  if (!sigint_only_) sigaction(SIGTERM, &action, &g_previous_term);
}

StopOnSignals::~StopOnSignals() {
  sigaction(SIGINT, &g_previous_int, nullptr);
  if (!sigint_only_) sigaction(SIGTERM, &g_previous_term, nullptr);
  g_request.store(nullptr);
}

const char* stopSignalName(int signal) {
  return signal == SIGTERM ? "SIGTERM" : signal == SIGINT ? "SIGINT" : "a signal";
}

}  // namespace biped

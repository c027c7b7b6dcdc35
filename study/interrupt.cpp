#include "interrupt.hpp"

#include <unistd.h>

#include <atomic>

namespace bridgemc::study {

namespace {

std::atomic<int> g_signal{0};
int g_guards =
    0;  // SignalGuards alive: the outermost installs the handlers (one thread makes them)

extern "C" void OnSignal(int sig) {
  if (g_signal.exchange(sig) != 0) _exit(128 + sig);  // a second signal: leave now
}

}  // namespace

SignalGuard::SignalGuard() {
  if (g_guards++ > 0) return;  // within an outer guard: its flag, which may be set already
  g_signal = 0;
  struct sigaction sa {};
  sa.sa_handler = OnSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, &old_int_);
  sigaction(SIGTERM, &sa, &old_term_);
}

SignalGuard::~SignalGuard() {
  if (--g_guards > 0) return;
  sigaction(SIGINT, &old_int_, nullptr);
  sigaction(SIGTERM, &old_term_, nullptr);
}

int PendingSignal() { return g_signal.load(std::memory_order_relaxed); }

std::string SignalReason(int sig) { return "stopped by signal " + std::to_string(sig); }

}  // namespace bridgemc::study

// SIGINT and SIGTERM during a run: the first asks the run to stop taking new samples (what is
// finished is committed and the study marked interrupted), a second ends the process at once.
// One flag per process, read by every thread that takes work.
#pragma once

#include <csignal>
#include <string>

namespace bridgemc::study {

// Installs the handlers for its lifetime (and clears the flag); restores the old ones after. A
// guard made while another lives (a run inside the service's guard, which covers validation
// and planning too) changes nothing: a signal that came before the run began is still seen.
class SignalGuard {
 public:
  SignalGuard();
  ~SignalGuard();
  SignalGuard(const SignalGuard&) = delete;
  SignalGuard& operator=(const SignalGuard&) = delete;

 private:
  struct sigaction old_int_ {
  }, old_term_{};
};

// The signal that asked the run to stop, 0 while none has.
int PendingSignal();
// The study's last_error for a run a signal stopped: "stopped by signal N".
std::string SignalReason(int sig);

}  // namespace bridgemc::study

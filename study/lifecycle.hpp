// The lifecycle of a study, as a state machine. The state lives in studies.state (one typed enum,
// storage/study_state.hpp); the process that runs a study holds an exclusive lock (run_lock.hpp)
// for as long as it runs. On MPI ranks that process is rank 0, the only one that opens the file
// (cluster_runner.hpp); the states and their moves are the same, made by the same code
// (study_service.cpp, ConcludeRun in study_runner.hpp).
//
//              study run                          every needed sample stored
//   pending ---------------> running ---------------------------------------> complete
//                             |    ^
//      SIGINT / SIGTERM,      |    |  study resume (the lock is free)
//      a storage error        v    |
//                          interrupted
//
// A process that dies without a word (kill -9, power loss) leaves the file saying "running"
// with nobody holding the lock: that state is "running, stale", which behaves as interrupted
// (`study status` says so, `study resume` takes it up). While the lock is held, `study run` and
// `study resume` are refused; `study status` and `study report` only read and work at any time.
// `study resume` on a complete study does nothing and says so.
#pragma once

#include <string>

#include "study_state.hpp"

namespace bridgemc::study {

using storage::StudyState;

// What a user sees: the stored state, corrected by whether anybody holds the lock.
inline std::string DisplayedState(StudyState stored, bool lock_held) {
  if (stored == StudyState::kRunning && !lock_held)
    return "interrupted (stale: its process ended without closing it)";
  if (stored != StudyState::kRunning && lock_held) return "running";
  return storage::StateName(stored);
}

}  // namespace bridgemc::study

// How a study command ends, in one list with its exit code: the study service's result, a run's
// report (study_runner.hpp) and the program's exit codes (study/cli/cli_common.hpp) are this
// one enum and this one table (README, "Exit codes").
//
// Invariants:
//  1. every outcome has exactly one exit code, here, and the program exits with ExitCodeOf();
//  2. the codes mean the same in every command: 0 done (or nothing to do), 1 a run or a rank
//     failed, 2 bad input (nothing written), 3 a file that cannot be read, written or trusted,
//     4 a study another process runs, 130 interrupted by SIGINT or SIGTERM (resumable).
#pragma once

namespace bridgemc::study {

enum class Outcome {
  kComplete,     // every needed sample is stored
  kNothingToDo,  // resume of a complete study
  kInterrupted,  // SIGINT or SIGTERM; resumable
  kBadInput,     // the study or the command
  kFileError,    // the study file (or an output) cannot be read, written or trusted
  kHeld,         // another process runs this study
  kWorkerFault,  // on MPI: a rank was lost or sent what was refused; resumable
  kFailed,       // a run failed (simulate, replay)
};

struct OutcomeCode {
  Outcome outcome;
  int exit_code;
};

inline constexpr OutcomeCode kOutcomeCodes[] = {
    {Outcome::kComplete, 0},    {Outcome::kNothingToDo, 0}, {Outcome::kInterrupted, 130},
    {Outcome::kBadInput, 2},    {Outcome::kFileError, 3},   {Outcome::kHeld, 4},
    {Outcome::kWorkerFault, 1}, {Outcome::kFailed, 1},
};

// Invariant 1.
constexpr int ExitCodeOf(Outcome o) {
  for (const OutcomeCode& c : kOutcomeCodes)
    if (c.outcome == o) return c.exit_code;
  return 1;
}

}  // namespace bridgemc::study

// What a study run is given (RunOptions) and what it reports (RunReport): shared by every way a
// study runs (one process, study_runner.hpp; MPI ranks, cluster_runner.hpp) and the service.
#pragma once

#include <functional>
#include <ostream>
#include <string>

#include "bridgemc/run_summary.hpp"
#include "outcome.hpp"
#include "study_config.hpp"

namespace bridgemc::study {

struct RunOptions {
  // Worker threads (OpenMP).
  int threads = 1;
  // Samples of one cell run in lockstep (1..kMaxBatch): a matter of speed only.
  int batch = kDefaultBatch;
  // Draw a progress bar (a terminal) instead of plain progress lines.
  bool tty = false;
  // Where progress and the final line go.
  std::ostream* out = nullptr;
  // For messages: how to resume.
  std::string resume_command;
  // Tests only (fault injection, as fmt's tests inject failures): called with every finished
  // run before it becomes a record, and may turn it into a failure. Empty in the program.
  std::function<void(const Cell& cell, int sample, RunSummary* run)> inject;
};

struct RunReport {
  // kComplete, kInterrupted, kFileError (the file could not be written) or kWorkerFault (a study
  // on MPI lost a rank or had a record refused: cluster_runner.hpp); outcome.hpp.
  Outcome outcome = Outcome::kComplete;
  std::string message;             // for the user
  long samples_run = 0;            // samples made by this run
  double wall_s = 0;               // the parallel phase
  double sims_per_s = 0;           // samples_run / wall_s
  bool storage_condition = false;  // the storage error was a full disk, a read-only file or I/O
};

}  // namespace bridgemc::study

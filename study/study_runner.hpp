// Runs a study (new or resumed) to completion or interruption: plans the samples the file does
// not hold yet, runs them in parallel, hands them to the writer, and moves the study through its
// lifecycle (lifecycle.hpp). The caller holds the run lock.
#pragma once

#include <ostream>
#include <string>

#include "study_config.hpp"
#include "study_store.hpp"

namespace bridgemc::study {

struct RunOptions {
  // Worker threads (OpenMP).
  int threads = 1;
  // Draw a progress bar (a terminal) instead of plain progress lines.
  bool tty = false;
  // Where progress and the final line go.
  std::ostream* out = nullptr;
  // For messages: how to resume.
  std::string resume_command;
};

struct RunReport {
  enum Outcome { kComplete, kInterrupted, kStorageError } outcome = kComplete;
  std::string message;             // for the user
  long samples_run = 0;            // samples made by this run
  double wall_s = 0;               // the parallel phase
  double sims_per_s = 0;           // samples_run / wall_s
  bool storage_condition = false;  // the storage error was a full disk, a read-only file or I/O
};

RunReport RunStudy(storage::StudyStore& store, const StudyConfig& config,
                   const RunOptions& options);

// Recomputes cell_point_stats from the samples in the file.
void UpdateStatistics(storage::StudyStore& store);

// Cells and points of a new study file.
storage::NewStudy DescribeNewStudy(const StudyConfig& config, const std::string& config_json);

}  // namespace bridgemc::study

// The life of one `study run` or `study resume`, in one place: resolve the file's path, validate
// and plan (an invalid study writes nothing), take the file's lock, create or open and check the
// file, mark it running, run, and mark its final state. The command line only parses arguments
// and maps the Outcome to an exit code; the MPI runner reuses the same steps.
//
// Rules kept here: a new study is never made over one of its inputs or a companion of another
// file (storage/study_file.hpp); `study resume` refuses (kFileError) every file that `study
// verify` rejects, complete or not, and verifies a file of an older version as it is, before it
// is migrated; a signal (SIGINT, SIGTERM) from the service's start on is caught, and one that
// comes before the study starts ends it as kInterrupted with nothing written.
#pragma once

#include <functional>
#include <ostream>
#include <string>
#include <vector>

#include "study_runner.hpp"

namespace bridgemc::study {

struct ServiceResult {
  Outcome outcome = Outcome::kComplete;
  std::string message;                // for the user: the result, or what went wrong
  std::vector<std::string> warnings;  // legal but suspicious settings
  RunReport report;
};

struct ServiceOptions {
  int threads = 1;
  int batch = kDefaultBatch;    // samples in lockstep
  bool tty = false;             // progress bar on a terminal
  std::ostream* out = nullptr;  // progress
  // Printed as they are found, before the run starts (may be null).
  void (*on_warnings)(const std::vector<std::string>&) = nullptr;
  // What runs the samples once the file is open, locked and marked running: RunStudy (one
  // process) when empty, RunStudyOnRanks on MPI (cluster_runner.hpp).
  std::function<RunReport(storage::StudyStore&, const StudyConfig&, const StudyPlan&,
                          const RunOptions&)>
      run;
};

// `study run STUDY.json --db FILE [--replace]`.
ServiceResult RunNewStudy(const std::string& study_file, const std::string& db, bool replace,
                          const ServiceOptions& options);
// `study resume --db FILE`.
ServiceResult ResumeStudy(const std::string& db, const ServiceOptions& options);

}  // namespace bridgemc::study

// Writing a study file: its lifecycle (study/lifecycle.hpp has the state machine), its samples
// with their packed results in one transaction a batch, and its statistics. The only writer of
// samples: the run lock (study/run_lock.hpp) makes its connection the file's only one that writes.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "sample_record.hpp"
#include "study_context.hpp"
#include "study_reader.hpp"
#include "study_rows.hpp"
#include "study_state.hpp"

namespace bridgemc::storage {

class StudyWriter {
 public:
  StudyWriter(StudyContext& context, StudyReader& reader);
  ~StudyWriter();

  // Lifecycle writes.
  void MarkRunning(long pid, const std::string& host);
  void MarkState(StudyState state, const std::string& error = "");

  // One transaction: the samples (skipping any already stored), the stop decisions (deleting
  // samples a stopped cell does not use), a line in the commit log, and, if given, the study's
  // new state (MarkState's change in the same transaction: one fsync where time is short).
  struct StateChange {
    StudyState state;
    std::string error;
  };
  void CommitBatch(const std::vector<SampleRecord>& samples, const std::vector<StopDecision>& stops,
                   const StateChange* change = nullptr);
  // Replaces cell_effect_stats in one transaction: all of it, or (`cells`) those cells' rows.
  void ReplaceStatistics(const std::vector<StatsRow>& rows,
                         const std::vector<int>* cells = nullptr);

 private:
  // The statements of CommitBatch, prepared once (the results' insert has 2 + 5 K parameters).
  struct Statements;
  Statements& Prepared();
  StudyContext& c_;
  StudyReader& reader_;
  std::unique_ptr<Statements> statements_;  // finalized before the connection closes
};

// The current time, UTC, ISO 8601 ("2026-12-13T16:45:44Z").
std::string UtcNow();

}  // namespace bridgemc::storage

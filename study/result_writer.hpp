// The one writer of a study: takes finished samples from any number of producers (the worker
// threads now; workers on other machines later, through the same Submit), applies the stopping
// rule, and commits them to the study file in batched transactions.
//
// Invariants: a sample is committed with all its points or not at all; a cell's stop decision is
// committed in the same transaction as the samples that triggered it; after a storage error
// nothing more is written and failed() says why, the committed samples stay as they are; a
// malformed record (a cell or index that does not exist, the wrong number of points) fails the
// study cleanly and writes nothing of its batch; nothing escapes the writer thread. The queue is
// bounded (kQueueCapacity records): a producer faster than the file waits in Submit, so memory
// stays bounded however many ranks send (their sends then wait in MPI: back-pressure).
#pragma once

#include <atomic>
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "cell_stopper.hpp"
#include "sample_record.hpp"
#include "study_config.hpp"
#include "study_store.hpp"

namespace bridgemc::study {

class ResultWriter {
 public:
  // stoppers: one per cell (by cell index), already fed with the samples the file holds.
  // on_tick: called from the writer thread a few times a second with the samples submitted
  // and the samples the stopping rule is expected to spare (the cells' budgets less what they
  // are expected to use: CellStopper::Expected; 0 without a rule), for the progress shown.
  ResultWriter(storage::StudyStore& store, const WriterConfig& config,
               std::vector<CellStopper> stoppers, std::function<void(long, long)> on_tick);
  ~ResultWriter();

  void Start();
  // Records held before Submit waits: 64 commits' worth at the default batch, ~12 MB at 60
  // effects (2.9 kB a record); twice writer.batch_samples when that is larger.
  static constexpr std::size_t kQueueCapacity = 4096;

  // Thread-safe; a sample of a cell that no longer needs it is dropped. Waits while the queue is
  // full; after a storage error it returns at once (nothing more is written).
  void Submit(storage::SampleRecord record);
  // Whether sample `index` of `cell` is still wanted (lock-free, for producers).
  bool Needed(int cell, int index) const;
  // Commits what is left and joins the thread. With `change`, the last transaction also moves
  // the study to that state (one commit, for a run that must be marked quickly: under mpirun
  // SIGKILL follows SIGTERM by one second); it is committed even if no record is left.
  void Finish(const storage::StudyWriter::StateChange* change = nullptr);

  bool failed() const { return failed_.load(); }
  const std::string& error() const { return error_; }  // valid once failed() and Finish()
  bool disk_full_or_read_only() const { return storage_condition_; }
  long submitted() const { return submitted_.load(); }
  // The cells whose statistics this writer wrote as they closed (valid once Finish()): the end
  // of the run computes the others' (cell_statistics.hpp).
  std::vector<int> cells_with_statistics() const;

 private:
  void Loop();
  void CommitPending(std::vector<storage::SampleRecord>* batch,
                     const storage::StudyWriter::StateChange* change = nullptr);
  // The statistics of the cells the last commit closed, so that daf_stats shows a cell while
  // the study runs (a failure here is the file's, like a commit's).
  void WriteClosedCells(const std::vector<int>& touched);

  storage::StudyStore& store_;
  WriterConfig config_;
  std::vector<CellStopper> stoppers_;           // writer thread only
  std::vector<char> closed_;                    // per cell: closed (stopped or budget full)
  std::vector<char> written_;                   // per cell: its statistics written by this run
  std::unique_ptr<std::atomic<int>[]> n_used_;  // per cell: -1 open, else n_used
  std::function<void(long, long)> on_tick_;

  std::mutex mutex_;
  std::condition_variable cv_;
  std::condition_variable space_cv_;  // the queue has room again
  std::size_t capacity_;
  std::vector<storage::SampleRecord> queue_;
  bool finishing_ = false;
  std::optional<storage::StudyWriter::StateChange> change_;  // for the last commit
  std::thread thread_;

  std::atomic<bool> failed_{false};
  bool storage_condition_ = false;
  std::string error_;
  std::atomic<long> submitted_{0};
};

}  // namespace bridgemc::study

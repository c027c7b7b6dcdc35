// One batch of a study's samples, from their counters to their records, and the order in which a
// study's samples are handed out. Every way a study runs shares these (one process:
// study_runner.cpp; the ranks of a study on MPI: cluster_runner.cpp), so a sample's numbers are
// the same whichever thread, rank or batch runs it.
//
// Invariants: a record is a function of (configuration, cell, sample index) alone: its road and
// its drawn parameters come from Philox by that counter, and its run from a batch whose other
// lanes do not touch its bits (crossing.hpp). The work is enumerated as batches of one cell in
// the order (batch b, cell c), so that every cell's statistics grow together; on the fly, never
// held as a list (a study of 10^6 samples keeps 4 bytes per stored sample: its index).
#pragma once

#include <atomic>
#include <functional>
#include <vector>

#include "cell_stopper.hpp"
#include "progress_display.hpp"
#include "result_writer.hpp"
#include "run_options.hpp"
#include "sample_record.hpp"
#include "study_plan.hpp"

namespace bridgemc::study {

// Samples of one cell to run in lockstep (at most the batch, ascending).
struct WorkItem {
  int cell = 0;
  std::vector<int> samples;
};

struct PreparedSample;  // a sample's drawn vehicles and speed (sample_worker.cpp)

// The engine side of one thread: its workspace and its batch's roads and runs.
class SampleWorker {
 public:
  using Inject = std::function<void(const Cell& cell, int sample, RunSummary* run)>;
  // inject: tests only (RunOptions::inject); may be empty.
  SampleWorker(const StudyConfig& config, const StudyPlan& plan, int batch, Inject inject = {});
  ~SampleWorker();
  // Runs the samples of `item` and appends one record each, in the item's order. Never throws:
  // an exception of the engine becomes each of the batch's samples' failure, with its reason.
  void Run(const WorkItem& item, std::vector<storage::SampleRecord>* out);

 private:
  const StudyConfig& config_;
  const StudyPlan& plan_;
  Inject inject_;
  RunWorkspace ws_;
  std::vector<RoadSample> roads_;
  std::vector<RunSummary> runs_;
  std::vector<PreparedSample> prepared_;
};

// What a study file still needs: the samples it holds run through the stopping rule, per cell.
struct Remaining {
  std::vector<CellStopper> stoppers;   // by cell index, fed with the stored samples
  std::vector<std::vector<int>> have;  // by cell index: the stored sample indices, ascending
  long needed = 0;                     // samples still to run
  long done_before = 0;                // samples in the file before this run
};
// Reads the file one cell at a time (StudyReader::ForEachCellSamples).
Remaining ReadRemaining(storage::StudyStore& store, const StudyConfig& config,
                        const StudyPlan& plan);

// The batches of a study in the order (b, c), skipping what the file holds and what a stopped
// cell no longer needs. Thread-safe.
class WorkQueue {
 public:
  using Needed = std::function<bool(int cell, int index)>;
  WorkQueue(const StudyConfig& config, const std::vector<Cell>& cells,
            const std::vector<std::vector<int>>& have, int batch);
  // The next batch with a sample still needed (`needed` asked for each one the file lacks);
  // false once the study has none left.
  bool Next(const Needed& needed, WorkItem* item);

 private:
  const std::vector<Cell>& cells_;
  const std::vector<std::vector<int>>& have_;
  std::vector<int> budget_;
  int batch_;
  long ntasks_;
  std::atomic<long> next_{0};
};

// The writer's side of a run, the same for every way a study runs: what the file still needs,
// the progress line, the writer (started) and the work left.
struct RunParts {
  RunParts(storage::StudyStore& store, const StudyConfig& config, const StudyPlan& plan,
           const RunOptions& options);
  Remaining remaining;
  ProgressDisplay progress;
  ResultWriter writer;
  WorkQueue work;
  // Whether sample `index` of `cell` is still wanted (the writer's stopping decisions).
  WorkQueue::Needed needed;
};

// A compute thread: takes batches from parts.work until none is left or `stop()`, runs them and
// hands their records to the writer.
void Compute(const StudyConfig& config, const StudyPlan& plan, const RunOptions& options,
             RunParts& parts, const std::function<bool()>& stop);

// One sample of a study run alone, as the study runs it: its road and roughness, its drawn
// vehicles and speed (a lane of a batch has the bits of a batch of one, crossing.hpp), for
// `study replay`. `observer` receives its time history; the record is what the study stores.
struct ReplayedSample {
  RunSummary run;
  storage::SampleRecord record;
  double speed_kmh = 0;
};
ReplayedSample ReplaySample(const StudyConfig& config, const StudyPlan& plan, const Cell& cell,
                            int sample, StepObserver* observer = nullptr);

}  // namespace bridgemc::study

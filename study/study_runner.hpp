// Runs a study (new or resumed) to completion or interruption: plans the samples the file does
// not hold yet, runs them in parallel, hands them to the writer, and moves the study through its
// lifecycle (lifecycle.hpp). The caller holds the run lock.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <ostream>
#include <set>
#include <string>
#include <tuple>

#include "case_runner.hpp"
#include "outcome.hpp"
#include "study_config.hpp"
#include "study_store.hpp"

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

// The engine side of a study, built (and so validated) before its file is created: the deck
// modes, one crossing per (vehicle mass, load path), and the warnings of its settings. Building
// it throws ConfigError for anything the engine refuses: an invalid study writes nothing.
class StudyPlan {
 public:
  explicit StudyPlan(const StudyConfig& config);
  const CaseRunner& runner() const { return runner_; }
  const std::vector<Cell>& cells() const { return cells_; }
  const Crossing& crossing(int cell_index) const { return *crossing_of_[cell_index]; }
  // The descriptions of the vehicles of a cell's crossing, in the traffic's order (what
  // vehicle_parameters' factors apply to).
  const std::vector<VehicleConfig>& vehicles(int cell_index) const {
    return *vehicles_of_cell_[cell_index];
  }
  // Legal but suspicious settings, one sentence each (printed as warnings).
  const std::vector<std::string>& warnings() const { return warnings_; }

 private:
  CaseRunner runner_;
  std::vector<Cell> cells_;
  // The runner of traffic t (grid.traffic), or the base's.
  const CaseRunner& RunnerFor(int traffic) const {
    return traffic_runners_.empty() ? runner_ : *traffic_runners_[traffic];
  }
  std::vector<std::unique_ptr<CaseRunner>> traffic_runners_;
  // By mass, path, speed (speed-dependent traffic) and traffic.
  std::map<std::tuple<int, int, int, int>, std::shared_ptr<Crossing>> crossings_;
  std::vector<const Crossing*> crossing_of_;
  // The vehicles of each distinct (grid mass, traffic), and each cell's (cells in index order).
  std::map<std::pair<int, int>, std::vector<VehicleConfig>> vehicles_;
  std::vector<const std::vector<VehicleConfig>*> vehicles_of_cell_;
  // Refuses drawn vehicles whose extremes are invalid or unresolved by the time step, and a
  // speed distribution with speed-dependent traffic; adds their warnings.
  void CheckVehicleParameters(const StudyConfig& config, std::set<std::string>& seen);
  std::vector<std::string> warnings_;
};

RunReport RunStudy(storage::StudyStore& store, const StudyConfig& config, const StudyPlan& plan,
                   const RunOptions& options);

class ResultWriter;
// The end of a run, for every way a study runs, once its writer has finished: the final state
// (complete; interrupted by a signal, PendingSignal; interrupted by `fault`, non-empty; or a
// storage error), the statistics, and the message. `where`: "on 2 threads", for the message.
RunReport ConcludeRun(storage::StudyStore& store, const ResultWriter& writer, long done_before,
                      double wall, const std::string& fault, const std::string& resume_command,
                      const std::string& where);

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
// The same, building the plan first.
RunReport RunStudy(storage::StudyStore& store, const StudyConfig& config,
                   const RunOptions& options);

// The statistics of every cell and effect, computed from the samples in the file (in sample order,
// so bit-identical however they were produced).
std::vector<storage::StatsRow> ComputeStatistics(storage::StudyStore& store);
// Recomputes cell_effect_stats from the samples in the file.
void UpdateStatistics(storage::StudyStore& store);

// Cells and effects of a new study file. `effects` as the plan's runner resolved them (a section
// shear's "auto" side decided, CaseRunner::config()); the short form builds a runner for that.
storage::NewStudy DescribeNewStudy(const StudyConfig& config,
                                   const std::vector<EffectConfig>& effects,
                                   const std::string& config_json);
storage::NewStudy DescribeNewStudy(const StudyConfig& config, const std::string& config_json);
// One effect as the study file's `effects` row holds it (locations its kind lacks absent).
storage::EffectRow DescribeEffect(const EffectConfig& effect, int index);

}  // namespace bridgemc::study

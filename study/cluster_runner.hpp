// A study on MPI: `mpirun -np N bridgemc study run|resume ...`. Rank 0 owns the study file: it
// validates, plans, holds the run lock, hands out work and is the only writer. Every other rank
// builds the same plan from the configuration rank 0 sends, runs the batches it is given on its
// threads and sends their records back (wire_format.hpp). Built only when CMake finds MPI
// (BRIDGEMC_HAVE_MPI); a build without it refuses to start under a launcher with more ranks.
//
// Invariants:
// - The file holds what a one-process run of the study would, bit for bit, whatever the ranks
//   and threads: a sample's record is a function of its counter (sample_worker.hpp), the
//   stopping rule looks at each cell's prefix only, the statistics are computed from the file.
// - Work goes out on demand, in items of one batch: a worker asks for more while it still holds
//   some (it never runs dry while rank 0 has work), so ranks of different speed end together.
// - Nothing from a worker reaches the file unchecked: its build and plan are compared at Ready,
//   each record by the RecordGate (a sample handed to it, once, with the study's sizes).
// - Rank 0 computes too, on its own threads, beside the writer thread and the thread that
//   serves the workers (the MPI calls are on that one: MPI_THREAD_FUNNELED).
// - A signal (SIGINT/SIGTERM, which mpirun forwards to every rank; it sends SIGKILL one second
//   later), a lost rank or a refused record: rank 0 commits what it has, marks the study
//   interrupted first and computes the statistics after, then stops the workers. Every
//   committed sample stays; `study resume` on any number of ranks completes the study to the
//   same bits.
#pragma once

#include <string>

#include "launcher.hpp"
#include "study_runner.hpp"

namespace bridgemc::study {

// This process's place among the ranks. MPI is initialised only when a launcher started more
// than one rank (LauncherRanks); otherwise the world is this process alone and MPI is untouched.
class MpiWorld {
 public:
  MpiWorld(int* argc, char*** argv);
  ~MpiWorld();  // MPI_Finalize, unless aborted
  MpiWorld(const MpiWorld&) = delete;
  MpiWorld& operator=(const MpiWorld&) = delete;

  bool active() const { return size_ > 1; }
  // A launcher said it started more ranks than MPI sees (one of another MPI than this build's
  // started this process): a study must not run, each rank would run it alone.
  bool mismatched() const { return launcher_ranks_ > 1 && size_ <= 1; }
  long launcher_ranks() const { return launcher_ranks_; }
  int rank() const { return rank_; }
  int size() const { return size_; }
  // Ends every rank at once with `code` (MPI_Abort), for a rank 0 that cannot end them cleanly.
  [[noreturn]] void Abort(int code);
  // The world of this process (null before one is made).
  static MpiWorld* Get();

  // Rank 0: whether the workers were given a study (else they wait for one or a Quit).
  bool workers_engaged() const { return engaged_; }
  void set_workers_engaged() { engaged_ = true; }

 private:
  int rank_ = 0, size_ = 1;
  long launcher_ranks_ = 1;
  bool engaged_ = false;
};

// Rank 0: runs the study on every rank (ServiceOptions::run). options.threads: rank 0's own
// compute threads (0: it only serves and writes).
RunReport RunStudyOnRanks(MpiWorld& world, storage::StudyStore& store, const StudyConfig& config,
                          const StudyPlan& plan, const RunOptions& options);

// Rank 0, on its way out: the workers that were given no study are told to quit.
void DismissWorkers(MpiWorld& world);

// A worker rank: waits for rank 0's study, runs what it is given on `threads` threads, returns
// when it has sent everything or was stopped.
struct WorkerResult {
  enum Outcome { kDone, kDismissed, kStopped, kFailed } outcome = kDone;
  std::string message;
};
WorkerResult ServeAsWorker(MpiWorld& world, int threads);

}  // namespace bridgemc::study

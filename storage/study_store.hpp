// The study file: creating it, opening it safely, and every read and write a study makes.
// The schema and its invariants are in schema.hpp; this file keeps them.
#pragma once

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "sample_record.hpp"
#include "sqlite_db.hpp"

namespace bridgemc::storage {

struct StudyRow {
  std::int64_t id = 0;
  std::string name, config_json, program_version, state;
  std::int64_t master_seed = 0, samples_budget = 0;
  std::string created_at, started_at, finished_at, runner_host, last_error;
  std::int64_t runner_pid = 0;
};

struct CellRow {
  std::int64_t id = 0;
  int cell_index = 0;
  std::string road_class;
  double A_r_nominal = 0, speed_kmh = 0, load_path_y = 0, vehicle_mass_kg = 0;
  std::string load_path, state;
  int samples_budget = 0;
  int n_used = -1;  // -1 while open
};

struct PointRow {
  std::int64_t id = 0;
  int point_index = 0;
  std::string label;
  double x = 0, y = 0;
};

// What a new study file starts with.
struct NewStudy {
  std::string name, config_json, program_version;
  std::int64_t master_seed = 0;
  std::vector<CellRow> cells;    // ids ignored
  std::vector<PointRow> points;  // ids ignored
};

// Statistics of one cell at one point (a row of cell_point_stats).
struct StatsRow {
  int cell_index = 0, point_index = 0;
  long n = 0;
  double mean = 0, std = 0, ci95_low = 0, ci95_high = 0, p50 = 0, p90 = 0, p95 = 0, p99 = 0,
         max = 0;
};

class StudyStore {
 public:
  // Creates a study file at `path`, which must not exist or be empty, atomically: it is built as
  // `path`.creating and renamed into place when complete. vfs: see Database.
  static std::unique_ptr<StudyStore> Create(const std::string& path, const NewStudy& study,
                                            const char* vfs = nullptr);
  // Opens an existing study file; refuses a file that is not a bridgemc study of this schema.
  static std::unique_ptr<StudyStore> Open(const std::string& path, bool read_only,
                                          const char* vfs = nullptr);

  StudyRow Study();
  std::vector<CellRow> Cells();
  std::vector<PointRow> Points();

  // Lifecycle writes (see study/lifecycle.hpp for the state machine).
  void MarkRunning(long pid, const std::string& host);
  void MarkState(const std::string& state, const std::string& error = "");

  // Every stored sample, per cell index, in sample order: index, success and DAF per point.
  struct StoredSample {
    int index = 0;
    bool ok = true;
    std::vector<double> daf;  // per point index; empty for a failed sample
  };
  std::map<int, std::vector<StoredSample>> LoadSamples();
  long SamplesDone();

  // One transaction: the samples (skipping any already stored), the stop decisions (deleting
  // samples a stopped cell does not use), and a line in the commit log.
  void CommitBatch(const std::vector<SampleRecord>& samples,
                   const std::vector<StopDecision>& stops);
  // Replaces cell_point_stats in one transaction.
  void ReplaceStatistics(const std::vector<StatsRow>& rows);

  Database& db() { return *db_; }

 private:
  explicit StudyStore(std::unique_ptr<Database> db) : db_(std::move(db)) {}
  void LoadIds();
  std::unique_ptr<Database> db_;
  std::int64_t study_id_ = 0;
  std::map<int, std::int64_t> cell_id_;  // cell index -> row id
  std::vector<std::int64_t> point_id_;   // point index -> row id
};

// The current time, UTC, ISO 8601 ("2026-12-13T16:45:44Z").
std::string UtcNow();

}  // namespace bridgemc::storage

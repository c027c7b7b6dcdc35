// The study file: creating it, opening it safely, and every read and write a study makes.
// The schema and its invariants are in schema.hpp; this file keeps them.
//
// A file is checked before it is trusted. Open() refuses (SqliteError, SQLITE_CORRUPT or
// SQLITE_NOTADB) a file whose structure or cheap invariants are broken: a missing table or column,
// not exactly one study, an unknown state, cells or points that are not numbered 0..n-1, a sample
// index outside its cell's budget. ForEachCellSamples() checks every row it reads.
// CheckInvariants() makes the full pass (SQLite's integrity check, foreign keys, every sample and
// its points) for `study verify`. No edited or damaged file makes the program crash: it says what
// is wrong.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "bridgemc/effect_kind.hpp"
#include "daf_statistics_fields.hpp"
#include "sample_record.hpp"
#include "schema.hpp"
#include "sqlite_db.hpp"
#include "study_state.hpp"

namespace bridgemc::storage {

struct StudyRow {
  std::int64_t id = 0;
  StudyState state = StudyState::kPending;
  std::string name, config_json, program_version;
  std::int64_t master_seed = 0, samples_budget = 0;
  std::string created_at, started_at, finished_at, runner_host, last_error;
  std::string config_digest;  // ConfigDigest(config_json) (invariant 10); "" before version 6
  std::int64_t runner_pid = 0;
};

struct CellRow {
  std::int64_t id = 0;
  int cell_index = 0;
  std::string road_class;
  double A_r_nominal = 0, speed_kmh = 0, load_path_y = 0, vehicle_mass_kg = 0;
  std::string load_path, state;
  std::string traffic;  // grid.traffic's label, or ""
  int samples_budget = 0;
  int n_used = -1;  // -1 while open
};

// One load effect of the study (a row of `effects`); locations a kind does not have are absent.
struct EffectRow {
  std::int64_t id = 0;
  int effect_index = 0;
  std::string label;
  EffectKind kind = EffectKind::kDeflection;
  std::optional<double> x, y, y0, y1;
  std::optional<int> support;
  std::optional<ShearSide> side;
};

// A quantity drawn per sample (a row of `parameters`).
struct ParameterRow {
  std::int64_t id = 0;
  int parameter_index = 0;
  std::string name, unit;
};

// What a new study file starts with.
struct NewStudy {
  std::string name, config_json, program_version;
  std::int64_t master_seed = 0;
  std::vector<CellRow> cells;            // ids ignored
  std::vector<EffectRow> effects;        // ids ignored
  std::vector<ParameterRow> parameters;  // ids ignored; empty: none drawn
};

// Statistics of the DAF of one effect in one cell (a row of cell_effect_stats).
// (daf_statistics_fields.hpp: the statistics, and the one list of them.)
struct StatsRow : DafStatistics {
  int cell_index = 0, effect_index = 0;
};

// Progress of a study as `status` shows it.
struct ProgressRow {
  long done = 0, needed = 0, failed = 0, stopped_cells = 0, cells = 0;
  double rate = 0;  // samples/s over the commits of the last 30 s, 0 when unknown
};

// The statistics of one effect in one cell, with where the cell is (cell_effect_stats joined to
// cells and effects).
struct CellStatsRow {
  int cell_index = 0, effect_index = 0;
  std::string road_class, load_path, traffic, effect;
  double speed_kmh = 0, vehicle_mass_kg = 0;
  EffectKind kind = EffectKind::kDeflection;
  StatsRow stats;
};

// One row of the DAF envelope of a road class and effect, in report order: the largest mean, p95
// and DAF over the class's cells (speeds, paths, masses, traffic), each with the cell where it
// occurs (ties: the lower speed, then the lower cell index; daf_envelope's values).
struct EnvelopeRow {
  std::string road_class, effect;
  EffectKind kind = EffectKind::kDeflection;
  double max_mean = 0, speed_at_max_mean = 0, max_p95 = 0, speed_at_max_p95 = 0, max_daf = 0,
         speed_at_max_daf = 0;
  // The cells of the three maxima.
  const CellStatsRow *at_max_mean = nullptr, *at_max_p95 = nullptr, *at_max_daf = nullptr;
};

// What the report says of one road class: its A_r, samples, failures and lift-off.
struct RoadSummaryRow {
  double A_r_nominal = 0;
  long samples_ok = 0, samples_failed = 0;
  double lift_off_share = 0;                                 // of the successful samples
  std::vector<std::pair<double, double>> lift_off_by_speed;  // (km/h, share)
};

class StudyStore {
 public:
  // Creates a study file at `path`, which must not exist or be empty, atomically: it is built as
  // `path`.creating and renamed into place when complete. vfs: see Database.
  // A removed study's -wal, -shm and -journal at `path` are removed first (study_file.hpp,
  // invariant 3: leftovers_removed() names them). `before_open` runs once the file is in place,
  // before it is opened (the run lock takes the new file's own lock there).
  static std::unique_ptr<StudyStore> Create(const std::string& path, const NewStudy& study,
                                            const char* vfs = nullptr,
                                            const std::function<void()>& before_open = {});
  // Opens an existing study file; refuses a file that is not a bridgemc study, and (check = true)
  // one whose structure or cheap invariants are broken. `study verify` opens unchecked and lists
  // every problem with CheckInvariants(). A file of schema version 1 (bridgemc 0.1: deflections
  // only) opens read-only, through temporary views that show it as version 2 (its points as
  // deflection effects); opened for writing it is refused with SQLITE_READONLY and a message that
  // says why and what to do. A file that holds schema objects bridgemc did not make (schema.hpp,
  // invariant 9) is refused for writing (SQLITE_CORRUPT) before anything is written; read-only,
  // it is read through bridgemc's own temporary views, and foreign_objects() says what is there.
  // On read-only media a file is opened without writing anything beside it (study_file.hpp).
  static std::unique_ptr<StudyStore> Open(const std::string& path, bool read_only,
                                          const char* vfs = nullptr, bool check = true);

  StudyRow Study();
  std::vector<CellRow> Cells();
  std::vector<EffectRow> Effects();
  std::vector<ParameterRow> Parameters();
  // The file's schema version: kSchemaVersion, or 1 to 4 for a read-only file of bridgemc 0.1,
  // 0.2, 0.3 or 0.4-0.5 (a file of version 2 to 4 opened for writing is brought to version 5).
  int schema_version() const { return version_; }
  // The version this connection migrated the file from when it opened it (0: none): its
  // statistics then lack what the newer version adds until they are recomputed.
  int migrated_from() const { return migrated_from_; }
  // The schema objects of the file that bridgemc did not make (invariant 9), one line each.
  const std::vector<std::string>& foreign_objects() const { return foreign_; }
  // The leftovers of a removed study that Create removed (study_file.hpp, invariant 3).
  const std::vector<std::string>& leftovers_removed() const { return leftovers_; }

  // Lifecycle writes (see study/lifecycle.hpp for the state machine).
  void MarkRunning(long pid, const std::string& host);
  void MarkState(StudyState state, const std::string& error = "");

  // Every stored sample, per cell index, in sample order: index, success and DAF per effect.
  struct StoredSample {
    int index = 0;
    bool ok = true;
    std::vector<double> daf;  // per effect index; empty for a failed sample
  };
  // Every stored sample, cell by cell in cell_index order (cells without samples skipped), each
  // cell's in sample_index order: one cell is in memory at a time (a study of 10^6 samples holds
  // one cell's, not the study's). Throws SqliteError (SQLITE_CORRUPT) on a damaged row.
  void ForEachCellSamples(const std::function<void(int, const std::vector<StoredSample>&)>& visit);
  // One stored sample as its record (effects in effect order, drawn parameters in parameter
  // order; wall_s as stored), or nothing if the file does not hold it.
  std::optional<SampleRecord> LoadSample(int cell_index, int sample_index);
  long SamplesDone();

  // One transaction: the samples (skipping any already stored), the stop decisions (deleting
  // samples a stopped cell does not use), a line in the commit log, and, if given, the study's
  // new state (MarkState's change in the same transaction: one fsync where time is short).
  struct StateChange {
    StudyState state;
    std::string error;
  };
  void CommitBatch(const std::vector<SampleRecord>& samples, const std::vector<StopDecision>& stops,
                   const StateChange* change = nullptr);
  // Replaces cell_effect_stats in one transaction.
  void ReplaceStatistics(const std::vector<StatsRow>& rows);
  // cell_effect_stats as stored, by (cell index, effect index); NaN for NULL.
  std::vector<StatsRow> LoadStatistics();

  // What `status` and `report` read.
  ProgressRow Progress();
  // Every cell's statistics (cells in index order, effects in effect order; n = 0 rows included).
  std::vector<CellStatsRow> CellStatistics();
  // The envelope of `cells` (CellStatistics()); its rows point into `cells`.
  static std::vector<EnvelopeRow> Envelope(const std::vector<CellStatsRow>& cells);
  RoadSummaryRow RoadSummary(const std::string& road_class);

  // The full check of `study verify`: SQLite's integrity check, foreign keys, and every
  // invariant of schema.hpp over every row. One line per problem found; empty when none.
  std::vector<std::string> CheckInvariants();
  // Whether `path` still names the file this store opened (not removed or replaced since).
  bool IsAt(const std::string& path) const;

  // A stored sample as its rows give it, for the checks: its record (NaN for a value stored as
  // NULL or absent), and what is odd about its rows.
  struct StoredRows {
    std::int64_t id = -1;
    SampleRecord record;
    std::string status, a_r_type;
    std::optional<std::int64_t> checksum;  // NULL, or a file of version < 6: none
    long results = 0;                      // effects with a result
    long wrong = 0;                        // of them, with a value that is not a finite REAL
    long misplaced = 0;                    // result rows or values where it has none
    std::vector<char> present;  // per effect: 0 no result, 1 five finite REALs, 2 other values
    std::vector<bool> part_seen;
  };
  // Every stored sample in (cell_index, sample_index) order, with its parameters: one ordered
  // pass over samples and their results, merged with one over their parameters.
  void ForEachStoredSample(const std::function<void(const StoredRows&)>& visit);

  Database& db() { return *db_; }
  ~StudyStore();

 private:
  explicit StudyStore(std::unique_ptr<Database> db);
  void LoadIds();
  // The structure and the cheap invariants; problems are appended to *problems.
  void CheckStructure(std::vector<std::string>* problems);
  // sample_results with the columns of the study's effects (version 5).
  void CheckResultsTable(std::vector<std::string>* problems);
  // A migrated file's config_digest and every sample's checksum (invariant 10).
  void AddChecksums();
  // For a file of an older version read here: its results copied into temp.sample_results
  // (once a connection, when first read: `status` reads none), so every reader reads one layout.
  void EnsureResults();
  int effect_count() const { return static_cast<int>(effect_id_.size()); }
  // The writer's statements, prepared once (the results' insert has 2 + 5 K parameters).
  struct WriterStatements;
  WriterStatements& Writer();
  int CellBudget(int cell_index) const;
  // The kind a row names; SQLITE_CORRUPT naming the effect if it names none.
  EffectKind KindOf(const std::string& text, const std::string& label) const;
  std::unique_ptr<Database> db_;
  std::int64_t study_id_ = 0;
  std::map<int, std::int64_t> cell_id_;     // cell index -> row id
  std::vector<int> cell_budget_;            // cell index -> samples budget
  std::vector<std::int64_t> effect_id_;     // effect index -> row id
  std::vector<EffectKind> effect_kind_;     // effect index -> kind
  std::vector<std::int64_t> parameter_id_;  // parameter index -> row id
  int version_ = kSchemaVersion;
  int migrated_from_ = 0;
  std::int64_t samples_done_ =
      -1;                   // the study's stored samples after this connection's last commit
  bool v1_views_ = false;   // Version1ViewsSql() made on this connection
  bool old_views_ = false;  // OldVersionViewsSql() made on it
  bool old_results_copied_ = false;            // an old file's results in temp.sample_results
  bool own_views_ = false;                     // TemporaryViewsSql() made on it (read-only)
  std::vector<std::string> foreign_;           // invariant 9's problems of the file
  std::vector<std::string> leftovers_;         // removed by Create
  std::string digest_;                         // studies.config_digest (version 6)
  unsigned long long device_ = 0, inode_ = 0;  // the file opened
  std::unique_ptr<WriterStatements> writer_;   // finalized before db_ closes
};

// The current time, UTC, ISO 8601 ("2026-12-13T16:45:44Z").
std::string UtcNow();

}  // namespace bridgemc::storage

#include "study_store.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>

#include "sample_checksum.hpp"
#include "schema.hpp"
#include "schema_objects.hpp"
#include "study_file.hpp"

namespace bridgemc::storage {

std::string UtcNow() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

namespace {

double UnixNow() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

void ConfigureConnection(Database& db) {
  db.Exec("PRAGMA foreign_keys = ON");
  db.Exec("PRAGMA synchronous = FULL");
}

// The effects' row ids in effect order (version 1: its points', through Version1ViewsSql's view).
std::vector<std::int64_t> EffectIds(Database& db) {
  std::vector<std::int64_t> ids;
  Statement s = db.Prepare("SELECT id FROM effects ORDER BY effect_index");
  while (s.Step()) ids.push_back(s.Int(0));
  return ids;
}

// An old file's results, a row per sample and effect (version 1: per sample and point, its
// magnitudes as the extremes +-|w|, for which the DAF rule gives its daf), packed into
// `schema`.sample_results as version 5 packs them: "main" when a file is migrated, "temp" when
// one is read. One pass in the old table's key order (no sort); every value copied as stored,
// of whatever type (a damaged value stays visible to verify); an effect the file lacks stays
// NULL, and a row of an effect that is not there is left out (verify's foreign key check names
// it). Memory: one sample's values.
void CopyOldResults(Database& db, const std::string& schema, int version) {
  const std::vector<std::int64_t> ids = EffectIds(db);
  const int n = static_cast<int>(ids.size()), k = ResultColumns(n);
  std::map<std::int64_t, int> index_of;
  for (int i = 0; i < n; ++i) index_of[ids[static_cast<std::size_t>(i)]] = i;
  Statement read = db.Prepare(
      version == 1 ? "SELECT sample_id, point_id, daf, w_dyn_max_abs, -w_dyn_max_abs, "
                     "w_sta_max_abs, -w_sta_max_abs FROM main.sample_points ORDER BY 1, 2"
                   : "SELECT sample_id, effect_id, daf, dyn_max, dyn_min, sta_max, sta_min FROM "
                     "main.sample_effects ORDER BY 1, 2");
  Statement write = db.Prepare(ResultsInsertSql(schema + ".sample_results", n));
  // The current sample's values, 5 an effect (empty: not there), released when it is written.
  struct Free {
    void operator()(sqlite3_value* v) const { sqlite3_value_free(v); }
  };
  std::vector<std::unique_ptr<sqlite3_value, Free>> values(static_cast<std::size_t>(5 * n));
  std::int64_t sample = 0;
  bool any = false;
  auto flush = [&] {
    if (!any) return;
    for (int part = 0; part * k < n; ++part) {
      bool filled = false;
      for (int j = 0; j < k && part * k + j < n; ++j) {
        for (int q = 0; q < 5; ++q) {
          const auto& v = values[static_cast<std::size_t>(5 * (part * k + j) + q)];
          if (!v) continue;
          write.Bind(3 + 5 * j + q, v.get());
          filled = true;
        }
      }
      if (filled) {
        write.Bind(1, sample).Bind(2, part).Run();
      } else {
        write.Reset();
      }
    }
    for (auto& v : values) v.reset();
    any = false;
  };
  while (read.Step()) {
    if (any && read.Int(0) != sample) flush();
    sample = read.Int(0);
    const auto e = index_of.find(read.Int(1));
    if (e == index_of.end()) continue;
    any = true;
    for (int q = 0; q < 5; ++q)
      values[static_cast<std::size_t>(5 * e->second + q)].reset(
          sqlite3_value_dup(read.Value(2 + q)));
  }
  flush();
}

// Version 4's table packed into version 5's sample_results, then made a view of its name.
void MigrateResults(Database& db, int version) {
  const int n = static_cast<int>(EffectIds(db).size());
  db.Exec(ResultsTableSql(n));
  CopyOldResults(db, "main", version);
  db.Exec("DROP TABLE main.sample_effects;");
  db.Exec(ResultsViewSql(n));
}

void RemoveStudyFiles(const std::string& path) {
  std::error_code ec;
  for (const char* suffix : {"", "-wal", "-shm", "-journal"})
    std::filesystem::remove(path + suffix, ec);
}

}  // namespace

std::unique_ptr<StudyStore> StudyStore::Create(const std::string& path, const NewStudy& study,
                                               const char* vfs,
                                               const std::function<void()>& before_open) {
  std::error_code ec;
  if (std::filesystem::exists(path, ec) && std::filesystem::file_size(path, ec) > 0)
    throw SqliteError(SQLITE_CANTOPEN, path + ": exists already");
  // study_file.hpp, invariant 3: a removed study's journal never becomes this one's.
  const std::vector<std::string> leftovers = RemoveLeftovers(path);
  // Built under a temporary name and renamed into place when complete: rename() is atomic, so a
  // process killed at any moment leaves either no study file or a whole one, never a half-made
  // file that neither resume nor run --replace would touch. (Only the runner holding the run
  // lock creates files, so the temporary name is ours.)
  const std::string building = path + ".creating";
  RemoveStudyFiles(building);
  try {
    {
      Database db(building, Database::Mode::kReadWriteCreate, vfs);
      db.Exec("PRAGMA page_size = " + std::to_string(kPageSize));  // before the first table
      db.Exec("PRAGMA journal_mode = WAL");
      ConfigureConnection(db);
      Transaction tx(db);
      db.Exec(SchemaSql(static_cast<int>(study.effects.size())));
      db.Exec("PRAGMA application_id = " + std::to_string(kApplicationId));
      db.Exec("PRAGMA user_version = " + std::to_string(kSchemaVersion));
      long budget = 0;
      for (const auto& c : study.cells) budget += c.samples_budget;
      db.Prepare(
            "INSERT INTO studies (name, config_json, master_seed, program_version, state, "
            "samples_budget, created_at, config_digest) VALUES (?, ?, ?, ?, 'pending', ?, ?, ?)")
          .Bind(1, study.name)
          .Bind(2, study.config_json)
          .Bind(3, study.master_seed)
          .Bind(4, study.program_version)
          .Bind(5, static_cast<std::int64_t>(budget))
          .Bind(6, UtcNow())
          .Bind(7, ConfigDigest(study.config_json))  // invariant 10
          .Run();
      const std::int64_t id = db.LastInsertId();
      Statement cell = db.Prepare(
          "INSERT INTO cells (study_id, cell_index, road_class, A_r_nominal, speed_kmh, load_path, "
          "load_path_y, vehicle_mass_kg, samples_budget, traffic) VALUES (?, ?, ?, ?, ?, ?, ?, ?, "
          "?, ?)");
      for (const auto& c : study.cells) {
        cell.Bind(1, id).Bind(2, c.cell_index).Bind(3, c.road_class).Bind(4, c.A_r_nominal);
        cell.Bind(5, c.speed_kmh).Bind(6, c.load_path).Bind(7, c.load_path_y);
        cell.Bind(8, c.vehicle_mass_kg).Bind(9, c.samples_budget).Bind(10, c.traffic).Run();
      }
      Statement effect = db.Prepare(
          "INSERT INTO effects (study_id, effect_index, label, kind, unit, x, y, y0, y1, support, "
          "side) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
      for (const auto& e : study.effects) {
        auto bind = [&](int i, const std::optional<double>& v) {
          if (v) {
            effect.Bind(i, *v);
          } else {
            effect.BindNull(i);
          }
        };
        effect.Bind(1, id).Bind(2, e.effect_index).Bind(3, e.label);
        effect.Bind(4, std::string(Info(e.kind).name)).Bind(5, std::string(Info(e.kind).unit));
        bind(6, e.x), bind(7, e.y), bind(8, e.y0), bind(9, e.y1);
        if (e.support) {
          effect.Bind(10, *e.support);
        } else {
          effect.BindNull(10);
        }
        if (e.side) {
          effect.Bind(11, std::string(ShearSideName(*e.side)));
        } else {
          effect.BindNull(11);
        }
        effect.Run();
      }
      Statement parameter = db.Prepare(
          "INSERT INTO parameters (study_id, parameter_index, name, unit) VALUES (?, ?, ?, ?)");
      for (const auto& p : study.parameters)
        parameter.Bind(1, id).Bind(2, p.parameter_index).Bind(3, p.name).Bind(4, p.unit).Run();
      tx.Commit();
      // Everything into the main file, so that renaming the main file moves the whole study.
      db.Exec("PRAGMA wal_checkpoint(TRUNCATE)");
    }
    std::filesystem::rename(building, path);
    RemoveStudyFiles(building);
  } catch (const std::filesystem::filesystem_error& e) {
    RemoveStudyFiles(building);
    throw SqliteError(SQLITE_CANTOPEN, path + ": " + e.what());
  } catch (...) {
    RemoveStudyFiles(building);
    throw;
  }
  if (before_open) before_open();
  auto store = Open(path, false, vfs);
  store->leftovers_ = leftovers;
  return store;
}

std::unique_ptr<StudyStore> StudyStore::Open(const std::string& path, bool read_only,
                                             const char* vfs, bool check) {
  if (const std::string problem = NotAStudyFile(path, /*may_be_missing=*/false); !problem.empty())
    throw SqliteError(std::filesystem::exists(path) ? SQLITE_NOTADB : SQLITE_CANTOPEN, problem);
  Database::Mode mode = read_only ? Database::Mode::kReadOnly : Database::Mode::kReadWrite;
  if (read_only && !vfs) {
    // study_file.hpp, invariant 4: read-only media.
    switch (ReadOnlyAccessOf(path)) {
      case ReadOnlyAccess::kNormal:
        break;
      case ReadOnlyAccess::kImmutable:
        mode = Database::Mode::kImmutable;
        break;
      case ReadOnlyAccess::kBlocked:
        throw SqliteError(SQLITE_CANTOPEN,
                          path +
                              ": its folder cannot be written (read-only media?) and its -wal "
                              "holds commits that are not in the file yet, which SQLite can "
                              "read only with the -shm it would make there; copy the study "
                              "with its -wal to a folder that can be written");
    }
  }
  auto db = std::make_unique<Database>(path, mode, vfs);
  std::int64_t app = 0, version = 0;
  try {
    app = db->QueryInt("PRAGMA application_id").value_or(0);
    version = db->QueryInt("PRAGMA user_version").value_or(0);
  } catch (const SqliteError& e) {
    if (e.not_a_database())
      throw SqliteError(SQLITE_NOTADB,
                        path + ": not a bridgemc study file (not an SQLite database)");
    throw;
  }
  if (app != kApplicationId)
    throw SqliteError(SQLITE_NOTADB, path + ": not a bridgemc study file (application_id " +
                                         std::to_string(app) + ")");
  if (version == 1 && !read_only)
    throw SqliteError(SQLITE_READONLY,
                      path +
                          ": a study file of schema version 1 (bridgemc 0.1, deflections "
                          "only); this bridgemc reads it (status, report, verify, SQL) but "
                          "cannot add to it, since its samples have no other load effects. "
                          "Run the study again into a new file: bridgemc study run CONFIG "
                          "--db NEW.db (its configuration is in the file's "
                          "studies.config_json)");
  if (version < 1 || version > kSchemaVersion)
    throw SqliteError(SQLITE_NOTADB, path + ": study file of schema version " +
                                         std::to_string(version) + ", this bridgemc reads 1 to " +
                                         std::to_string(kSchemaVersion));
  // Invariant 9, before anything is written: a trigger would run on the first write (the
  // migration's included), so a file with objects bridgemc did not make is never written.
  std::vector<std::string> foreign = CheckSchemaObjects(*db, static_cast<int>(version));
  if (!read_only && !foreign.empty())
    throw SqliteError(SQLITE_CORRUPT, path +
                                          ": a damaged or edited study file: " + foreign.front() +
                                          "; bridgemc does not write it (see bridgemc study "
                                          "verify)");
  if (!read_only) ConfigureConnection(*db);
  std::unique_ptr<StudyStore> store(new StudyStore(std::move(db)));
  store->version_ = static_cast<int>(version);
  store->foreign_ = std::move(foreign);
  std::vector<std::string> problems;
  auto refuse = [&] {
    std::string what = path + ": a damaged or edited study file: " + problems.front();
    if (problems.size() > 1)
      what += " (and " + std::to_string(problems.size() - 1) + " more; see bridgemc study verify)";
    throw SqliteError(SQLITE_CORRUPT, what);
  };
  if (version >= 2 && version < kSchemaVersion && !read_only) {
    // Version 3 added cells.traffic and the parameters tables: a version-2 study (which has
    // neither a traffic grid nor drawn parameters) gains them, '' and empty; version 4 the Gumbel
    // columns, NULL until the statistics are recomputed; version 5 packs the results; version 6
    // the digest and the checksums (invariant 10), of the file as it is (the service verified
    // it first). The views are made again, and the file is a version-6 file from then on (its
    // pages keep their size). One transaction: a file that fails its checks is left as it was.
    Database& d = *store->db_;
    Transaction tx(d);
    d.Exec(MigrateSql(static_cast<int>(version)));
    if (version < kPackedResultsVersion) MigrateResults(d, static_cast<int>(version));
    d.Exec("PRAGMA user_version = " + std::to_string(kSchemaVersion));
    store->version_ = kSchemaVersion;
    store->migrated_from_ = static_cast<int>(version);
    store->CheckStructure(&problems);
    if (!problems.empty()) refuse();
    store->LoadIds();
    store->AddChecksums();
    tx.Commit();
  } else {
    store->CheckStructure(&problems);
    if (!check && !problems.empty()) {
      // CheckInvariants() will list them, and reads what it can of the rest: the study's ids
      // if they can be read (else its first problem says the study cannot be found).
      try {
        store->LoadIds();
      } catch (const SqliteError&) {
      }
      return store;
    }
    if (!problems.empty()) refuse();
    store->LoadIds();
  }
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0) {
    store->device_ = static_cast<unsigned long long>(st.st_dev);
    store->inode_ = static_cast<unsigned long long>(st.st_ino);
  }
  return store;
}

bool StudyStore::IsAt(const std::string& path) const {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return false;
  return static_cast<unsigned long long>(st.st_dev) == device_ &&
         static_cast<unsigned long long>(st.st_ino) == inode_;
}

namespace {

// Every table and view with the columns this program reads and writes: a file that lacks one
// was not made by this schema, or was edited.
// Version 1's tables are main.points, main.sample_points and main.cell_point_stats (version 2
// has views of those names); the temporary views of Version1ViewsSql() stand in for version 2's.
// sample_results is checked with its columns once the effects are known (CheckResultsTable).
const char* const kRequiredColumns[] = {
    "SELECT id, name, config_json, master_seed, program_version, state, samples_budget, "
    "created_at, started_at, finished_at, runner_pid, runner_host, last_error FROM studies",
    "SELECT id, study_id, cell_index, road_class, A_r_nominal, speed_kmh, load_path, load_path_y, "
    "vehicle_mass_kg, samples_budget, state, n_used, traffic FROM cells",
    "SELECT id, study_id, effect_index, label, kind, unit, x, y, y0, y1, support, side FROM "
    "effects",
    "SELECT id, cell_id, sample_index, A_r, status, error, lift_off_steps, max_contact_N, "
    "w_max_abs_deck, steps, wall_s FROM samples",
    "SELECT sample_id, effect_id, daf, dyn_max, dyn_min, sta_max, sta_min FROM sample_effects",
    "SELECT cell_id, effect_id, n, mean, std, ci95_low, ci95_high, p50, p90, p95, p99, max FROM "
    "cell_effect_stats",
    "SELECT study_id, at_unix, samples_done FROM commits",
    "SELECT effect, kind, unit, effect_index, point, n, mean FROM daf_stats",
    "SELECT effect, kind, unit, effect_index, point, max_mean FROM daf_envelope",
    "SELECT * FROM cell_summary",
    "SELECT id, study_id, point_index, label, x, y FROM points",
    "SELECT sample_id, point_id, daf, w_dyn_max_abs, w_sta_max_abs FROM sample_points",
    "SELECT cell_id, point_id, n, mean, p95 FROM cell_point_stats",
    "SELECT id, study_id, parameter_index, name, unit FROM parameters",
    "SELECT sample_id, parameter_id, value FROM sample_parameters",
    "SELECT study_id, cell_index, sample_index, sample_id, status, name, unit, value FROM "
    "sample_parameter_values",
};

}  // namespace

void StudyStore::CheckStructure(std::vector<std::string>* all) {
  // Problems of this check alone (*all may hold others already).
  std::vector<std::string> found;
  std::vector<std::string>* problems = &found;
  struct Append {
    std::vector<std::string>* from;
    std::vector<std::string>* to;
    ~Append() { to->insert(to->end(), from->begin(), from->end()); }
  } append{&found, all};
  if (version_ == 1 && !v1_views_) {
    try {
      db_->Exec(Version1ViewsSql());
      v1_views_ = true;
    } catch (const SqliteError& e) {
      problems->push_back(std::string("a version-1 file without its tables (") + e.what() + ")");
      return;
    }
  }
  if (version_ < kSchemaVersion && !old_views_) {
    db_->Exec(OldVersionViewsSql(version_));
    old_views_ = true;
  }
  // Invariant 9: a reader reads through the schema's own views, never the file's (which may have
  // been replaced: readers take the file as they find it), but for the names that are tables in
  // an old file (and version 1's sample_effects, a shim of Version1ViewsSql).
  if (db_->read_only() && !own_views_) {
    std::vector<std::string> skip = TableNames(*db_);
    if (version_ == 1) skip.push_back("sample_effects");
    try {
      const auto effects = db_->QueryInt("SELECT COUNT(*) FROM effects").value_or(0);
      db_->Exec(
          TemporaryViewsSql(static_cast<int>(std::min<std::int64_t>(effects, 1000000)), skip));
      own_views_ = true;
    } catch (const SqliteError& e) {
      problems->push_back(std::string("its views cannot be made over its tables (") + e.what() +
                          ")");
      return;
    }
  }
  // The packed results' columns first: the views over them read them.
  try {
    CheckResultsTable(problems);
  } catch (const SqliteError&) {
    // no effects table: said below
  }
  if (!problems->empty()) return;
  for (const char* sql : kRequiredColumns) {
    try {
      db_->Prepare(std::string(sql) + " LIMIT 0");
    } catch (const SqliteError& e) {
      problems->push_back(std::string("the schema lacks what \"") + std::string(sql).substr(0, 40) +
                          "...\" reads (" + e.what() + ")");
      return;  // nothing below can be asked of such a file
    }
  }
  const auto studies = db_->QueryInt("SELECT COUNT(*) FROM studies").value_or(0);
  if (studies != 1) {
    problems->push_back("it holds " + std::to_string(studies) + " studies, not one");
    return;
  }
  {
    Statement s = db_->Prepare("SELECT id, state, typeof(config_json) FROM studies");
    s.Step();
    study_id_ = s.Int(0);
    if (!ParseStudyState(s.Text(1)))
      problems->push_back("studies.state is \"" + s.Text(1) + "\", not a state");
    if (s.Text(2) != "text") problems->push_back("studies.config_json is not text");
  }
  // Cells and effects numbered 0..n-1, each once, all of this study.
  const struct {
    const char* table;
    const char* column;
  } numbered[] = {{"cells", "cell_index"}, {"effects", "effect_index"}};
  for (const auto& t : numbered) {
    Statement s = db_->Prepare(std::string("SELECT COUNT(*), COUNT(DISTINCT ") + t.column +
                               "), MIN(" + t.column + "), MAX(" + t.column +
                               "), SUM(study_id <> ?)"
                               " FROM " +
                               t.table);
    s.Bind(1, study_id_);
    s.Step();
    const auto n = s.Int(0);
    if (n == 0) {
      problems->push_back(std::string("it has no ") + t.table);
    } else if (s.Int(1) != n || s.Int(2) != 0 || s.Int(3) != n - 1) {
      problems->push_back(std::string(t.table) + "." + t.column + " must number them 0.." +
                          std::to_string(n - 1) + " (found " + std::to_string(s.Int(1)) +
                          " distinct values from " + std::to_string(s.Int(2)) + " to " +
                          std::to_string(s.Int(3)) + ")");
    }
    if (s.Int(4) != 0) problems->push_back(std::string(t.table) + " of another study");
  }
  if (!problems->empty()) return;
  // Per cell: its budget, its stop, and the range of its sample indices (by the index on
  // (cell_id, sample_index): cheap however many samples there are).
  Statement c = db_->Prepare(
      "SELECT c.cell_index, c.samples_budget, c.state, c.n_used, "
      "(SELECT MIN(sample_index) FROM samples WHERE cell_id = c.id), "
      "(SELECT MAX(sample_index) FROM samples WHERE cell_id = c.id) FROM cells c "
      "ORDER BY c.cell_index");
  long budget_sum = 0;
  while (c.Step()) {
    const std::string cell = "cell " + std::to_string(c.Int(0));
    const auto budget = c.Int(1);
    budget_sum += budget;
    if (budget < 1 || budget > 1000000000) {
      problems->push_back(cell + ": samples_budget " + std::to_string(budget) + " is not >= 1");
      continue;
    }
    const std::string state = c.Text(2);
    const bool stopped = state == "stopped";
    if (state != "open" && !stopped) problems->push_back(cell + ": state \"" + state + "\"");
    if (stopped == c.IsNull(3))
      problems->push_back(cell + ": n_used must be set exactly when the cell is stopped");
    if (!c.IsNull(3) && (c.Int(3) < 0 || c.Int(3) > budget))
      problems->push_back(cell + ": n_used " + std::to_string(c.Int(3)) + " outside 0.." +
                          std::to_string(budget));
    if (!c.IsNull(4)) {
      const auto limit = c.IsNull(3) ? budget : c.Int(3);
      if (c.Int(4) < 0 || c.Int(5) >= limit)
        problems->push_back(cell + ": a sample index outside 0.." + std::to_string(limit - 1) +
                            " (found " + std::to_string(c.Int(4)) + " to " +
                            std::to_string(c.Int(5)) + ")");
    }
  }
  const auto stored = db_->QueryInt("SELECT samples_budget FROM studies").value_or(-1);
  if (stored != budget_sum)
    problems->push_back("studies.samples_budget " + std::to_string(stored) +
                        " is not the sum of the cells' budgets, " + std::to_string(budget_sum));
}

void StudyStore::CheckResultsTable(std::vector<std::string>* problems) {
  // An old file's table was checked with the other tables; its packed copy is made when read.
  if (version_ < kPackedResultsVersion) return;
  const int n = static_cast<int>(EffectIds(*db_).size()), k = ResultColumns(n);
  try {
    db_->Prepare("SELECT sample_id, part" + ResultColumnList(n, "") +
                 " FROM sample_results LIMIT 0");
  } catch (const SqliteError& e) {
    problems->push_back("sample_results lacks the columns of " + std::to_string(n) + " effects (" +
                        e.what() + ")");
    return;
  }
  const auto columns =
      db_->QueryInt("SELECT COUNT(*) FROM pragma_table_info('sample_results')").value_or(0);
  if (columns != 2 + 5 * k)
    problems->push_back("sample_results has " + std::to_string(columns) + " columns, not the " +
                        std::to_string(2 + 5 * k) + " of " + std::to_string(n) + " effects");
}

void StudyStore::EnsureResults() {
  if (version_ >= kPackedResultsVersion || old_results_copied_) return;
  // A read-only connection writes its temporary schema only: a deferred transaction. (A copy
  // that failed part way, and was thrown, is begun again.)
  db_->Exec("DROP TABLE IF EXISTS temp.sample_results");
  db_->Exec(ResultsTableSql(effect_count(), /*temporary=*/true));
  db_->Exec("BEGIN");
  try {
    CopyOldResults(*db_, "temp", version_);
    db_->Exec("COMMIT");
  } catch (...) {
    sqlite3_exec(db_->handle(), "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
  old_results_copied_ = true;
}

int StudyStore::CellBudget(int cell_index) const {
  return cell_index >= 0 && cell_index < static_cast<int>(cell_budget_.size())
             ? cell_budget_[cell_index]
             : -1;
}

void StudyStore::LoadIds() {
  Statement s = db_->Prepare("SELECT id FROM studies ORDER BY id LIMIT 1");
  if (!s.Step()) throw SqliteError(SQLITE_NOTADB, db_->path() + ": holds no study");
  study_id_ = s.Int(0);
  Statement c = db_->Prepare(
      "SELECT cell_index, id, samples_budget FROM cells WHERE study_id = ? ORDER BY cell_index");
  c.Bind(1, study_id_);
  while (c.Step()) {
    cell_id_[static_cast<int>(c.Int(0))] = c.Int(1);
    cell_budget_.push_back(static_cast<int>(c.Int(2)));
  }
  for (const ParameterRow& p : Parameters()) parameter_id_.push_back(p.id);
  if (version_ >= kSchemaVersion)
    digest_ = Study().config_digest;  // NULL (a migration's, until AddChecksums): ""
  for (const EffectRow& e : Effects()) {
    effect_id_.push_back(e.id);
    effect_kind_.push_back(e.kind);
  }
}

StudyRow StudyStore::Study() {
  Statement s = db_->Prepare(
      "SELECT id, name, config_json, master_seed, program_version, state, samples_budget, "
      "created_at, "
      "started_at, finished_at, runner_pid, runner_host, last_error" +
      std::string(version_ >= kSchemaVersion ? ", config_digest" : "") +
      " FROM studies WHERE id = ?");
  s.Bind(1, study_id_);
  if (!s.Step())
    throw SqliteError(SQLITE_CORRUPT,
                      db_->path() + ": holds no study of id " + std::to_string(study_id_));
  StudyRow r;
  r.id = s.Int(0);
  r.name = s.Text(1);
  r.config_json = s.Text(2);
  r.master_seed = s.Int(3);
  r.program_version = s.Text(4);
  const auto state = ParseStudyState(s.Text(5));
  if (!state)
    throw SqliteError(SQLITE_CORRUPT,
                      db_->path() + ": studies.state \"" + s.Text(5) + "\" is not a state");
  r.state = *state;
  r.samples_budget = s.Int(6);
  r.created_at = s.Text(7);
  r.started_at = s.Text(8);
  r.finished_at = s.Text(9);
  r.runner_pid = s.Int(10);
  r.runner_host = s.Text(11);
  r.last_error = s.Text(12);
  if (version_ >= kSchemaVersion) r.config_digest = s.Text(13);
  return r;
}

std::vector<CellRow> StudyStore::Cells() {
  Statement s = db_->Prepare(
      "SELECT id, cell_index, road_class, A_r_nominal, speed_kmh, load_path, load_path_y, "
      "vehicle_mass_kg, samples_budget, state, n_used, traffic FROM cells WHERE study_id = ? "
      "ORDER BY cell_index");
  s.Bind(1, study_id_);
  std::vector<CellRow> cells;
  while (s.Step()) {
    CellRow c;
    c.id = s.Int(0);
    c.cell_index = static_cast<int>(s.Int(1));
    c.road_class = s.Text(2);
    c.A_r_nominal = s.Double(3);
    c.speed_kmh = s.Double(4);
    c.load_path = s.Text(5);
    c.load_path_y = s.Double(6);
    c.vehicle_mass_kg = s.Double(7);
    c.samples_budget = static_cast<int>(s.Int(8));
    c.state = s.Text(9);
    c.n_used = s.IsNull(10) ? -1 : static_cast<int>(s.Int(10));
    c.traffic = s.Text(11);
    cells.push_back(c);
  }
  return cells;
}

EffectKind StudyStore::KindOf(const std::string& text, const std::string& label) const {
  const auto kind = ParseEffectKind(text);
  if (!kind)
    throw SqliteError(SQLITE_CORRUPT,
                      db_->path() + ": effect " + label + " has kind \"" + text + "\", not a kind");
  return *kind;
}

std::vector<EffectRow> StudyStore::Effects() {
  Statement s = db_->Prepare(
      "SELECT id, effect_index, label, kind, x, y, y0, y1, support, side FROM effects WHERE "
      "study_id = ? ORDER BY effect_index");
  s.Bind(1, study_id_);
  std::vector<EffectRow> effects;
  auto value = [&](int col) -> std::optional<double> {
    if (s.IsNull(col)) return std::nullopt;
    return s.Double(col);
  };
  while (s.Step()) {
    EffectRow e;
    e.id = s.Int(0);
    e.effect_index = static_cast<int>(s.Int(1));
    e.label = s.Text(2);
    e.kind = KindOf(s.Text(3), e.label);
    e.x = value(4), e.y = value(5), e.y0 = value(6), e.y1 = value(7);
    if (!s.IsNull(8)) e.support = static_cast<int>(s.Int(8));
    if (!s.IsNull(9)) {
      e.side = ParseShearSide(s.Text(9));
      if (!e.side)
        throw SqliteError(SQLITE_CORRUPT, db_->path() + ": effect " + e.label + " has side \"" +
                                              s.Text(9) + "\", not a side");
    }
    effects.push_back(e);
  }
  return effects;
}

std::vector<ParameterRow> StudyStore::Parameters() {
  Statement s = db_->Prepare(
      "SELECT id, parameter_index, name, unit FROM parameters WHERE study_id = ? ORDER BY "
      "parameter_index");
  s.Bind(1, study_id_);
  std::vector<ParameterRow> rows;
  while (s.Step()) {
    ParameterRow p;
    p.id = s.Int(0);
    p.parameter_index = static_cast<int>(s.Int(1));
    p.name = s.Text(2);
    p.unit = s.Text(3);
    if (p.parameter_index != static_cast<int>(rows.size()))
      throw SqliteError(SQLITE_CORRUPT, db_->path() + ": parameters are not numbered 0..n-1");
    rows.push_back(p);
  }
  return rows;
}

std::optional<SampleRecord> StudyStore::LoadSample(int cell_index, int sample_index) {
  const auto cell = cell_id_.find(cell_index);
  if (cell == cell_id_.end()) return std::nullopt;
  Statement s = db_->Prepare(
      "SELECT id, A_r, status, error, lift_off_steps, max_contact_N, w_max_abs_deck, steps, "
      "wall_s FROM samples WHERE cell_id = ? AND sample_index = ?");
  s.Bind(1, cell->second).Bind(2, sample_index);
  if (!s.Step()) return std::nullopt;
  SampleRecord r;
  const std::int64_t id = s.Int(0);
  r.cell_index = cell_index;
  r.sample_index = sample_index;
  r.A_r = s.Double(1);
  r.ok = s.Text(2) == "ok";
  r.error = s.IsNull(3) ? "" : s.Text(3);
  r.lift_off_steps = s.Int(4);
  r.max_contact_N = s.Double(5);
  r.w_max_abs_deck = s.Double(6);
  r.steps = s.Int(7);
  r.wall_s = s.Double(8);
  EnsureResults();
  Statement e = db_->Prepare("SELECT r.part" + ResultColumnList(effect_count(), "r.") +
                             " FROM sample_results r WHERE r.sample_id = ? ORDER BY r.part");
  e.Bind(1, id);
  const std::size_t ne = effect_id_.size(),
                    k = static_cast<std::size_t>(ResultColumns(effect_count()));
  // Parts in order; a part missing or out of place ends the results (the record is then short,
  // which every user of it checks).
  for (std::size_t part = 0; e.Step() && e.Int(0) == static_cast<std::int64_t>(part); ++part) {
    for (std::size_t j = 0; j < k && part * k + j < ne; ++j) {
      const int col = 1 + 5 * static_cast<int>(j);
      r.daf.push_back(e.Double(col));
      r.dyn_max.push_back(e.Double(col + 1));
      r.dyn_min.push_back(e.Double(col + 2));
      r.sta_max.push_back(e.Double(col + 3));
      r.sta_min.push_back(e.Double(col + 4));
    }
  }
  Statement p = db_->Prepare(
      "SELECT sp.value FROM sample_parameters sp JOIN parameters p ON p.id = sp.parameter_id "
      "WHERE sp.sample_id = ? ORDER BY p.parameter_index");
  p.Bind(1, id);
  while (p.Step()) r.parameters.push_back(p.Double(0));
  return r;
}

void StudyStore::MarkRunning(long pid, const std::string& host) {
  db_->Prepare(
         "UPDATE studies SET state = 'running', started_at = ?, runner_pid = ?, runner_host = ?, "
         "last_error = NULL WHERE id = ?")
      .Bind(1, UtcNow())
      .Bind(2, static_cast<std::int64_t>(pid))
      .Bind(3, host)
      .Bind(4, study_id_)
      .Run();
}

void StudyStore::MarkState(StudyState state, const std::string& error) {
  Statement s = db_->Prepare(
      "UPDATE studies SET state = ?, finished_at = CASE WHEN ? = 'complete' THEN ? ELSE "
      "finished_at END, "
      "last_error = ? WHERE id = ?");
  const std::string name = StateName(state);
  s.Bind(1, name).Bind(2, name).Bind(3, UtcNow());
  if (error.empty()) {
    s.BindNull(4);
  } else {
    s.Bind(4, error);
  }
  s.Bind(5, study_id_).Run();
}

void StudyStore::ForEachCellSamples(
    const std::function<void(int, const std::vector<StoredSample>&)>& visit) {
  // One ordered pass, a row per sample and part of its results: a failed sample has none and
  // comes back as a single row. Every row is checked: an edited file must be refused here, not
  // crash the runner later. One cell's samples are held at a time, handed over when the next
  // cell begins.
  EnsureResults();
  Statement s = db_->Prepare(
      "SELECT c.cell_index, s.sample_index, s.status, r.part" +
      ResultColumnList(effect_count(), "r.", /*daf_only=*/true) +
      " FROM samples s JOIN cells c ON c.id = s.cell_id LEFT JOIN sample_results r ON "
      "r.sample_id = s.id WHERE c.study_id = ? ORDER BY c.cell_index, s.sample_index, r.part");
  s.Bind(1, study_id_);
  std::vector<StoredSample> cell;  // the current cell's samples
  const std::size_t np = effect_id_.size(),
                    k = static_cast<std::size_t>(ResultColumns(effect_count()));
  std::size_t seen = 0;        // effects with a result in the current sample
  std::int64_t next_part = 0;  // its parts come in order, each once
  auto bad = [&](const std::string& what) {
    throw SqliteError(SQLITE_CORRUPT, db_->path() + ": a damaged or edited study file: " + what +
                                          " (bridgemc study verify lists every problem)");
  };
  // The last sample of the current cell complete: every effect's result.
  auto finish_sample = [&](int cell_index) {
    if (cell.empty()) return;
    const StoredSample& last = cell.back();
    if (last.ok && seen != np)
      bad("sample " + std::to_string(last.index) + " of cell " + std::to_string(cell_index) +
          " has " + std::to_string(seen) + " effects' results, not " + std::to_string(np));
  };
  int current_cell = -1;
  while (s.Step()) {
    const int cell_index = static_cast<int>(s.Int(0));
    const auto index = s.Int(1);
    const std::string status = s.Text(2);
    const int budget = CellBudget(cell_index);
    if (cell_index != current_cell || cell.empty() || cell.back().index != index) {
      if (current_cell >= 0) finish_sample(current_cell);
      if (cell_index != current_cell && current_cell >= 0) {
        visit(current_cell, cell);
        cell.clear();
      }
      current_cell = cell_index;
      if (index < 0 || index >= budget)
        bad("cell " + std::to_string(cell_index) + " holds sample index " + std::to_string(index) +
            ", outside 0.." + std::to_string(budget - 1));
      if (status != "ok" && status != "failed")
        bad("sample " + std::to_string(index) + " has status \"" + status + "\"");
      cell.push_back({static_cast<int>(index), status == "ok", {}});
      if (cell.back().ok) cell.back().daf.assign(np, 0.0);
      seen = 0, next_part = 0;
    }
    if (s.IsNull(3)) continue;
    StoredSample& sample = cell.back();
    const std::string at = "sample " + std::to_string(index);
    if (!sample.ok) bad("failed " + at + " has effects' results");
    if (s.Int(3) != next_part || next_part >= ResultParts(effect_count()))
      bad(at + " has a results part " + std::to_string(s.Int(3)) + " out of place");
    for (std::size_t j = 0; j < k; ++j) {
      const std::size_t p = static_cast<std::size_t>(next_part) * k + j;
      const int col = 4 + static_cast<int>(j);
      if (p >= np) {
        if (!s.IsNull(col)) bad(at + " has a result past its last effect");
        continue;
      }
      if (s.IsNull(col)) continue;  // not there: counted short when the sample ends
      // A deflection's DAF is a ratio of magnitudes; another effect's may in principle be <= 0
      // (a dynamic response that never reached the static extreme's sign), never non-finite.
      const double daf = s.Double(col);
      if (s.Type(col) != SQLITE_FLOAT || !std::isfinite(daf) ||
          (effect_kind_[p] == EffectKind::kDeflection && !(daf > 0)))
        bad(at + " has a DAF of " + s.Text(col) + " for effect " + std::to_string(p));
      sample.daf[p] = daf;
      ++seen;
    }
    ++next_part;
  }
  if (current_cell >= 0) {
    finish_sample(current_cell);
    visit(current_cell, cell);
  }
}

long StudyStore::SamplesDone() {
  Statement s = db_->Prepare(
      "SELECT COUNT(*) FROM samples s JOIN cells c ON c.id = s.cell_id WHERE c.study_id = ?");
  s.Bind(1, study_id_);
  s.Step();
  return static_cast<long>(s.Int(0));
}

struct StudyStore::WriterStatements {
  Statement sample, results, parameter;
};

StudyStore::StudyStore(std::unique_ptr<Database> db) : db_(std::move(db)) {}
StudyStore::~StudyStore() = default;

StudyStore::WriterStatements& StudyStore::Writer() {
  if (!writer_) {
    writer_ = std::make_unique<WriterStatements>(WriterStatements{
        db_->Prepare("INSERT INTO samples (cell_id, sample_index, A_r, status, error, "
                     "lift_off_steps, max_contact_N, w_max_abs_deck, steps, wall_s, checksum) "
                     "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?) ON CONFLICT (cell_id, "
                     "sample_index) DO NOTHING"),
        db_->Prepare(ResultsInsertSql("sample_results", effect_count())),
        db_->Prepare(
            "INSERT INTO sample_parameters (sample_id, parameter_id, value) VALUES (?, ?, ?)")});
  }
  return *writer_;
}

void StudyStore::CommitBatch(const std::vector<SampleRecord>& samples,
                             const std::vector<StopDecision>& stops, const StateChange* change) {
  Transaction tx(*db_);
  WriterStatements& w = Writer();
  Statement &ins = w.sample, &res = w.results, &par = w.parameter;
  const std::size_t ne = effect_id_.size(), npar = parameter_id_.size();
  const std::size_t k = static_cast<std::size_t>(ResultColumns(effect_count()));
  const std::int64_t done_before = samples_done_ >= 0 ? samples_done_ : SamplesDone();
  std::int64_t inserted = 0, deleted = 0;
  for (const SampleRecord& r : samples) {
    const auto cell = cell_id_.find(r.cell_index);
    if (cell == cell_id_.end() || r.sample_index < 0 ||
        r.sample_index >= CellBudget(r.cell_index) || r.parameters.size() != npar ||
        (r.ok && !r.error.empty()) || (!r.ok && r.error.empty()) ||
        (r.ok && (r.daf.size() != ne || r.dyn_max.size() != ne || r.dyn_min.size() != ne ||
                  r.sta_max.size() != ne || r.sta_min.size() != ne)))
      throw SqliteError(SQLITE_MISUSE, db_->path() + ": refusing a malformed sample record (cell " +
                                           std::to_string(r.cell_index) + ", sample " +
                                           std::to_string(r.sample_index) + ")");
    ins.Bind(1, cell->second)
        .Bind(2, r.sample_index)
        .Bind(3, r.A_r)
        .Bind(4, std::string(r.ok ? "ok" : "failed"));
    if (r.ok) {
      ins.BindNull(5);
    } else {
      ins.Bind(5, r.error);
    }
    ins.Bind(6, static_cast<std::int64_t>(r.lift_off_steps))
        .Bind(7, r.max_contact_N)
        .Bind(8, r.w_max_abs_deck);
    ins.Bind(9, static_cast<std::int64_t>(r.steps)).Bind(10, r.wall_s);
    ins.Bind(11, SampleChecksum(digest_, r));  // invariant 10
    ins.Run();
    if (sqlite3_changes(db_->handle()) == 0) continue;  // already stored
    ++inserted;
    const std::int64_t id = db_->LastInsertId();
    for (std::size_t i = 0; i < npar; ++i)
      par.Bind(1, id).Bind(2, parameter_id_[i]).Bind(3, r.parameters[i]).Run();
    if (!r.ok) continue;  // a failed sample has no numbers
    // One row a part; the columns past the last effect stay NULL (Run clears the bindings).
    for (std::size_t part = 0, e = 0; e < ne; ++part) {
      res.Bind(1, id).Bind(2, static_cast<std::int64_t>(part));
      for (int col = 3; e < ne && e < (part + 1) * k; ++e, col += 5) {
        res.Bind(col, r.daf[e]).Bind(col + 1, r.dyn_max[e]).Bind(col + 2, r.dyn_min[e]);
        res.Bind(col + 3, r.sta_max[e]).Bind(col + 4, r.sta_min[e]);
      }
      res.Run();
    }
  }
  for (const StopDecision& s : stops) {
    const auto found = cell_id_.find(s.cell_index);
    if (found == cell_id_.end())
      throw SqliteError(SQLITE_MISUSE, db_->path() + ": a stop for cell " +
                                           std::to_string(s.cell_index) + ", which is not there");
    const std::int64_t cell = found->second;
    db_->Prepare("UPDATE cells SET state = 'stopped', n_used = ? WHERE id = ?")
        .Bind(1, s.n_used)
        .Bind(2, cell)
        .Run();
    db_->Prepare("DELETE FROM samples WHERE cell_id = ? AND sample_index >= ?")
        .Bind(1, cell)
        .Bind(2, s.n_used)
        .Run();
    deleted += sqlite3_changes(db_->handle());
  }
  // The log's count: kept from the rows this connection inserted and deleted (the run lock makes
  // it the only writer), counted once per connection, not over every sample at every commit.
  const std::int64_t done = done_before + inserted - deleted;
  db_->Prepare("INSERT INTO commits (study_id, at_unix, samples_done) VALUES (?, ?, ?)")
      .Bind(1, study_id_)
      .Bind(2, UnixNow())
      .Bind(3, done)
      .Run();
  if (change) MarkState(change->state, change->error);
  tx.Commit();
  samples_done_ = done;
}

void StudyStore::ReplaceStatistics(const std::vector<StatsRow>& rows) {
  Transaction tx(*db_);
  db_->Prepare(
         "DELETE FROM cell_effect_stats WHERE cell_id IN (SELECT id FROM cells WHERE study_id = ?)")
      .Bind(1, study_id_)
      .Run();
  std::string columns = "cell_id, effect_id, n", values = "?, ?, ?";
  for (const DafStatisticField& f : kDafStatisticFields) {
    columns += ", ";
    columns += f.name;
    values += ", ?";
  }
  Statement ins =
      db_->Prepare("INSERT INTO cell_effect_stats (" + columns + ") VALUES (" + values + ")");
  for (const StatsRow& r : rows) {
    ins.Bind(1, cell_id_.at(r.cell_index))
        .Bind(2, effect_id_.at(static_cast<std::size_t>(r.effect_index)))
        .Bind(3, static_cast<std::int64_t>(r.n));
    int column = 4;
    for (const DafStatisticField& f : kDafStatisticFields) {
      const double v = r.*f.value;
      if (std::isfinite(v)) {
        ins.Bind(column++, v);
      } else {
        ins.BindNull(column++);  // daf_statistics_fields.hpp, invariant 2
      }
    }
    ins.Run();
  }
  tx.Commit();
}

std::vector<StatsRow> StudyStore::LoadStatistics() {
  std::vector<StatsRow> rows;
  for (const CellStatsRow& c : CellStatistics()) rows.push_back(c.stats);
  return rows;
}

void StudyStore::ForEachStoredSample(const std::function<void(const StoredRows&)>& visit) {
  // One ordered pass over samples LEFT JOIN sample_results (a row per sample and part, a failed
  // sample's single row with NULLs), merged with one over sample_parameters in the same order.
  EnsureResults();
  const int ne = effect_count(), k = ResultColumns(ne), parts = ResultParts(ne);
  const bool has_checksum = version_ >= kSchemaVersion;
  Statement s = db_->Prepare(
      "SELECT s.id, c.cell_index, s.sample_index, s.status, s.error, s.steps, typeof(s.A_r), "
      "s.A_r, s.lift_off_steps, s.max_contact_N, s.w_max_abs_deck, s.wall_s, " +
      std::string(has_checksum ? "s.checksum" : "NULL") + ", r.part" + ResultColumnList(ne, "r.") +
      " FROM samples s JOIN cells c ON c.id = s.cell_id LEFT JOIN sample_results r ON "
      "r.sample_id = s.id ORDER BY c.cell_index, s.sample_index, r.part");
  Statement p = db_->Prepare(
      "SELECT sp.sample_id, sp.value FROM sample_parameters sp JOIN samples s ON s.id = "
      "sp.sample_id JOIN cells c ON c.id = s.cell_id JOIN parameters p ON p.id = sp.parameter_id "
      "ORDER BY c.cell_index, s.sample_index, p.parameter_index");
  bool p_row = p.Step();
  auto value = [&](int col) { return s.IsNull(col) ? std::nan("") : s.Double(col); };
  StoredRows cur;
  auto finish = [&] {
    if (cur.id < 0) return;
    // Its parameters: the rows of the other pass with its id (they come in the same order).
    while (p_row && p.Int(0) == cur.id) {
      cur.record.parameters.push_back(p.IsNull(1) ? std::nan("") : p.Double(1));
      p_row = p.Step();
    }
    visit(cur);
  };
  while (s.Step()) {
    const std::int64_t id = s.Int(0);
    if (id != cur.id) {
      finish();
      cur = StoredRows{};
      cur.id = id;
      SampleRecord& r = cur.record;
      r.cell_index = static_cast<int>(s.Int(1));
      r.sample_index = static_cast<int>(s.Int(2));
      cur.status = s.Text(3);
      r.ok = cur.status == "ok";
      r.error = s.Text(4);
      r.steps = s.Int(5);
      cur.a_r_type = s.Text(6);
      r.A_r = value(7);
      r.lift_off_steps = s.Int(8);
      r.max_contact_N = value(9);
      r.w_max_abs_deck = value(10);
      r.wall_s = value(11);
      if (!s.IsNull(12)) cur.checksum = s.Int(12);
      if (r.ok) {
        for (auto* v : {&r.daf, &r.dyn_max, &r.dyn_min, &r.sta_max, &r.sta_min})
          v->assign(static_cast<std::size_t>(ne), std::nan(""));
      }
      cur.present.assign(static_cast<std::size_t>(ne), 0);
      cur.part_seen.assign(static_cast<std::size_t>(parts), false);
    }
    if (s.IsNull(13)) continue;
    const std::int64_t part = s.Int(13);
    if (part < 0 || part >= parts || cur.part_seen[static_cast<std::size_t>(part)]) {
      ++cur.misplaced;
      continue;
    }
    cur.part_seen[static_cast<std::size_t>(part)] = true;
    SampleRecord& r = cur.record;
    for (int j = 0; j < k; ++j) {
      const int e = static_cast<int>(part) * k + j;
      const int col = 14 + 5 * j;
      int nulls = 0, reals = 0;
      for (int q = 0; q < 5; ++q) {
        nulls += s.Type(col + q) == SQLITE_NULL;
        reals += s.Type(col + q) == SQLITE_FLOAT && std::isfinite(s.Double(col + q));
      }
      if (e >= ne) {
        if (nulls != 5) ++cur.misplaced;
        continue;
      }
      if (nulls == 5) continue;  // not there: counted short
      ++cur.results;
      cur.present[static_cast<std::size_t>(e)] = reals == 5 ? 1 : 2;
      if (reals != 5) ++cur.wrong;
      if (!r.ok) continue;  // a failed sample's results: judged by the caller
      const std::size_t u = static_cast<std::size_t>(e);
      r.daf[u] = s.Double(col), r.dyn_max[u] = s.Double(col + 1), r.dyn_min[u] = s.Double(col + 2);
      r.sta_max[u] = s.Double(col + 3), r.sta_min[u] = s.Double(col + 4);
    }
  }
  finish();
}

void StudyStore::AddChecksums() {
  // A migrated file's digest and checksums (invariant 10), of the file as it is.
  digest_ = ConfigDigest(Study().config_json);
  db_->Prepare("UPDATE studies SET config_digest = ? WHERE id = ?")
      .Bind(1, digest_)
      .Bind(2, study_id_)
      .Run();
  Statement update = db_->Prepare("UPDATE samples SET checksum = ? WHERE id = ?");
  std::vector<std::pair<std::int64_t, std::int64_t>> sums;  // written after the read
  ForEachStoredSample([&](const StoredRows& row) {
    sums.emplace_back(row.id, SampleChecksum(digest_, row.record));
  });
  for (const auto& [id, sum] : sums) update.Bind(1, sum).Bind(2, id).Run();
}

std::vector<std::string> StudyStore::CheckInvariants() {
  std::vector<std::string> problems = foreign_;  // invariant 9
  {
    Statement s = db_->Prepare("PRAGMA integrity_check");
    while (s.Step()) {
      if (s.Text(0) != "ok") problems.push_back("integrity_check: " + s.Text(0));
    }
  }
  {
    Statement s = db_->Prepare("PRAGMA foreign_key_check");
    long n = 0;
    std::string first;
    while (s.Step()) {
      if (n++ == 0) first = s.Text(0) + " row " + std::to_string(s.Int(1)) + " -> " + s.Text(2);
    }
    if (n)
      problems.push_back("foreign keys: " + std::to_string(n) + " rows refer to nothing (" + first +
                         ")");
  }
  CheckStructure(&problems);
  if (!problems.empty()) return problems;
  // Invariant 10: the configuration's digest (a file of version 6; older ones have none).
  const bool checksums = version_ >= kSchemaVersion;
  if (checksums) {
    Statement d = db_->Prepare("SELECT config_digest, config_json FROM studies WHERE id = ?");
    d.Bind(1, study_id_);
    d.Step();
    if (d.IsNull(0) || d.Text(0) != ConfigDigest(d.Text(1)))
      problems.push_back(
          "studies.config_json is not the configuration its samples were computed from (its "
          "digest is not config_digest): the configuration, or the digest, was edited");
  }
  // Every sample: its status, its error, its results' rows, and every number a finite REAL, with
  // the DAF exactly the rule applied to the stored extremes (a flipped bit shows here), written
  // out here as the README states it, not taken from the engine: for a deflection
  // max(|dyn_max|, |dyn_min|) / max(|sta_max|, |sta_min|), > 0; for any other effect the static
  // extreme of larger magnitude, against the dynamic extreme of its sign (invariant 5). (A
  // version-1 file's magnitudes show as +-|w|: its daf = w_dyn_max_abs / w_sta_max_abs.) And,
  // in a file of version 6, its checksum (invariant 10).
  const std::size_t np = effect_id_.size();
  auto rule_holds = [&](std::size_t e, const SampleRecord& r) {
    const double daf = r.daf[e], dyn_max = r.dyn_max[e], dyn_min = r.dyn_min[e],
                 sta_max = r.sta_max[e], sta_min = r.sta_min[e];
    if (effect_kind_[e] == EffectKind::kDeflection)
      return daf == std::max(std::abs(dyn_max), std::abs(dyn_min)) /
                        std::max(std::abs(sta_max), std::abs(sta_min)) &&
             daf > 0;
    const double sta = std::abs(sta_max) >= std::abs(sta_min) ? sta_max : sta_min;
    return daf == (sta > 0 ? dyn_max : dyn_min) / sta;
  };
  long bad = 0;
  auto report = [&](const std::string& what) {
    if (bad++ < 20) problems.push_back(what);
  };
  const std::size_t nparameters = parameter_id_.size();
  ForEachStoredSample([&](const StoredRows& x) {
    const SampleRecord& r = x.record;
    const std::string at =
        "cell " + std::to_string(r.cell_index) + " sample " + std::to_string(r.sample_index) + ": ";
    if (x.status == "ok") {
      if (x.results != static_cast<long>(np))
        report(at + "has " + std::to_string(x.results) + " effects' results, not " +
               std::to_string(np));
      long wrong = x.wrong;
      for (std::size_t e = 0; e < np; ++e)
        if (x.present[e] == 1 && !rule_holds(e, r)) ++wrong;
      if (wrong > 0)
        report(at + std::to_string(wrong) +
               " results that are not finite numbers, or whose DAF is not the DAF rule applied "
               "to the stored extremes");
      if (r.steps < 1) report(at + "ok with no time step");
      if (!r.error.empty()) report(at + "ok, yet it has an error text (\"" + r.error + "\")");
    } else if (x.status == "failed") {
      if (x.results != 0) report(at + "failed, yet it has effects' results");
      if (r.error.empty()) report(at + "failed without its reason");
    } else {
      report(at + "status \"" + x.status + "\"");
    }
    if (x.misplaced > 0)
      report(at + std::to_string(x.misplaced) +
             " results rows of a part it cannot have, or twice, or numbers past its last effect");
    if (x.a_r_type != "real" && x.a_r_type != "integer") report(at + "A_r is not a number");
    // Invariant 4, counted here; the parameters' values are checked below.
    if (r.parameters.size() != nparameters)
      report(at + std::to_string(r.parameters.size()) + " drawn parameters, not " +
             std::to_string(nparameters));
    if (checksums && (!x.checksum || *x.checksum != SampleChecksum(digest_, r)))
      report(at +
             "its numbers are not those it was stored with (its checksum differs): a value "
             "of it, its place, or the configuration was edited");
  });
  if (bad > 20) problems.push_back(std::to_string(bad - 20) + " more problems with samples");
  // Every drawn parameter a finite number.
  {
    const char* const finite = " BETWEEN -1.7976931348623157e308 AND 1.7976931348623157e308";
    Statement p = db_->Prepare(
        "SELECT c.cell_index, s.sample_index FROM sample_parameters sp JOIN samples s ON s.id = "
        "sp.sample_id JOIN cells c ON c.id = s.cell_id WHERE NOT (typeof(sp.value) IN ('real', "
        "'integer') AND sp.value" +
        std::string(finite) + ") ORDER BY c.cell_index, s.sample_index LIMIT 20");
    while (p.Step())
      problems.push_back("cell " + std::to_string(p.Int(0)) + " sample " +
                         std::to_string(p.Int(1)) +
                         ": a drawn parameter that is not a finite "
                         "number");
  }
  const auto orphans =
      db_->QueryInt("SELECT COUNT(*) FROM samples WHERE cell_id NOT IN (SELECT id FROM cells)")
          .value_or(0);
  if (orphans) problems.push_back(std::to_string(orphans) + " samples of cells that are not there");
  // Invariant 7: a complete study holds every sample its cells need.
  if (Study().state == StudyState::kComplete) {
    Statement c = db_->Prepare(
        "SELECT c.cell_index, COALESCE(c.n_used, c.samples_budget), (SELECT COUNT(*) FROM samples "
        "WHERE cell_id = c.id AND sample_index < COALESCE(c.n_used, c.samples_budget)) FROM "
        "cells c WHERE c.study_id = ? ORDER BY c.cell_index");
    c.Bind(1, study_id_);
    while (c.Step()) {
      if (c.Int(2) != c.Int(1))
        problems.push_back("cell " + std::to_string(c.Int(0)) + ": " + std::to_string(c.Int(2)) +
                           " of its " + std::to_string(c.Int(1)) +
                           " samples in a study marked complete (samples were deleted)");
    }
  }
  return problems;
}

ProgressRow StudyStore::Progress() {
  ProgressRow p;
  for (const auto& c : Cells()) {
    ++p.cells;
    p.needed += c.n_used >= 0 ? c.n_used : c.samples_budget;
    if (c.n_used >= 0) ++p.stopped_cells;
  }
  p.done = SamplesDone();
  p.failed = db_->QueryInt("SELECT COUNT(*) FROM samples WHERE status = 'failed'").value_or(0);
  // Rate over the commits of the last 30 s (of this run: the log restarts counting at a resume).
  Statement s = db_->Prepare(
      "SELECT at_unix, samples_done FROM commits WHERE at_unix >= (SELECT MAX(at_unix) FROM "
      "commits) - 30 ORDER BY at_unix");
  double t0 = 0, t1 = 0;
  long d0 = 0, d1 = 0;
  bool first = true;
  while (s.Step()) {
    if (first) t0 = s.Double(0), d0 = static_cast<long>(s.Int(1)), first = false;
    t1 = s.Double(0), d1 = static_cast<long>(s.Int(1));
  }
  if (t1 > t0 && d1 > d0) p.rate = (d1 - d0) / (t1 - t0);
  return p;
}

std::vector<CellStatsRow> StudyStore::CellStatistics() {
  std::string statistics;
  for (const DafStatisticField& f : kDafStatisticFields) {
    statistics += ", s.";
    statistics += f.name;
  }
  Statement s = db_->Prepare(
      "SELECT c.cell_index, e.effect_index, c.road_class, c.load_path, c.traffic, e.label, "
      "c.speed_kmh, c.vehicle_mass_kg, e.kind, s.n" +
      statistics +
      " FROM cell_effect_stats s JOIN cells c ON c.id = s.cell_id JOIN effects e ON e.id = "
      "s.effect_id WHERE c.study_id = ? ORDER BY c.cell_index, e.effect_index");
  s.Bind(1, study_id_);
  std::vector<CellStatsRow> rows;
  auto value = [&](int col) { return s.IsNull(col) ? std::nan("") : s.Double(col); };
  while (s.Step()) {
    CellStatsRow r;
    r.cell_index = static_cast<int>(s.Int(0));
    r.effect_index = static_cast<int>(s.Int(1));
    r.road_class = s.Text(2);
    r.load_path = s.Text(3);
    r.traffic = s.Text(4);
    r.effect = s.Text(5);
    r.speed_kmh = s.Double(6);
    r.vehicle_mass_kg = s.Double(7);
    r.kind = KindOf(s.Text(8), r.effect);
    StatsRow& t = r.stats;
    t.cell_index = r.cell_index, t.effect_index = r.effect_index;
    t.n = static_cast<long>(s.Int(9));
    int column = 10;
    for (const DafStatisticField& f : kDafStatisticFields) t.*f.value = value(column++);
    rows.push_back(std::move(r));
  }
  return rows;
}

std::vector<EnvelopeRow> StudyStore::Envelope(const std::vector<CellStatsRow>& cells) {
  // Road classes in the order of their first cell, effects in effect order; cells without
  // samples (n = 0) take no part, as in daf_envelope.
  std::vector<std::string> roads;
  int effects = 0;
  for (const CellStatsRow& c : cells) {
    if (std::find(roads.begin(), roads.end(), c.road_class) == roads.end())
      roads.push_back(c.road_class);
    effects = std::max(effects, c.effect_index + 1);
  }
  auto better = [](double v, const CellStatsRow& c, double best, const CellStatsRow* at) {
    if (!at) return true;
    if (v != best) return v > best;
    if (c.speed_kmh != at->speed_kmh) return c.speed_kmh < at->speed_kmh;
    return c.cell_index < at->cell_index;
  };
  std::vector<EnvelopeRow> rows;
  for (const std::string& road : roads) {
    for (int e = 0; e < effects; ++e) {
      EnvelopeRow r;
      r.road_class = road;
      for (const CellStatsRow& c : cells) {
        if (c.road_class != road || c.effect_index != e || c.stats.n <= 0) continue;
        r.effect = c.effect, r.kind = c.kind;
        if (better(c.stats.mean, c, r.max_mean, r.at_max_mean))
          r.max_mean = c.stats.mean, r.at_max_mean = &c;
        if (better(c.stats.p95, c, r.max_p95, r.at_max_p95))
          r.max_p95 = c.stats.p95, r.at_max_p95 = &c;
        if (better(c.stats.max, c, r.max_daf, r.at_max_daf))
          r.max_daf = c.stats.max, r.at_max_daf = &c;
      }
      if (!r.at_max_mean) continue;
      r.speed_at_max_mean = r.at_max_mean->speed_kmh;
      r.speed_at_max_p95 = r.at_max_p95->speed_kmh;
      r.speed_at_max_daf = r.at_max_daf->speed_kmh;
      rows.push_back(r);
    }
  }
  return rows;
}

RoadSummaryRow StudyStore::RoadSummary(const std::string& road_class) {
  RoadSummaryRow r;
  Statement info = db_->Prepare(
      "SELECT MIN(c.A_r_nominal), SUM(samples_ok), SUM(samples_failed), "
      "SUM(lift_off_share * samples_ok) / NULLIF(SUM(samples_ok), 0) FROM cell_summary cs "
      "JOIN cells c ON c.study_id = cs.study_id AND c.cell_index = cs.cell_index WHERE "
      "cs.road_class = ?");
  info.Bind(1, road_class);
  if (info.Step()) {
    r.A_r_nominal = info.Double(0);
    r.samples_ok = static_cast<long>(info.Int(1));
    r.samples_failed = static_cast<long>(info.Int(2));
    r.lift_off_share = info.Double(3);
  }
  Statement speeds = db_->Prepare(
      "SELECT speed_kmh, SUM(lift_off_share * samples_ok) / NULLIF(SUM(samples_ok), 0) FROM "
      "cell_summary WHERE road_class = ? GROUP BY speed_kmh ORDER BY speed_kmh");
  speeds.Bind(1, road_class);
  while (speeds.Step()) r.lift_off_by_speed.emplace_back(speeds.Double(0), speeds.Double(1));
  return r;
}

}  // namespace bridgemc::storage

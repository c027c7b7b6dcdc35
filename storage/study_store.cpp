#include "study_store.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>

#include "schema.hpp"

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

void RemoveStudyFiles(const std::string& path) {
  std::error_code ec;
  for (const char* suffix : {"", "-wal", "-shm", "-journal"})
    std::filesystem::remove(path + suffix, ec);
}

}  // namespace

std::unique_ptr<StudyStore> StudyStore::Create(const std::string& path, const NewStudy& study,
                                               const char* vfs) {
  std::error_code ec;
  if (std::filesystem::exists(path, ec) && std::filesystem::file_size(path, ec) > 0)
    throw SqliteError(SQLITE_CANTOPEN, path + ": exists already");
  // Built under a temporary name and renamed into place when complete: rename() is atomic, so a
  // process killed at any moment leaves either no study file or a whole one, never a half-made
  // file that neither resume nor run --replace would touch. (Only the runner holding the run
  // lock creates files, so the temporary name is ours.)
  const std::string building = path + ".creating";
  RemoveStudyFiles(building);
  try {
    {
      Database db(building, Database::Mode::kReadWriteCreate, vfs);
      db.Exec("PRAGMA journal_mode = WAL");
      ConfigureConnection(db);
      Transaction tx(db);
      db.Exec(SchemaSql());
      db.Exec("PRAGMA application_id = " + std::to_string(kApplicationId));
      db.Exec("PRAGMA user_version = " + std::to_string(kSchemaVersion));
      long budget = 0;
      for (const auto& c : study.cells) budget += c.samples_budget;
      db.Prepare(
            "INSERT INTO studies (name, config_json, master_seed, program_version, state, "
            "samples_budget, created_at) VALUES (?, ?, ?, ?, 'pending', ?, ?)")
          .Bind(1, study.name)
          .Bind(2, study.config_json)
          .Bind(3, study.master_seed)
          .Bind(4, study.program_version)
          .Bind(5, static_cast<std::int64_t>(budget))
          .Bind(6, UtcNow())
          .Run();
      const std::int64_t id = db.LastInsertId();
      Statement cell = db.Prepare(
          "INSERT INTO cells (study_id, cell_index, road_class, A_r_nominal, speed_kmh, load_path, "
          "load_path_y, vehicle_mass_kg, samples_budget) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?)");
      for (const auto& c : study.cells) {
        cell.Bind(1, id).Bind(2, c.cell_index).Bind(3, c.road_class).Bind(4, c.A_r_nominal);
        cell.Bind(5, c.speed_kmh).Bind(6, c.load_path).Bind(7, c.load_path_y);
        cell.Bind(8, c.vehicle_mass_kg).Bind(9, c.samples_budget).Run();
      }
      Statement point = db.Prepare(
          "INSERT INTO points (study_id, point_index, label, x, y) VALUES (?, ?, ?, ?, ?)");
      for (const auto& p : study.points)
        point.Bind(1, id).Bind(2, p.point_index).Bind(3, p.label).Bind(4, p.x).Bind(5, p.y).Run();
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
  return Open(path, false, vfs);
}

std::unique_ptr<StudyStore> StudyStore::Open(const std::string& path, bool read_only,
                                             const char* vfs) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec))
    throw SqliteError(SQLITE_CANTOPEN, path + ": no such file");
  auto db = std::make_unique<Database>(
      path, read_only ? Database::Mode::kReadOnly : Database::Mode::kReadWrite, vfs);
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
  if (version != kSchemaVersion)
    throw SqliteError(SQLITE_NOTADB,
                      path + ": study file of schema version " + std::to_string(version) +
                          ", this bridgemc reads version " + std::to_string(kSchemaVersion));
  if (!read_only) ConfigureConnection(*db);
  std::unique_ptr<StudyStore> store(new StudyStore(std::move(db)));
  store->LoadIds();
  return store;
}

void StudyStore::LoadIds() {
  Statement s = db_->Prepare("SELECT id FROM studies ORDER BY id LIMIT 1");
  if (!s.Step()) throw SqliteError(SQLITE_NOTADB, db_->path() + ": holds no study");
  study_id_ = s.Int(0);
  Statement c = db_->Prepare("SELECT cell_index, id FROM cells WHERE study_id = ?");
  c.Bind(1, study_id_);
  while (c.Step()) cell_id_[static_cast<int>(c.Int(0))] = c.Int(1);
  Statement p =
      db_->Prepare("SELECT point_index, id FROM points WHERE study_id = ? ORDER BY point_index");
  p.Bind(1, study_id_);
  while (p.Step()) point_id_.push_back(p.Int(1));
}

StudyRow StudyStore::Study() {
  Statement s = db_->Prepare(
      "SELECT id, name, config_json, master_seed, program_version, state, samples_budget, "
      "created_at, "
      "started_at, finished_at, runner_pid, runner_host, last_error FROM studies WHERE id = ?");
  s.Bind(1, study_id_);
  s.Step();
  StudyRow r;
  r.id = s.Int(0);
  r.name = s.Text(1);
  r.config_json = s.Text(2);
  r.master_seed = s.Int(3);
  r.program_version = s.Text(4);
  r.state = s.Text(5);
  r.samples_budget = s.Int(6);
  r.created_at = s.Text(7);
  r.started_at = s.Text(8);
  r.finished_at = s.Text(9);
  r.runner_pid = s.Int(10);
  r.runner_host = s.Text(11);
  r.last_error = s.Text(12);
  return r;
}

std::vector<CellRow> StudyStore::Cells() {
  Statement s = db_->Prepare(
      "SELECT id, cell_index, road_class, A_r_nominal, speed_kmh, load_path, load_path_y, "
      "vehicle_mass_kg, "
      "samples_budget, state, n_used FROM cells WHERE study_id = ? ORDER BY cell_index");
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
    cells.push_back(c);
  }
  return cells;
}

std::vector<PointRow> StudyStore::Points() {
  Statement s = db_->Prepare(
      "SELECT id, point_index, label, x, y FROM points WHERE study_id = ? ORDER BY point_index");
  s.Bind(1, study_id_);
  std::vector<PointRow> points;
  while (s.Step())
    points.push_back({s.Int(0), static_cast<int>(s.Int(1)), s.Text(2), s.Double(3), s.Double(4)});
  return points;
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

void StudyStore::MarkState(const std::string& state, const std::string& error) {
  Statement s = db_->Prepare(
      "UPDATE studies SET state = ?, finished_at = CASE WHEN ? = 'complete' THEN ? ELSE "
      "finished_at END, "
      "last_error = ? WHERE id = ?");
  s.Bind(1, state).Bind(2, state).Bind(3, UtcNow());
  if (error.empty()) {
    s.BindNull(4);
  } else {
    s.Bind(4, error);
  }
  s.Bind(5, study_id_).Run();
}

std::map<int, std::vector<StudyStore::StoredSample>> StudyStore::LoadSamples() {
  // One ordered pass: a failed sample has no sample_points and comes back as a single row.
  Statement s = db_->Prepare(
      "SELECT c.cell_index, s.sample_index, s.status = 'ok', p.point_index, sp.daf FROM samples s "
      "JOIN cells c ON c.id = s.cell_id LEFT JOIN sample_points sp ON sp.sample_id = s.id "
      "LEFT JOIN points p ON p.id = sp.point_id WHERE c.study_id = ? "
      "ORDER BY c.cell_index, s.sample_index, p.point_index");
  s.Bind(1, study_id_);
  std::map<int, std::vector<StoredSample>> out;
  const std::size_t np = point_id_.size();
  while (s.Step()) {
    auto& cell = out[static_cast<int>(s.Int(0))];
    const int index = static_cast<int>(s.Int(1));
    if (cell.empty() || cell.back().index != index) {
      cell.push_back({index, s.Int(2) != 0, {}});
      if (cell.back().ok) cell.back().daf.assign(np, 0.0);
    }
    if (!s.IsNull(3)) cell.back().daf.at(static_cast<std::size_t>(s.Int(3))) = s.Double(4);
  }
  return out;
}

long StudyStore::SamplesDone() {
  Statement s = db_->Prepare(
      "SELECT COUNT(*) FROM samples s JOIN cells c ON c.id = s.cell_id WHERE c.study_id = ?");
  s.Bind(1, study_id_);
  s.Step();
  return static_cast<long>(s.Int(0));
}

void StudyStore::CommitBatch(const std::vector<SampleRecord>& samples,
                             const std::vector<StopDecision>& stops) {
  Transaction tx(*db_);
  Statement ins = db_->Prepare(
      "INSERT INTO samples (cell_id, sample_index, A_r, status, error, lift_off_steps, "
      "max_contact_N, "
      "w_max_abs_deck, steps, wall_s) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?) "
      "ON CONFLICT (cell_id, sample_index) DO NOTHING");
  Statement pt = db_->Prepare(
      "INSERT INTO sample_points (sample_id, point_id, daf, w_dyn_max_abs, w_sta_max_abs) VALUES "
      "(?, ?, ?, ?, ?)");
  for (const SampleRecord& r : samples) {
    ins.Bind(1, cell_id_.at(r.cell_index))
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
    ins.Run();
    if (sqlite3_changes(db_->handle()) == 0 || !r.ok) continue;  // already stored, or no numbers
    const std::int64_t id = db_->LastInsertId();
    for (std::size_t p = 0; p < point_id_.size(); ++p) {
      pt.Bind(1, id)
          .Bind(2, point_id_[p])
          .Bind(3, r.daf[p])
          .Bind(4, r.w_dyn_max_abs[p])
          .Bind(5, r.w_sta_max_abs[p])
          .Run();
    }
  }
  for (const StopDecision& s : stops) {
    const std::int64_t cell = cell_id_.at(s.cell_index);
    db_->Prepare("UPDATE cells SET state = 'stopped', n_used = ? WHERE id = ?")
        .Bind(1, s.n_used)
        .Bind(2, cell)
        .Run();
    db_->Prepare("DELETE FROM samples WHERE cell_id = ? AND sample_index >= ?")
        .Bind(1, cell)
        .Bind(2, s.n_used)
        .Run();
  }
  db_->Prepare(
         "INSERT INTO commits (study_id, at_unix, samples_done) SELECT ?, ?, COUNT(*) FROM samples "
         "s "
         "JOIN cells c ON c.id = s.cell_id WHERE c.study_id = ?")
      .Bind(1, study_id_)
      .Bind(2, UnixNow())
      .Bind(3, study_id_)
      .Run();
  tx.Commit();
}

void StudyStore::ReplaceStatistics(const std::vector<StatsRow>& rows) {
  Transaction tx(*db_);
  db_->Prepare(
         "DELETE FROM cell_point_stats WHERE cell_id IN (SELECT id FROM cells WHERE study_id = ?)")
      .Bind(1, study_id_)
      .Run();
  Statement ins = db_->Prepare(
      "INSERT INTO cell_point_stats (cell_id, point_id, n, mean, std, ci95_low, ci95_high, p50, "
      "p90, p95, p99, max) "
      "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
  auto bind = [&](int i, double v) {
    if (std::isfinite(v)) {
      ins.Bind(i, v);
    } else {
      ins.BindNull(i);
    }
  };
  for (const StatsRow& r : rows) {
    ins.Bind(1, cell_id_.at(r.cell_index))
        .Bind(2, point_id_.at(r.point_index))
        .Bind(3, static_cast<std::int64_t>(r.n));
    bind(4, r.mean);
    bind(5, r.std);
    bind(6, r.ci95_low);
    bind(7, r.ci95_high);
    bind(8, r.p50);
    bind(9, r.p90);
    bind(10, r.p95);
    bind(11, r.p99);
    bind(12, r.max);
    ins.Run();
  }
  tx.Commit();
}

}  // namespace bridgemc::storage

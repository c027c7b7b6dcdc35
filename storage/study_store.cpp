#include "study_store.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>

#include "migrations.hpp"
#include "sample_checksum.hpp"
#include "schema.hpp"
#include "schema_objects.hpp"
#include "study_file.hpp"

namespace bridgemc::storage {

namespace {

void ConfigureConnection(Database& db) {
  db.Exec("PRAGMA foreign_keys = ON");
  db.Exec("PRAGMA synchronous = FULL");
}

// A file and its journals (study_file.hpp, invariant 2: the one list of them).
void RemoveStudyFiles(const std::string& path) {
  std::error_code ec;
  std::filesystem::remove(path, ec);
  for (const char* suffix : kJournalSuffixes) std::filesystem::remove(path + suffix, ec);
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
  store->context_.version = static_cast<int>(version);
  store->context_.foreign = std::move(foreign);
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
    // it first); version 7 the envelope's tie rule. The views are made again, and the file is of
    // the current version from then on (its pages keep their size). One transaction: a file that
    // fails its checks is left as it was.
    Transaction tx(*store->db_);
    MigrateSchema(store->context_);
    store->checks_.CheckStructure(&problems);
    if (!problems.empty()) refuse();
    store->LoadIds();
    if (version < kChecksumVersion) AddChecksums(store->context_, store->reader_);
    tx.Commit();
  } else {
    store->checks_.CheckStructure(&problems);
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

void StudyStore::LoadIds() {
  StudyContext& c = context_;
  Statement s = c.db.Prepare("SELECT id FROM studies ORDER BY id LIMIT 1");
  if (!s.Step()) throw SqliteError(SQLITE_NOTADB, c.db.path() + ": holds no study");
  c.study_id = s.Int(0);
  Statement cells = c.db.Prepare(
      "SELECT cell_index, id, samples_budget FROM cells WHERE study_id = ? ORDER BY cell_index");
  cells.Bind(1, c.study_id);
  while (cells.Step()) {
    c.cell_id[static_cast<int>(cells.Int(0))] = cells.Int(1);
    c.cell_budget.push_back(static_cast<int>(cells.Int(2)));
  }
  for (const ParameterRow& p : reader_.Parameters()) c.parameter_id.push_back(p.id);
  if (c.version >= kChecksumVersion)
    c.digest = reader_.Study().config_digest;  // NULL (a migration's, until AddChecksums): ""
  for (const EffectRow& e : reader_.Effects()) {
    c.effect_id.push_back(e.id);
    c.effect_kind.push_back(e.kind);
  }
}

Statement StudyStore::Query(const std::string& sql) {
  Statement s = db_->Prepare(sql);
  if (!s.ReadOnly())
    throw SqliteError(SQLITE_MISUSE, db_->path() + ": a query that would write: " + sql);
  return s;
}

std::optional<std::int64_t> StudyStore::QueryInt(const std::string& sql) {
  return Database::FirstInt(Query(sql));
}

StudyStore::StudyStore(std::unique_ptr<Database> db)
    : db_(std::move(db)),
      context_(*db_),
      reader_(context_),
      writer_(context_, reader_),
      checks_(context_, reader_),
      queries_(context_, reader_) {}
StudyStore::~StudyStore() = default;

}  // namespace bridgemc::storage

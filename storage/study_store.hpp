// The study file: creating it, opening it safely, and the parts that read and write it, each
// over the one connection this store owns and never hands out: reader() (rows and samples),
// writer() (lifecycle, samples, statistics), checks() (schema.hpp's invariants), queries()
// (status and report); migrations.hpp brings an older file up to date when it is opened for
// writing. The schema and its invariants are in schema.hpp; these files keep them.
//
// A file is checked before it is trusted. Open() refuses (SqliteError, SQLITE_CORRUPT or
// SQLITE_NOTADB) a file whose structure or cheap invariants are broken: a missing table or column,
// not exactly one study, an unknown state, cells or points that are not numbered 0..n-1, a sample
// index outside its cell's budget. reader().ForEachCellSamples() checks every row it reads.
// checks().CheckInvariants() makes the full pass (SQLite's integrity check, foreign keys, every
// sample and its points) for `study verify`. No edited or damaged file makes the program crash: it
// says what is wrong.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "sqlite_db.hpp"
#include "store_checks.hpp"
#include "study_context.hpp"
#include "study_queries.hpp"
#include "study_reader.hpp"
#include "study_rows.hpp"
#include "study_writer.hpp"

namespace bridgemc::storage {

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

  // The file's schema version: kSchemaVersion, or 1 to 5 for a read-only file of an older
  // bridgemc (a file of version 2 to 5 opened for writing is brought to kSchemaVersion).
  int schema_version() const { return context_.version; }
  // The version this connection migrated the file from when it opened it (0: none): its
  // statistics then lack what the newer version adds until they are recomputed.
  int migrated_from() const { return context_.migrated_from; }
  // The schema objects of the file that bridgemc did not make (invariant 9), one line each.
  const std::vector<std::string>& foreign_objects() const { return context_.foreign; }
  // The leftovers of a removed study that Create removed (study_file.hpp, invariant 3).
  const std::vector<std::string>& leftovers_removed() const { return leftovers_; }
  // The file's path as it was opened.
  const std::string& path() const { return db_->path(); }
  // Whether `path` still names the file this store opened (not removed or replaced since).
  bool IsAt(const std::string& path) const;

  // SQL over the study as bridgemc shows it (its views; an older file through this connection's
  // temporary views), for a caller that queries the file: a statement that reads only
  // (SQLITE_MISUSE for one that would write: the store's writes are its writer's).
  Statement Query(const std::string& sql);
  std::optional<std::int64_t> QueryInt(const std::string& sql);

  // The parts, by job.
  StudyReader& reader() { return reader_; }
  StudyWriter& writer() { return writer_; }
  StoreChecks& checks() { return checks_; }
  StudyQueries& queries() { return queries_; }

  ~StudyStore();

 private:
  explicit StudyStore(std::unique_ptr<Database> db);
  void LoadIds();
  std::unique_ptr<Database> db_;
  StudyContext context_;
  StudyReader reader_;
  StudyWriter writer_;  // its statements finalized before db_ closes
  StoreChecks checks_;
  StudyQueries queries_;
  std::vector<std::string> leftovers_;         // removed by Create
  unsigned long long device_ = 0, inode_ = 0;  // the file opened
};

}  // namespace bridgemc::storage

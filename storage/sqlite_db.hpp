// A thin RAII layer over the SQLite C API: a connection, prepared statements, transactions.
// Every failure throws SqliteError carrying SQLite's result code and what was being done, so
// callers can tell a full disk or a read-only file from a bug.
#pragma once

#include <sqlite3.h>

#include <chrono>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>

namespace bridgemc::storage {

class SqliteError : public std::runtime_error {
 public:
  SqliteError(int code, const std::string& what) : std::runtime_error(what), code_(code) {}
  int code() const { return code_; }
  // Primary result codes for the conditions a study must stop cleanly on.
  bool disk_full() const { return (code_ & 0xff) == SQLITE_FULL; }
  bool read_only() const { return (code_ & 0xff) == SQLITE_READONLY; }
  bool io_error() const { return (code_ & 0xff) == SQLITE_IOERR; }
  bool not_a_database() const { return (code_ & 0xff) == SQLITE_NOTADB; }
  bool corrupt() const { return (code_ & 0xff) == SQLITE_CORRUPT; }

 private:
  int code_;
};

class Statement {
 public:
  Statement(sqlite3* db, const std::string& sql);
  ~Statement();
  Statement(Statement&& o) noexcept : db_(o.db_), stmt_(o.stmt_), sql_(std::move(o.sql_)) {
    o.stmt_ = nullptr;
  }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  // Bind by 1-based index; returns *this for chaining.
  Statement& Bind(int i, double v);
  Statement& Bind(int i, std::int64_t v);
  Statement& Bind(int i, int v) { return Bind(i, static_cast<std::int64_t>(v)); }
  Statement& Bind(int i, const std::string& v);
  Statement& BindNull(int i);
  // A value as another statement returned it, of whatever type (sqlite3_bind_value copies it).
  Statement& Bind(int i, const sqlite3_value* v);
  // Steps once: true while a row is available, false when done. Throws on error.
  bool Step();
  // Runs a statement that returns no rows, then resets it (and clears its bindings) for reuse,
  // also when it fails.
  void Run();
  void Reset();

  double Double(int col) const { return sqlite3_column_double(stmt_, col); }
  std::int64_t Int(int col) const { return sqlite3_column_int64(stmt_, col); }
  std::string Text(int col) const;
  bool IsNull(int col) const { return sqlite3_column_type(stmt_, col) == SQLITE_NULL; }
  // Whether the statement leaves the file as it is (sqlite3_stmt_readonly).
  bool ReadOnly() const { return sqlite3_stmt_readonly(stmt_) != 0; }
  // SQLITE_INTEGER, SQLITE_FLOAT, SQLITE_TEXT, SQLITE_BLOB or SQLITE_NULL.
  int Type(int col) const { return sqlite3_column_type(stmt_, col); }
  // The column's value, valid until the next Step or Reset (sqlite3_value_dup to keep it).
  sqlite3_value* Value(int col) const { return sqlite3_column_value(stmt_, col); }

 private:
  void Check(int rc, const char* what) const;
  sqlite3* db_;
  sqlite3_stmt* stmt_ = nullptr;
  std::string sql_;
};

// How a connection waits for another's lock (SQLITE_BUSY: another program's open write
// transaction, a sqlite3 shell's BEGIN): it retries with back-off, says once after
// `warn_after_s` that it is waiting (a study's writer would otherwise seem hung, and 0.9 gave up
// after 10 s and stopped the study without a word), and gives up after `limit_s`, when the
// statement fails with SQLITE_BUSY naming the file. Process-wide; tests shorten it.
struct BusyWait {
  double warn_after_s = 10;
  double limit_s = 600;
  // Receives the message; null: standard error.
  void (*warn)(const std::string& message) = nullptr;
};
void SetBusyWait(const BusyWait& wait);
const BusyWait& CurrentBusyWait();

class Database {
 public:
  // kImmutable: read-only media with no journal beside the file (study_file.hpp): opened with
  // SQLite's immutable flag, so that nothing (no -shm) is made beside it and nothing is locked.
  enum class Mode { kReadWriteCreate, kReadWrite, kReadOnly, kImmutable };
  // vfs: the name of a registered SQLite VFS (tests inject faults through one), or null.
  Database(const std::string& path, Mode mode, const char* vfs = nullptr);
  ~Database();
  Database(const Database&) = delete;
  Database& operator=(const Database&) = delete;

  void Exec(const std::string& sql);
  Statement Prepare(const std::string& sql) { return Statement(db_, sql); }
  // The single value of a one-row query, or nullopt when there is no row.
  std::optional<std::int64_t> QueryInt(const std::string& sql) { return FirstInt(Prepare(sql)); }
  // The first column of a statement's first row, as an integer (nothing: no row, or NULL).
  static std::optional<std::int64_t> FirstInt(Statement s);
  std::int64_t LastInsertId() const { return sqlite3_last_insert_rowid(db_); }
  sqlite3* handle() const { return db_; }
  bool read_only() const { return sqlite3_db_readonly(db_, "main") == 1; }
  const std::string& path() const { return path_; }

 private:
  // sqlite3_busy_handler's callback (BusyWait): 1 to retry, 0 to give up.
  static int OnBusy(void* self, int count);
  sqlite3* db_ = nullptr;
  std::string path_;
  std::chrono::steady_clock::time_point busy_since_;
  bool busy_warned_ = false;
};

// BEGIN IMMEDIATE ... COMMIT; rolls back when destroyed uncommitted (an exception on the way).
class Transaction {
 public:
  explicit Transaction(Database& db);
  ~Transaction();
  void Commit();

 private:
  Database& db_;
  bool done_ = false;
};

}  // namespace bridgemc::storage

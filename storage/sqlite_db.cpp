#include "sqlite_db.hpp"

#include <algorithm>
#include <cstdio>
#include <thread>

namespace bridgemc::storage {

namespace {
[[noreturn]] void Throw(sqlite3* db, int rc, const std::string& what) {
  const char* msg = db ? sqlite3_errmsg(db) : sqlite3_errstr(rc);
  throw SqliteError(db ? sqlite3_extended_errcode(db) : rc,
                    what + ": " + (msg ? msg : sqlite3_errstr(rc)));
}
}  // namespace

Statement::Statement(sqlite3* db, const std::string& sql) : db_(db), sql_(sql) {
  const int rc = sqlite3_prepare_v2(db, sql.c_str(), -1, &stmt_, nullptr);
  if (rc != SQLITE_OK) Throw(db, rc, "preparing \"" + sql.substr(0, 60) + "\"");
}

Statement::~Statement() { sqlite3_finalize(stmt_); }

void Statement::Check(int rc, const char* what) const {
  if (rc != SQLITE_OK) Throw(db_, rc, std::string(what) + " for \"" + sql_.substr(0, 60) + "\"");
}

Statement& Statement::Bind(int i, double v) {
  Check(sqlite3_bind_double(stmt_, i, v), "binding");
  return *this;
}
Statement& Statement::Bind(int i, std::int64_t v) {
  Check(sqlite3_bind_int64(stmt_, i, v), "binding");
  return *this;
}
Statement& Statement::Bind(int i, const std::string& v) {
  Check(sqlite3_bind_text(stmt_, i, v.c_str(), static_cast<int>(v.size()), SQLITE_TRANSIENT),
        "binding");
  return *this;
}
Statement& Statement::Bind(int i, const sqlite3_value* v) {
  Check(sqlite3_bind_value(stmt_, i, v), "binding");
  return *this;
}
Statement& Statement::BindNull(int i) {
  Check(sqlite3_bind_null(stmt_, i), "binding");
  return *this;
}

bool Statement::Step() {
  const int rc = sqlite3_step(stmt_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  Throw(db_, rc, "running \"" + sql_.substr(0, 60) + "\"");
}

void Statement::Run() {
  // Reset on failure too: a statement kept for reuse (the writer's) must not stay mid-step.
  try {
    while (Step()) {
    }
  } catch (...) {
    Reset();
    throw;
  }
  Reset();
}

void Statement::Reset() {
  sqlite3_reset(stmt_);
  sqlite3_clear_bindings(stmt_);
}

std::string Statement::Text(int col) const {
  const unsigned char* t = sqlite3_column_text(stmt_, col);
  return t ? reinterpret_cast<const char*>(t) : "";
}

Database::Database(const std::string& path, Mode mode, const char* vfs) : path_(path) {
  // NOFOLLOW: a symbolic link as the database path is refused here; the command line resolves
  // one to its target before it opens (and locks) anything.
  int flags = SQLITE_OPEN_FULLMUTEX | SQLITE_OPEN_NOFOLLOW;
  switch (mode) {
    case Mode::kReadWriteCreate:
      flags |= SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE;
      break;
    case Mode::kReadWrite:
      flags |= SQLITE_OPEN_READWRITE;
      break;
    case Mode::kReadOnly:
      flags |= SQLITE_OPEN_READONLY;
      break;
    case Mode::kImmutable:
      break;
  }
  std::string name = path;
  if (mode == Mode::kImmutable) {
    flags |= SQLITE_OPEN_READONLY | SQLITE_OPEN_URI;
    // A URI: '%', '?' and '#' of the path percent-encoded.
    name = "file:";
    for (char c : path) {
      if (c == '%' || c == '?' || c == '#') {
        char hex[4];
        std::snprintf(hex, sizeof hex, "%%%02X", static_cast<unsigned char>(c));
        name += hex;
      } else {
        name += c;
      }
    }
    name += "?immutable=1";
  }
  const int rc = sqlite3_open_v2(name.c_str(), &db_, flags, vfs);
  if (rc != SQLITE_OK) {
    const std::string msg = db_ ? sqlite3_errmsg(db_) : sqlite3_errstr(rc);
    const int code = db_ ? sqlite3_extended_errcode(db_) : rc;
    sqlite3_close(db_);
    db_ = nullptr;
    throw SqliteError(code, path + ": " + msg);
  }
  sqlite3_extended_result_codes(db_, 1);
  sqlite3_busy_handler(db_, &Database::OnBusy, this);
}

namespace {
BusyWait g_busy_wait;
}  // namespace

void SetBusyWait(const BusyWait& wait) { g_busy_wait = wait; }
const BusyWait& CurrentBusyWait() { return g_busy_wait; }

int Database::OnBusy(void* self, int count) {
  auto* d = static_cast<Database*>(self);
  const auto now = std::chrono::steady_clock::now();
  if (count == 0) d->busy_since_ = now, d->busy_warned_ = false;
  const double waited = std::chrono::duration<double>(now - d->busy_since_).count();
  const BusyWait& w = g_busy_wait;
  if (waited >= w.limit_s) return 0;
  if (!d->busy_warned_ && waited >= w.warn_after_s) {
    d->busy_warned_ = true;
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.0f s", waited);
    const std::string message =
        d->path_ + ": another connection has held a lock on the file for " + buf +
        " (an open write transaction: a sqlite3 shell's BEGIN, another program); waiting for it, "
        "up to " +
        std::to_string(static_cast<long>(w.limit_s)) + " s in all";
    if (w.warn) {
      w.warn(message);
    } else {
      std::fprintf(stderr, "bridgemc: warning: %s\n", message.c_str());
    }
  }
  // Back-off: 1 ms doubling to 100 ms.
  const int ms = count < 7 ? 1 << count : 100;
  std::this_thread::sleep_for(std::chrono::milliseconds(std::min(ms, 100)));
  return 1;
}

Database::~Database() { sqlite3_close_v2(db_); }

void Database::Exec(const std::string& sql) {
  char* err = nullptr;
  const int rc = sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &err);
  if (rc != SQLITE_OK) {
    const std::string msg = err ? err : sqlite3_errstr(rc);
    sqlite3_free(err);
    throw SqliteError(sqlite3_extended_errcode(db_), path_ + ": " + msg);
  }
}

std::optional<std::int64_t> Database::FirstInt(Statement s) {
  if (!s.Step() || s.IsNull(0)) return std::nullopt;
  return s.Int(0);
}

Transaction::Transaction(Database& db) : db_(db) { db_.Exec("BEGIN IMMEDIATE"); }

Transaction::~Transaction() {
  if (!done_) sqlite3_exec(db_.handle(), "ROLLBACK", nullptr, nullptr, nullptr);
}

void Transaction::Commit() {
  db_.Exec("COMMIT");
  done_ = true;
}

}  // namespace bridgemc::storage

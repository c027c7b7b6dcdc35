#include "study_service.hpp"

#include <unistd.h>

#include <filesystem>
#include <optional>

#include "bridgemc/config_error.hpp"
#include "bridgemc/input_file.hpp"
#include "interrupt.hpp"
#include "lifecycle.hpp"
#include "run_lock.hpp"
#include "study_verify.hpp"

namespace bridgemc::study {

namespace {

using storage::SqliteError;
using storage::StudyStore;

ServiceResult Result(Outcome outcome, std::string message) {
  ServiceResult r;
  r.outcome = outcome;
  r.message = std::move(message);
  return r;
}

// Lock, run, final state: what run and resume share once the file is open.
ServiceResult Execute(StudyStore& store, const StudyConfig& config, const StudyPlan& plan,
                      const std::string& db, const ServiceOptions& options) {
  RunOptions opt;
  opt.threads = options.threads;
  opt.batch = options.batch;
  opt.tty = options.tty;
  opt.out = options.out;
  opt.resume_command = "bridgemc study resume --db " + db;
  store.writer().MarkRunning(getpid(), HostName());
  ServiceResult r;
  r.report =
      options.run ? options.run(store, config, plan, opt) : RunStudy(store, config, plan, opt);
  r.message = r.report.message;
  r.outcome = r.report.outcome;
  // The lock keeps other bridgemc processes away, not `rm`: a file removed or replaced under a
  // running study took its results with it, and "complete" would be a lie.
  if (!store.IsAt(db))
    return Result(Outcome::kFileError,
                  db + ": the study file was removed or replaced while this run had it open; "
                       "its results went with it");
  return r;
}

ServiceResult Locked(const RunLock::Attempt& a, const std::string& db) {
  if (a.outcome == RunLock::Outcome::kHeld)
    return Result(Outcome::kHeld,
                  db + " is being run already (" + a.message + "); not starting a second run");
  return Result(Outcome::kFileError, a.message);
}

// A signal before the study started (during validation, planning or the checks of the file):
// exit 130, the file as it was.
bool Interrupted(ServiceResult* r) {
  if (PendingSignal() == 0) return false;
  *r = Result(Outcome::kInterrupted,
              SignalReason(PendingSignal()) + " before the study started; nothing was written");
  return true;
}

// The study file's own lock against the file opened (run_lock.hpp, invariant 3).
std::optional<ServiceResult> Replaced(const RunLock& lock, const StudyStore& store,
                                      const std::string& db) {
  if (lock.Holds(db) && store.IsAt(db)) return std::nullopt;
  return Result(Outcome::kFileError,
                db + ": the study file was replaced while it was being opened; not writing it");
}

// study_service.hpp: resume refuses a file that verify rejects.
std::optional<ServiceResult> Damaged(StudyStore& store, const std::string& db) {
  const VerifyReport v = VerifyStudy(store);
  if (v.problems.empty()) return std::nullopt;
  std::string what = db + ": a damaged or edited study file: " + v.problems.front();
  if (v.problems.size() > 1) what += " (and " + std::to_string(v.problems.size() - 1) + " more)";
  return Result(Outcome::kFileError, what + "; see bridgemc study verify --db " + db);
}

}  // namespace

ServiceResult RunNewStudy(const std::string& study_file, const std::string& db_arg, bool replace,
                          const ServiceOptions& options) {
  SignalGuard signals;  // from here on a signal ends the command with exit 130
  std::string db;
  try {
    db = ResolveStudyPath(db_arg);
  } catch (const SqliteError& e) {
    return Result(Outcome::kFileError, e.what());
  }
  // Everything is checked before the file is touched: an invalid study writes nothing.
  Json resolved;
  const StudyConfig config = LoadStudyConfig(study_file, &resolved);
  // The study is written neither over one of its inputs nor over a companion of another file
  // (storage/study_file.hpp, invariant 2); a study there already is handled below.
  if (const std::string input = InputConflict(db, db_arg); !input.empty())
    throw ConfigError("--db", input + " of this study; a study is never written over its inputs");
  if (const std::string conflict = storage::OutputConflict(db, /*database_allowed=*/true);
      !conflict.empty())
    throw ConfigError("--db", conflict);
  const StudyPlan plan(config);
  RequireMemory(PlannedMemoryBytes(config.base, options.threads, 0), "--threads");
  if (options.on_warnings) options.on_warnings(plan.warnings());
  if (ServiceResult r; Interrupted(&r)) return r;
  // storage/study_file.hpp, invariant 5: a file that is no study is refused before the lock.
  if (const std::string problem = storage::NotAStudyFile(db, /*may_be_missing=*/true);
      !problem.empty())
    return Result(Outcome::kFileError, problem + "; not overwriting it");

  RunLock::Attempt lock = RunLock::TryAcquire(db);
  if (!lock.lock) return Locked(lock, db);
  try {
    // Under the lock: no other bridgemc process can start or replace this study meanwhile.
    std::error_code ec;
    if (std::filesystem::exists(db, ec) && std::filesystem::file_size(db, ec) > 0) {
      std::string name;
      try {
        name = StudyStore::Open(db, true)->reader().Study().name;
      } catch (const SqliteError& e) {
        return Result(Outcome::kFileError, std::string(e.what()) + "; not overwriting it");
      }
      if (!replace)
        return Result(Outcome::kBadInput,
                      db + " holds study \"" + name +
                          "\" already; resume it with bridgemc study resume --db " + db +
                          ", or pass --replace to start afresh");
      std::filesystem::remove(db, ec);
      for (const char* suffix : storage::kJournalSuffixes) std::filesystem::remove(db + suffix, ec);
    }
    if (ServiceResult r; Interrupted(&r)) return r;
    std::string lock_error;
    auto store = StudyStore::Create(
        db, DescribeNewStudy(config, plan.runner().config().effects, resolved.dump()), nullptr,
        [&] { lock_error = lock.lock->LockStudyFile(db); });
    if (!lock_error.empty()) return Result(Outcome::kFileError, lock_error);
    if (auto r = Replaced(*lock.lock, *store, db)) return *r;
    if (options.on_warnings && !store->leftovers_removed().empty()) {
      std::vector<std::string> w;
      for (const std::string& f : store->leftovers_removed())
        w.push_back(f + ": removed, left by a study that was removed from " + db +
                    " (SQLite would have read it as the new study's journal)");
      options.on_warnings(w);
    }
    return Execute(*store, config, plan, db, options);
  } catch (const SqliteError& e) {
    return Result(Outcome::kFileError, e.what());
  }
}

ServiceResult ResumeStudy(const std::string& db_arg, const ServiceOptions& options) {
  SignalGuard signals;  // from here on a signal ends the command with exit 130
  std::string db;
  try {
    db = ResolveStudyPath(db_arg);
  } catch (const SqliteError& e) {
    return Result(Outcome::kFileError, e.what());
  }
  // storage/study_file.hpp, invariant 5: a missing file or one that is no study is refused
  // before the lock.
  if (const std::string problem = storage::NotAStudyFile(db, /*may_be_missing=*/false);
      !problem.empty())
    return Result(Outcome::kFileError, problem);
  RunLock::Attempt lock = RunLock::TryAcquire(db);
  if (!lock.lock) return Locked(lock, db);
  try {
    // A file that `study verify` rejects is not resumed, complete or not. A file of an older
    // version is verified as it is, before it is migrated (its samples then gain checksums of
    // what they hold: schema.hpp, invariant 10).
    {
      auto as_is = StudyStore::Open(db, true);
      if (as_is->schema_version() < storage::kSchemaVersion) {
        if (auto r = Damaged(*as_is, db)) return *r;
      }
    }
    if (ServiceResult r; Interrupted(&r)) return r;
    auto store = StudyStore::Open(db, false);
    if (auto r = Replaced(*lock.lock, *store, db)) return *r;
    if (store->migrated_from() == 0) {
      if (auto r = Damaged(*store, db)) return *r;
    }
    if (ServiceResult r; Interrupted(&r)) return r;
    const storage::StudyRow row = store->reader().Study();
    if (row.state == StudyState::kComplete) {
      // A complete study of an older schema, just migrated: its statistics gain the new columns.
      if (store->migrated_from() > 0) {
        UpdateStatistics(*store);
        return Result(Outcome::kNothingToDo,
                      "study \"" + row.name +
                          "\" is complete already; its file was brought from "
                          "schema " +
                          std::to_string(store->migrated_from()) + " to " +
                          std::to_string(storage::kSchemaVersion) +
                          " and its statistics recomputed");
      }
      return Result(Outcome::kNothingToDo,
                    "study \"" + row.name + "\" is complete already; nothing to resume");
    }
    const StudyConfig config = StoredStudyConfig(*store);
    std::unique_ptr<StudyPlan> plan;
    try {
      plan = std::make_unique<StudyPlan>(config);
    } catch (const ConfigError& e) {
      return Result(Outcome::kFileError,
                    db + ": its stored configuration cannot be run: " + e.what());
    }
    if (options.on_warnings) options.on_warnings(plan->warnings());
    if (ServiceResult r; Interrupted(&r)) return r;
    return Execute(*store, config, *plan, db, options);
  } catch (const SqliteError& e) {
    return Result(Outcome::kFileError, e.what());
  }
}

}  // namespace bridgemc::study

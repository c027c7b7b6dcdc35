#include "study_service.hpp"

#include <unistd.h>

#include <filesystem>

#include "config_error.hpp"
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
  store.MarkRunning(getpid(), HostName());
  ServiceResult r;
  r.report =
      options.run ? options.run(store, config, plan, opt) : RunStudy(store, config, plan, opt);
  r.message = r.report.message;
  switch (r.report.outcome) {
    case RunReport::kComplete:
      r.outcome = Outcome::kComplete;
      break;
    case RunReport::kInterrupted:
      r.outcome = Outcome::kInterrupted;
      break;
    case RunReport::kStorageError:
      r.outcome = Outcome::kFileError;
      break;
    case RunReport::kWorkerFault:
      r.outcome = Outcome::kWorkerFault;
      break;
  }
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

}  // namespace

ServiceResult RunNewStudy(const std::string& study_file, const std::string& db_arg, bool replace,
                          const ServiceOptions& options) {
  std::string db;
  try {
    db = ResolveStudyPath(db_arg);
  } catch (const SqliteError& e) {
    return Result(Outcome::kFileError, e.what());
  }
  // Everything is checked before the file is touched: an invalid study writes nothing.
  Json resolved;
  const StudyConfig config = LoadStudyConfig(study_file, &resolved);
  const StudyPlan plan(config);
  RequireMemory(PlannedMemoryBytes(config.base, options.threads, 0), "--threads");
  if (options.on_warnings) options.on_warnings(plan.warnings());

  RunLock::Attempt lock = RunLock::TryAcquire(db);
  if (!lock.lock) return Locked(lock, db);
  try {
    // Under the lock: no other bridgemc process can start or replace this study meanwhile.
    std::error_code ec;
    if (std::filesystem::exists(db, ec) && std::filesystem::file_size(db, ec) > 0) {
      std::string name;
      try {
        name = StudyStore::Open(db, true)->Study().name;
      } catch (const SqliteError& e) {
        return Result(Outcome::kFileError, std::string(e.what()) + "; not overwriting it");
      }
      if (!replace)
        return Result(Outcome::kBadInput,
                      db + " holds study \"" + name +
                          "\" already; resume it with bridgemc study resume --db " + db +
                          ", or pass --replace to start afresh");
      for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(db + suffix, ec);
    }
    auto store = StudyStore::Create(
        db, DescribeNewStudy(config, plan.runner().config().effects, resolved.dump()));
    return Execute(*store, config, plan, db, options);
  } catch (const SqliteError& e) {
    return Result(Outcome::kFileError, e.what());
  }
}

ServiceResult ResumeStudy(const std::string& db_arg, const ServiceOptions& options) {
  std::string db;
  try {
    db = ResolveStudyPath(db_arg);
  } catch (const SqliteError& e) {
    return Result(Outcome::kFileError, e.what());
  }
  RunLock::Attempt lock = RunLock::TryAcquire(db);
  if (!lock.lock) return Locked(lock, db);
  try {
    auto store = StudyStore::Open(db, false);
    const storage::StudyRow row = store->Study();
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
    const auto mismatch = CompareWithConfig(*store, config);
    if (!mismatch.empty())
      return Result(Outcome::kFileError, db + ": a damaged or edited study file: " +
                                             mismatch.front() + " (see bridgemc study verify)");
    std::unique_ptr<StudyPlan> plan;
    try {
      plan = std::make_unique<StudyPlan>(config);
    } catch (const ConfigError& e) {
      return Result(Outcome::kFileError,
                    db + ": its stored configuration cannot be run: " + e.what());
    }
    if (options.on_warnings) options.on_warnings(plan->warnings());
    return Execute(*store, config, *plan, db, options);
  } catch (const SqliteError& e) {
    return Result(Outcome::kFileError, e.what());
  }
}

}  // namespace bridgemc::study

// The lock a running study holds: an exclusive flock() on "<study file>.lock", next to the study
// file's *resolved* path. The kernel drops it when the process ends, however it ends, so a lock
// that cannot be taken means a live runner. (flock, like SQLite itself, wants a local file
// system.)
//
// Invariants:
//  - the lock belongs to the file, not to the string that named it: every path is resolved
//    (ResolveStudyPath) before it is locked or opened, so a study reached through a symbolic
//    link, "./x" or an absolute path takes the same lock;
//  - the lock file is opened with O_NOFOLLOW and must be a regular file: a ".lock" that is a
//    symbolic link is refused, never followed, never truncated;
//  - a lock file that cannot be created (missing or read-only folder, name too long) is a file
//    error (exit 3), not "held by another process" (exit 4).
#pragma once

#include <optional>
#include <string>

namespace bridgemc::study {

// The path a study file is opened, created and locked at: absolute, symbolic links followed to
// their target (which may not exist yet: a first run creates it there), folders' links resolved.
// Throws storage::SqliteError (SQLITE_CANTOPEN) for a loop of links or a path that is a folder.
std::string ResolveStudyPath(const std::string& path);

struct LockAttempt;

class RunLock {
 public:
  enum class Outcome { kAcquired, kHeld, kError };
  using Attempt = LockAttempt;
  // Takes the lock of the study at `db_path` (resolved by ResolveStudyPath).
  static LockAttempt TryAcquire(const std::string& db_path);
  // Whether some process holds the lock now (for status).
  static bool IsHeld(const std::string& db_path);

  RunLock(RunLock&& o) noexcept : fd_(o.fd_) { o.fd_ = -1; }
  RunLock(const RunLock&) = delete;
  ~RunLock();

 private:
  explicit RunLock(int fd) : fd_(fd) {}
  int fd_ = -1;
};

struct LockAttempt {
  RunLock::Outcome outcome = RunLock::Outcome::kError;
  std::string message;  // kHeld: who holds it ("pid 123 on host"); kError: what failed
  std::optional<RunLock> lock;
};

std::string HostName();

}  // namespace bridgemc::study

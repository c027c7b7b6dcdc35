// The lock a running study holds, by the file's identity: an exclusive flock() on
// "<study file>.lock" next to the study file's resolved path (storage/study_file.hpp), and an
// exclusive flock() on the study file itself once it exists. The kernel drops both when the
// process ends, however it ends, so a lock that cannot be taken means a live runner. (flock,
// like SQLite itself, wants a local file system.)
//
// Invariants:
//  1. the lock belongs to the file, not to the string that named it: every path is resolved
//     (ResolveStudyPath) before it is locked or opened, and the study file's own lock is kept
//     per inode by the kernel, so that a study reached through a symbolic link, a hard link,
//     "./x" or an absolute path, or whose .lock was removed while it ran, has one writer;
//  2. the .lock file serialises the commands that start at one path (a study being created
//     has no file to lock yet); it is opened with O_NOFOLLOW and must be a regular file: a
//     ".lock" that is a symbolic link is refused, never followed, never truncated;
//  3. the study file's lock is taken before the file is opened for writing and checked against
//     the file opened (Holds): a file replaced in between is not written;
//  4. a lock file that cannot be created (missing or read-only folder, name too long) is a file
//     error (exit 3), not "held by another process" (exit 4).
// The study file's descriptor is kept open while the lock lives, and the lock must outlive the
// study's SQLite connection: closing a descriptor of a file drops the process's POSIX locks on
// it, which are SQLite's.
#pragma once

#include <optional>
#include <string>

#include "study_file.hpp"

namespace bridgemc::study {

using storage::ResolveStudyPath;

struct LockAttempt;

class RunLock {
 public:
  enum class Outcome { kAcquired, kHeld, kError };
  using Attempt = LockAttempt;
  // Takes the lock of the study at `db_path` (resolved by ResolveStudyPath): its .lock, and the
  // study file's own if the file exists.
  static LockAttempt TryAcquire(const std::string& db_path);
  // Whether some process holds the lock now (for status): its .lock or the study file's.
  static bool IsHeld(const std::string& db_path);

  // After a new study file was made at db_path under this lock (or the old one replaced): takes
  // that file's own lock. Empty on success, else what failed.
  std::string LockStudyFile(const std::string& db_path);
  // Whether the file at db_path now is the one whose lock this holds (invariant 3).
  bool Holds(const std::string& db_path) const;

  RunLock(RunLock&& o) noexcept : fd_(o.fd_), file_fd_(o.file_fd_) { o.fd_ = o.file_fd_ = -1; }
  RunLock(const RunLock&) = delete;
  ~RunLock();

 private:
  explicit RunLock(int fd) : fd_(fd) {}
  int fd_ = -1;       // the .lock
  int file_fd_ = -1;  // the study file, locked, or -1 while it does not exist
};

struct LockAttempt {
  RunLock::Outcome outcome = RunLock::Outcome::kError;
  std::string message;  // kHeld: who holds it ("pid 123 on host"); kError: what failed
  std::optional<RunLock> lock;
};

std::string HostName();

}  // namespace bridgemc::study

#include "run_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace bridgemc::study {

namespace {

// Opens the study file itself for its lock: read-only (flock needs no more), never a link.
int OpenStudyFile(const std::string& db_path) {
  return ::open(db_path.c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW | O_NOCTTY);
}

bool SameFile(int fd, const std::string& path) {
  struct stat a {
  }, b{};
  return fd >= 0 && fstat(fd, &a) == 0 && ::stat(path.c_str(), &b) == 0 && a.st_dev == b.st_dev &&
         a.st_ino == b.st_ino;
}

}  // namespace

std::string HostName() {
  char buf[256] = {};
  if (gethostname(buf, sizeof buf - 1) != 0) return "unknown host";
  return buf;
}

RunLock::Attempt RunLock::TryAcquire(const std::string& db_path) {
  Attempt a;
  const std::string path = db_path + ".lock";
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW | O_NOCTTY, 0644);
  if (fd < 0) {
    a.outcome = Outcome::kError;
    a.message = errno == ELOOP ? path + ": is a symbolic link; bridgemc does not follow it"
                               : path + ": cannot create the lock file: " + std::strerror(errno);
    return a;
  }
  struct stat st {};
  if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    a.outcome = Outcome::kError;
    a.message = path + ": is not a regular file; remove it";
    return a;
  }
  if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    char buf[256] = {};
    const ssize_t n = err == EWOULDBLOCK ? pread(fd, buf, sizeof buf - 1, 0) : -1;
    ::close(fd);
    if (err != EWOULDBLOCK) {
      a.outcome = Outcome::kError;
      a.message = path + ": cannot lock: " + std::strerror(err);
      return a;
    }
    a.outcome = Outcome::kHeld;
    a.message = n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : "another process";
    return a;
  }
  RunLock lock(fd);
  // Invariant 1: the study file's own lock, if there is a file. Held: another process runs it
  // through another path (a hard link) or after its .lock was removed.
  if (::access(db_path.c_str(), F_OK) == 0) {
    const std::string error = lock.LockStudyFile(db_path);
    if (!error.empty()) {
      a.outcome = error == "held" ? Outcome::kHeld : Outcome::kError;
      a.message = error == "held"
                      ? "another process, which reached the same file through another path "
                        "(a hard link) or whose lock file was removed"
                      : error;
      return a;
    }
  }
  // Ours now: the description is only for messages, the lock itself is what counts.
  const std::string me = "pid " + std::to_string(getpid()) + " on " + HostName();
  if (ftruncate(fd, 0) == 0 && pwrite(fd, me.data(), me.size(), 0) < 0) {
  }
  a.outcome = Outcome::kAcquired;
  a.lock.emplace(std::move(lock));
  return a;
}

std::string RunLock::LockStudyFile(const std::string& db_path) {
  const int fd = OpenStudyFile(db_path);
  if (fd < 0) return db_path + ": cannot open it to lock it: " + std::strerror(errno);
  if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    ::close(fd);
    return err == EWOULDBLOCK ? "held" : db_path + ": cannot lock: " + std::strerror(err);
  }
  // A study replaced under this lock (run --replace): the old file's lock goes with it.
  if (file_fd_ >= 0) ::close(file_fd_);
  file_fd_ = fd;
  return "";
}

bool RunLock::Holds(const std::string& db_path) const { return SameFile(file_fd_, db_path); }

bool RunLock::IsHeld(const std::string& db_path) {
  for (const std::string& path : {db_path + ".lock", db_path}) {
    const int fd = path == db_path ? OpenStudyFile(path)
                                   : ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW);
    if (fd < 0) continue;
    const bool held = flock(fd, LOCK_SH | LOCK_NB) != 0;
    ::close(fd);
    if (held) return true;
  }
  return false;
}

RunLock::~RunLock() {
  // Closing releases the flocks. The study file's descriptor last: SQLite's connection to it
  // is closed by then (the header's note).
  if (fd_ >= 0) ::close(fd_);
  if (file_fd_ >= 0) ::close(file_fd_);
}

}  // namespace bridgemc::study

#include "run_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "sqlite_db.hpp"

namespace bridgemc::study {

namespace fs = std::filesystem;

std::string HostName() {
  char buf[256] = {};
  if (gethostname(buf, sizeof buf - 1) != 0) return "unknown host";
  return buf;
}

std::string ResolveStudyPath(const std::string& path) {
  std::error_code ec;
  fs::path p = fs::absolute(fs::path(path), ec);
  if (ec) throw storage::SqliteError(SQLITE_CANTOPEN, path + ": " + ec.message());
  // Follow a symbolic link by hand, so that one to a file not made yet (the study's first run)
  // leads to where the file will be; a loop of links is refused.
  for (int hops = 0; fs::is_symlink(fs::symlink_status(p, ec)); ++hops) {
    if (hops == 40)
      throw storage::SqliteError(SQLITE_CANTOPEN, path + ": too many levels of symbolic links");
    fs::path target = fs::read_symlink(p, ec);
    if (ec) throw storage::SqliteError(SQLITE_CANTOPEN, path + ": " + ec.message());
    p = target.is_absolute() ? target : p.parent_path() / target;
  }
  p = fs::weakly_canonical(p, ec);
  if (ec) throw storage::SqliteError(SQLITE_CANTOPEN, path + ": " + ec.message());
  if (fs::is_directory(p, ec))
    throw storage::SqliteError(SQLITE_CANTOPEN, path + ": is a folder, not a study file");
  return p.string();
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
  // Ours now: the description is only for messages, the lock itself is what counts.
  const std::string me = "pid " + std::to_string(getpid()) + " on " + HostName();
  if (ftruncate(fd, 0) == 0 && pwrite(fd, me.data(), me.size(), 0) < 0) {
  }
  a.outcome = Outcome::kAcquired;
  a.lock.emplace(RunLock(fd));
  return a;
}

bool RunLock::IsHeld(const std::string& db_path) {
  const int fd = ::open((db_path + ".lock").c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW);
  if (fd < 0) return false;
  const bool held = flock(fd, LOCK_SH | LOCK_NB) != 0;
  ::close(fd);
  return held;
}

RunLock::~RunLock() {
  if (fd_ >= 0) ::close(fd_);  // closing releases the flock
}

}  // namespace bridgemc::study

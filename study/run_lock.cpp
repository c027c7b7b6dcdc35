#include "run_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cstring>

namespace bridgemc::study {

std::string HostName() {
  char buf[256] = {};
  if (gethostname(buf, sizeof buf - 1) != 0) return "unknown host";
  return buf;
}

std::optional<RunLock> RunLock::TryAcquire(const std::string& db_path, std::string* holder) {
  const std::string path = db_path + ".lock";
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) {
    *holder = path + ": " + std::strerror(errno);
    return std::nullopt;
  }
  if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
    char buf[256] = {};
    const ssize_t n = pread(fd, buf, sizeof buf - 1, 0);
    *holder = n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : "another process";
    ::close(fd);
    return std::nullopt;
  }
  const std::string me = "pid " + std::to_string(getpid()) + " on " + HostName();
  if (ftruncate(fd, 0) == 0 && pwrite(fd, me.data(), me.size(), 0) < 0) {
    // The description is only for messages; the lock itself is what counts.
  }
  return RunLock(fd);
}

bool RunLock::IsHeld(const std::string& db_path) {
  const int fd = ::open((db_path + ".lock").c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  const bool held = flock(fd, LOCK_SH | LOCK_NB) != 0;
  ::close(fd);
  return held;
}

RunLock::~RunLock() {
  if (fd_ >= 0) ::close(fd_);  // closing releases the flock
}

}  // namespace bridgemc::study

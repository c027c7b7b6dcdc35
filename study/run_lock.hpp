// The lock a running study holds: an exclusive flock() on "<study file>.lock". The kernel drops
// it when the process ends, however it ends, so a lock that cannot be taken means a live runner.
// (flock, like SQLite itself, wants a local file system.)
#pragma once

#include <optional>
#include <string>

namespace bridgemc::study {

class RunLock {
 public:
  // Takes the lock, or returns nullopt with *holder describing who has it ("pid 123 on host").
  static std::optional<RunLock> TryAcquire(const std::string& db_path, std::string* holder);
  // Whether some process holds the lock now (for status).
  static bool IsHeld(const std::string& db_path);

  RunLock(RunLock&& o) noexcept : fd_(o.fd_) { o.fd_ = -1; }
  RunLock(const RunLock&) = delete;
  ~RunLock();

 private:
  explicit RunLock(int fd) : fd_(fd) {}
  int fd_ = -1;
};

std::string HostName();

}  // namespace bridgemc::study

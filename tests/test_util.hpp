// Helpers shared by the tests: running the program, temporary files, the example configuration.
#pragma once

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fcntl.h>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <vector>

namespace testutil {

struct CommandResult {
  int exit_code = -1;
  std::string out;      // stderr, then stdout
  std::string std_out;  // stdout alone: what --json prints, without the warnings before it
};

// Runs a shell command (through sh), capturing its stdout and its stderr apart.
inline CommandResult Run(const std::string& command) {
  CommandResult r;
  char err_path[] = "/tmp/bridgemc_test_stderr_XXXXXX";
  const int fd = mkstemp(err_path);
  if (fd < 0) return r;
  close(fd);
  FILE* p = popen(("{ " + command + " ; } 2>" + err_path).c_str(), "r");
  if (p) {
    std::array<char, 4096> buf;
    std::size_t n;
    while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.std_out.append(buf.data(), n);
    const int status = pclose(p);
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  std::ifstream err(err_path, std::ios::binary);
  r.out.assign(std::istreambuf_iterator<char>(err), std::istreambuf_iterator<char>());
  std::remove(err_path);
  r.out += r.std_out;
  return r;
}

// Starts the program in the background with `args`, its output to `log`; returns the pid.
// Starts `program` with `args`, its output appended to `log`; its pid.
inline pid_t SpawnProgram(const std::string& program, const std::vector<std::string>& args,
                          const std::string& log) {
  std::vector<std::string> all = {program};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  pid_t pid = -1;
  posix_spawnp(&pid, program.c_str(), &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  return pid;
}

// bridgemc with `args`.
inline pid_t Spawn(const std::vector<std::string>& args, const std::string& log) {
  return SpawnProgram(BRIDGEMC_EXE, args, log);
}

// Waits for a child; its exit code, or 128 + the signal that ended it.
inline int Wait(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

inline std::string Exe() { return BRIDGEMC_EXE; }

// Ends the test as skipped (ctest's SKIP_RETURN_CODE, cmake/CatchTestsWithLabels.cmake): what
// it needs is not there, and it says why.
[[noreturn]] inline void Skip(const std::string& why) {
  std::fprintf(stderr, "skipped: %s\n", why.c_str());
  std::fflush(stderr);
  std::_Exit(77);
}
inline std::string Source(const std::string& relative) {
  return std::string(BRIDGEMC_SOURCE_DIR) + "/" + relative;
}

// A fresh directory under the system's temporary folder, removed with the object.
class TempDir {
 public:
  TempDir() {
    std::random_device rd;
    path_ = std::filesystem::temp_directory_path() /
            ("bridgemc-test-" + std::to_string(rd()) + std::to_string(rd()));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  std::string File(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

inline nlohmann::json PaperJson() {
  std::ifstream in(Source("examples/paper.json"));
  return nlohmann::json::parse(in);
}

inline void WriteJson(const std::string& file, const nlohmann::json& j) {
  std::ofstream(file) << j.dump(2);
}

}  // namespace testutil

// A file the command line writes as output (a run's time history): never written over one of
// its inputs or any part of a study, and never left half written.
//
// Invariants:
//  1. the path is resolved (symbolic links followed to their target) and refused, before any
//     run (ConfigError naming the option: exit 2), when it is a file this process read as an
//     input (engine/input_file.hpp: the configuration, a vehicle file, a profile), an SQLite
//     database (a study), a companion of an existing file (x-wal, x-shm, x-journal, x.lock,
//     x.creating: storage/study_file.hpp), or not a regular file (a folder, a FIFO, a device);
//  2. it is written to a temporary file in the same folder and renamed over the path only when
//     complete: a failed or killed write leaves the old file (or none), never half of one, and
//     a hard link to the path keeps its old content;
//  3. a write that fails is a FileError (exit 3), naming the path.
#pragma once

#include <cstdio>
#include <stdexcept>
#include <string>

namespace bridgemc::study {

// A file that cannot be read or written (exit 3).
struct FileError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class OutputFile {
 public:
  // Checks `path` (invariant 1: throws ConfigError naming `option`, e.g. "--history") and opens
  // its temporary file (throws FileError).
  OutputFile(const std::string& path, const std::string& option);
  ~OutputFile();  // removes the temporary file unless committed
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  std::FILE* get() const { return file_; }
  const std::string& path() const { return path_; }
  // Flushes, syncs and closes the temporary file and renames it over the path (invariant 2);
  // throws FileError naming the path if any of it fails.
  void Commit();

 private:
  std::string path_, temporary_;
  std::FILE* file_ = nullptr;
};

}  // namespace bridgemc::study

// Every file bridgemc reads as input (a case, a study, a vehicle file, road phases, a measured
// profile) is read here, and only here.
//
// Invariants:
//  1. only a regular file is read: a FIFO, a device, a folder or a socket is refused at once,
//     with the field and the path (the file is opened O_NONBLOCK, so that opening a FIFO never
//     waits for a writer, then checked with fstat);
//  2. at most `max_bytes` are read: a larger file is refused, never truncated, never read
//     whole (a log file or a file that grows while it is read cannot fill the memory);
//  3. every file read is recorded by identity (device and inode, symbolic links followed), so
//     that no output of this process is written over one of its inputs (study/output_file.hpp
//     asks IsInputFile).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace bridgemc {

// The identity of a file: the same for every path (link, hard link, "./x") that reaches it.
struct FileIdentity {
  unsigned long long device = 0, inode = 0;
  bool operator==(const FileIdentity&) const = default;
};

// The whole of `path` as text. `field` names it in messages (a JSON path such as
// "road.profile", or the file itself: ""). Throws ConfigError: "field: \"path\": reason".
std::string ReadInputFile(const std::string& path, const std::string& field, std::size_t max_bytes);

// The identity of what `path` names now, following symbolic links; false if nothing is there.
bool IdentityOf(const std::string& path, FileIdentity* id);
// Whether this process has read the file `id` as an input (invariant 3), and its path if so.
bool IsInputFile(const FileIdentity& id, std::string* path = nullptr);
// When `path` names a file this process read as an input: the message's words for it,
// "\"given\" is an input", or "\"given\" is \"input\", an input" when it was read by another
// name (a link, "./x"). Empty when it is none.
std::string InputConflict(const std::string& path, const std::string& given);
// Records a file as an input that was read elsewhere (the study file that SQLite opens).
void RecordInputFile(const std::string& path);

}  // namespace bridgemc

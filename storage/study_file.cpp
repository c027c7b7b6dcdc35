#include "study_file.hpp"

#include <sqlite3.h>
#include <sys/stat.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "bridgemc/config_error.hpp"
#include "sqlite_db.hpp"

namespace bridgemc::storage {

namespace fs = std::filesystem;

namespace {

// What a special file is, for messages.
std::string SpecialKind(const fs::file_status& s) {
  switch (s.type()) {
    case fs::file_type::directory:
      return "a folder";
    case fs::file_type::fifo:
      return "a FIFO (named pipe)";
    case fs::file_type::character:
      return "a character device";
    case fs::file_type::block:
      return "a block device";
    case fs::file_type::socket:
      return "a socket";
    default:
      return "not a regular file";
  }
}

bool EndsWith(const std::string& s, const char* suffix) {
  const std::size_t n = std::strlen(suffix);
  return s.size() > n && s.compare(s.size() - n, n, suffix) == 0;
}

}  // namespace

std::string ResolvePath(const std::string& path, const std::string& field) {
  if (path.empty()) throw ConfigError(field, "an empty path; give a file's name");
  std::error_code ec;
  fs::path p = fs::absolute(fs::path(path), ec);
  if (ec) throw SqliteError(SQLITE_CANTOPEN, path + ": " + ec.message());
  // Follow a symbolic link by hand, so that one to a file not made yet (the study's first run)
  // leads to where the file will be; a loop of links is refused.
  for (int hops = 0; fs::is_symlink(fs::symlink_status(p, ec)); ++hops) {
    if (hops == 40) throw ConfigError(field, "\"" + path + "\": too many levels of symbolic links");
    fs::path target = fs::read_symlink(p, ec);
    if (ec) throw SqliteError(SQLITE_CANTOPEN, path + ": " + ec.message());
    p = target.is_absolute() ? target : p.parent_path() / target;
  }
  p = fs::weakly_canonical(p, ec);
  if (ec) throw SqliteError(SQLITE_CANTOPEN, path + ": " + ec.message());
  return p.string();
}

std::string ResolveStudyPath(const std::string& path) {
  const std::string resolved = ResolvePath(path, "--db");
  std::error_code ec;
  const fs::file_status st = fs::status(resolved, ec);
  if (fs::exists(st) && !fs::is_regular_file(st))
    throw ConfigError("--db", "\"" + path + "\" is " + SpecialKind(st) + ", not a study file");
  return resolved;
}

bool IsSqliteFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char header[16] = {};
  return in.read(header, sizeof header) && std::memcmp(header, "SQLite format 3\0", 16) == 0;
}

std::string NotAStudyFile(const std::string& path, bool may_be_missing) {
  std::error_code ec;
  if (!fs::exists(path, ec)) return may_be_missing ? "" : path + ": no such file";
  const auto size = fs::file_size(path, ec);
  if (!ec && size > 0 && !IsSqliteFile(path))
    return path + ": not a bridgemc study file (not an SQLite database)";
  return "";
}

std::string OutputConflict(const std::string& path, bool database_allowed) {
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (fs::exists(st)) {
    if (!fs::is_regular_file(st))
      return "\"" + path + "\" is " + SpecialKind(st) + ", not a file bridgemc writes over";
    if (!database_allowed && IsSqliteFile(path))
      return "\"" + path +
             "\" is an SQLite database (a study file?); bridgemc writes no output "
             "over one";
  }
  for (const char* suffix : kCompanionSuffixes) {
    if (!EndsWith(path, suffix)) continue;
    const std::string stem = path.substr(0, path.size() - std::strlen(suffix));
    if (fs::exists(stem, ec))
      return "\"" + path + "\" is the " + suffix + " companion of \"" + stem +
             "\" (a study's journal, shared memory or lock); bridgemc writes no output there";
  }
  return "";
}

std::vector<std::string> RemoveLeftovers(const std::string& path) {
  std::vector<std::string> removed;
  std::error_code ec;
  if (fs::exists(path, ec)) return removed;
  for (const char* suffix : kJournalSuffixes) {
    const std::string p = path + suffix;
    if (fs::exists(fs::symlink_status(p, ec)) && fs::remove(p, ec)) removed.push_back(p);
  }
  return removed;
}

ReadOnlyAccess ReadOnlyAccessOf(const std::string& path) {
  // Read-only media, or a folder this user may not write: SQLite cannot make the -shm there.
  const std::string dir = fs::path(path).parent_path().string();
  struct statvfs vfs {};
  const bool read_only = (statvfs(dir.c_str(), &vfs) == 0 && (vfs.f_flag & ST_RDONLY)) ||
                         ::access(dir.c_str(), W_OK) != 0;
  if (!read_only) return ReadOnlyAccess::kNormal;
  std::error_code ec;
  // A -shm there: SQLite reads it (and the -wal) without writing (its read-only shm).
  if (fs::exists(path + "-shm", ec)) return ReadOnlyAccess::kNormal;
  // No -shm: commits in a -wal could not be read safely; without them the file is all there is
  // (a writer in WAL mode always has its -wal and -shm), so it is opened as immutable.
  const auto wal = fs::file_size(path + "-wal", ec);
  return !ec && wal > 0 ? ReadOnlyAccess::kBlocked : ReadOnlyAccess::kImmutable;
}

}  // namespace bridgemc::storage

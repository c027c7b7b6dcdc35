// The study file on disk, apart from what is in it: where it is (its path resolved), the files
// that live beside it, what an output may never be written over, what a removed study leaves
// behind, and whether its folder can be written. The one place that knows the companions' names.
//
// Invariants:
//  1. a study is reached at one path: ResolveStudyPath follows symbolic links (to a target that
//     may not exist yet) and resolves "./x" and folders' links, so that every command opens and
//     locks the same file whatever path named it; it refuses an empty path, a folder, a FIFO,
//     a device or a socket (ConfigError naming --db: exit 2), never opening one;
//  2. the companions of a study "x" are x-wal, x-shm, x-journal (SQLite's), x.lock (the run lock,
//     study/run_lock.hpp) and x.creating (a study being made, StudyStore::Create); no output is
//     written at the path of a companion of an existing file (OutputConflict);
//  3. the companions of a removed study never reach a new file at its path: a study made where
//     none exists first removes x-wal, x-shm and x-journal left there (RemoveLeftovers), which
//     SQLite would otherwise read as the new file's journal;
//  4. a study on read-only media is read without writing anything beside it (ReadOnlyAccess);
//  5. a command refused because its --db is missing or not an SQLite file writes nothing, not
//     even the run lock's .lock: NotAStudyFile is asked before the lock is taken.
#pragma once

#include <array>
#include <string>
#include <vector>

namespace bridgemc::storage {

// The suffixes of a study's companions (invariant 2), and those of SQLite alone.
constexpr std::array<const char*, 5> kCompanionSuffixes = {"-wal", "-shm", "-journal", ".lock",
                                                           ".creating"};
constexpr std::array<const char*, 3> kJournalSuffixes = {"-wal", "-shm", "-journal"};

// The path a study file is opened, created and locked at (invariant 1): absolute, symbolic
// links followed to their target (which may not exist yet: a first run creates it there).
// Throws ConfigError (field "--db") for an empty path, a loop of links, a folder or a special
// file; SqliteError (SQLITE_CANTOPEN) when the path cannot be looked at.
std::string ResolveStudyPath(const std::string& path);
// The same resolution for any file (links followed, no check of what is there); `field` names
// the option in messages.
std::string ResolvePath(const std::string& path, const std::string& field);

// Why nothing may be written at `path` (resolved, links followed) although it is not itself an
// input: it is an SQLite database (a study or another), or a companion of an existing file
// (invariant 2), or something other than a regular file. Empty when it may be written.
// `database_allowed`: an existing study at `path` is the caller's business (study run).
std::string OutputConflict(const std::string& path, bool database_allowed);

// Whether the file at `path` starts with SQLite's header ("SQLite format 3").
bool IsSqliteFile(const std::string& path);
// Why the file at `path` cannot be a study by what is there alone (invariant 5): "PATH: no such
// file" when it is missing (unless `may_be_missing`: a new study), "PATH: not a bridgemc study
// file (not an SQLite database)" when it has bytes but not SQLite's header. Empty otherwise (an
// empty file, or one whose header says SQLite: opening it tells the rest).
std::string NotAStudyFile(const std::string& path, bool may_be_missing);

// Removes x-wal, x-shm and x-journal when no file x is there (invariant 3); returns the names
// of those it removed. The caller holds the run lock, so no process is using them.
std::vector<std::string> RemoveLeftovers(const std::string& path);

// How a read-only connection may open the study at `path` (invariant 4).
enum class ReadOnlyAccess {
  kNormal,     // its folder takes SQLite's -shm (or the -wal and -shm are there)
  kImmutable,  // read-only media, no journal beside it: opened as immutable, nothing written
  kBlocked,    // read-only media with a -wal of commits but no -shm: cannot be read safely
};
ReadOnlyAccess ReadOnlyAccessOf(const std::string& path);

}  // namespace bridgemc::storage

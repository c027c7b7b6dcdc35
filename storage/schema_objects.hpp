// What a study file holds besides its rows: its tables, indexes, views and triggers, checked
// against what bridgemc makes (schema.hpp, invariant 9). A file is only SQL that somebody may
// have edited with sqlite3: a trigger planted in it would run on bridgemc's next write (a
// `study resume` that deletes the results it commits), and a view replaced by one of constants
// would show made-up numbers to every reader that trusts it.
//
// The objects of the current version are those SchemaSql() makes, compared with a schema made
// in memory for the file's number of effects: the same names and types, every view's and every
// index's SQL to the character, every table's columns (name, declared type, hidden) as a set (a
// migrated table gains its columns at the end, by ALTER TABLE). A version-5 file is compared
// the same way but for version 6's two columns. Older versions are compared by name and type (their
// views were written by older bridgemcs; a reader of such a file reads through its own
// temporary views). SQLite's own tables (sqlite_stat1, sqlite_stat4, made by ANALYZE) are not
// bridgemc's and are allowed.
#pragma once

#include <string>
#include <vector>

#include "sqlite_db.hpp"

namespace bridgemc::storage {

// One line per object that breaks invariant 9; empty when the file holds exactly bridgemc's.
// `version` is the file's user_version (1 to kSchemaVersion).
std::vector<std::string> CheckSchemaObjects(Database& db, int version);

// The names of the tables of the file's main schema (old versions have tables where the
// current one has views: points, sample_effects).
std::vector<std::string> TableNames(Database& db);

}  // namespace bridgemc::storage

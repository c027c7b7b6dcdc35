// An older study file brought to the current schema, one step per schema version (MigrateSql in
// schema.cpp holds each step's DDL; the packed results of version 5 and the checksums of version
// 6 are made here), and an older file read as it is: its results copied into the current layout
// for this connection only.
#pragma once

#include <cstdint>
#include <vector>

#include "study_context.hpp"
#include "study_reader.hpp"

namespace bridgemc::storage {

// The effects' row ids in effect order (version 1: its points', through Version1ViewsSql's view).
std::vector<std::int64_t> EffectRowIds(Database& db);
// Brings the file of c.version (2 .. kSchemaVersion - 1) to kSchemaVersion inside the caller's
// transaction: every step's DDL, version 4's results packed (version 5), user_version set.
void MigrateSchema(StudyContext& c);
// A migrated file's config_digest and every sample's checksum (invariant 10), of the file as it
// is; c's ids must be loaded.
void AddChecksums(StudyContext& c, StudyReader& reader);
// For a file of an older version read here: its results copied into temp.sample_results (once a
// connection, when first read: `status` reads none), so that every reader reads one layout.
void EnsureOldResults(StudyContext& c);

}  // namespace bridgemc::storage

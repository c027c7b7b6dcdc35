// What the parts of an open study file share: its connection, its schema version, the views and
// copies this connection made of an older file, and the study's ids, loaded once when the file is
// opened (StudyStore::Open). StudyStore owns it; its reader, writer, checks and queries
// (study_reader.hpp, study_writer.hpp, store_checks.hpp, study_queries.hpp) and the migrations
// (migrations.hpp) each work over it, so that none of them hands out the connection.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "bridgemc/effect_kind.hpp"
#include "schema.hpp"
#include "sqlite_db.hpp"

namespace bridgemc::storage {

struct StudyContext {
  explicit StudyContext(Database& database) : db(database) {}
  Database& db;
  int version = kSchemaVersion;  // the file's schema version as this connection reads it
  int migrated_from = 0;         // the version a migration on opening began from (0: none)
  std::int64_t study_id = 0;
  std::map<int, std::int64_t> cell_id;     // cell index -> row id
  std::vector<int> cell_budget;            // cell index -> samples budget
  std::vector<std::int64_t> effect_id;     // effect index -> row id
  std::vector<EffectKind> effect_kind;     // effect index -> kind
  std::vector<std::int64_t> parameter_id;  // parameter index -> row id
  std::string digest;                      // studies.config_digest (version 6)
  // The study's stored samples after this connection's last commit (-1: not counted yet).
  std::int64_t samples_done = -1;
  std::vector<std::string> foreign;  // invariant 9's problems of the file
  bool v1_views = false;             // Version1ViewsSql() made on this connection
  bool old_views = false;            // OldVersionViewsSql() made on it
  bool own_views = false;            // TemporaryViewsSql() made on it (read-only)
  bool old_results_copied = false;   // an old file's results in temp.sample_results

  int effect_count() const { return static_cast<int>(effect_id.size()); }
  // A cell's samples budget, -1 for an index the study does not have.
  int CellBudget(int cell_index) const {
    return cell_index >= 0 && cell_index < static_cast<int>(cell_budget.size())
               ? cell_budget[cell_index]
               : -1;
  }
};

}  // namespace bridgemc::storage

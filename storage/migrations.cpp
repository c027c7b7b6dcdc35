#include "migrations.hpp"

#include <map>
#include <memory>

#include "packed_results.hpp"
#include "sample_checksum.hpp"
#include "schema.hpp"

namespace bridgemc::storage {

// The effects' row ids in effect order (version 1: its points', through Version1ViewsSql's view).
std::vector<std::int64_t> EffectRowIds(Database& db) {
  std::vector<std::int64_t> ids;
  Statement s = db.Prepare("SELECT id FROM effects ORDER BY effect_index");
  while (s.Step()) ids.push_back(s.Int(0));
  return ids;
}

namespace {

// An old file's results, a row per sample and effect (version 1: per sample and point, its
// magnitudes as the extremes +-|w|, for which the DAF rule gives its daf), packed into
// `schema`.sample_results as version 5 packs them: "main" when a file is migrated, "temp" when
// one is read. One pass in the old table's key order (no sort); every value copied as stored,
// of whatever type (a damaged value stays visible to verify); an effect the file lacks stays
// NULL, and a row of an effect that is not there is left out (verify's foreign key check names
// it). Memory: one sample's values.
void CopyOldResults(Database& db, const std::string& schema, int version) {
  const std::vector<std::int64_t> ids = EffectRowIds(db);
  const int n = static_cast<int>(ids.size());
  const PackedLayout layout(n);
  std::map<std::int64_t, int> index_of;
  for (int i = 0; i < n; ++i) index_of[ids[static_cast<std::size_t>(i)]] = i;
  Statement read = db.Prepare(
      version == 1 ? "SELECT sample_id, point_id, daf, w_dyn_max_abs, -w_dyn_max_abs, "
                     "w_sta_max_abs, -w_sta_max_abs FROM main.sample_points ORDER BY 1, 2"
                   : "SELECT sample_id, effect_id, daf, dyn_max, dyn_min, sta_max, sta_min FROM "
                     "main.sample_effects ORDER BY 1, 2");
  Statement write = db.Prepare(ResultsInsertSql(schema + ".sample_results", n));
  // The current sample's values, 5 an effect (empty: not there), released when it is written.
  struct Free {
    void operator()(sqlite3_value* v) const { sqlite3_value_free(v); }
  };
  std::vector<std::unique_ptr<sqlite3_value, Free>> values(static_cast<std::size_t>(5 * n));
  std::int64_t sample = 0;
  bool any = false;
  auto flush = [&] {
    if (!any) return;
    for (int part = 0; layout.First(part) < n; ++part) {
      bool filled = false;
      for (int e = layout.First(part); e < layout.End(part); ++e) {
        for (int q = 0; q < 5; ++q) {
          const auto& v = values[static_cast<std::size_t>(5 * e + q)];
          if (!v) continue;
          write.Bind(3 + 5 * layout.Slot(e) + q, v.get());
          filled = true;
        }
      }
      if (filled) {
        write.Bind(1, sample).Bind(2, part).Run();
      } else {
        write.Reset();
      }
    }
    for (auto& v : values) v.reset();
    any = false;
  };
  while (read.Step()) {
    if (any && read.Int(0) != sample) flush();
    sample = read.Int(0);
    const auto e = index_of.find(read.Int(1));
    if (e == index_of.end()) continue;
    any = true;
    for (int q = 0; q < 5; ++q)
      values[static_cast<std::size_t>(5 * e->second + q)].reset(
          sqlite3_value_dup(read.Value(2 + q)));
  }
  flush();
}

// Version 4's table packed into version 5's sample_results, then made a view of its name.
void MigrateResults(Database& db, int version) {
  const int n = static_cast<int>(EffectRowIds(db).size());
  db.Exec(ResultsTableSql(n));
  CopyOldResults(db, "main", version);
  db.Exec("DROP TABLE main.sample_effects;");
  db.Exec(ResultsViewSql(n));
}

}  // namespace

void MigrateSchema(StudyContext& c) {
  const int version = c.version;
  c.db.Exec(MigrateSql(version));
  if (version < kPackedResultsVersion) MigrateResults(c.db, version);
  c.db.Exec("PRAGMA user_version = " + std::to_string(kSchemaVersion));
  c.version = kSchemaVersion;
  c.migrated_from = version;
}

void AddChecksums(StudyContext& c, StudyReader& reader) {
  // A migrated file's digest and checksums (invariant 10), of the file as it is.
  c.digest = ConfigDigest(reader.Study().config_json);
  c.db.Prepare("UPDATE studies SET config_digest = ? WHERE id = ?")
      .Bind(1, c.digest)
      .Bind(2, c.study_id)
      .Run();
  Statement update = c.db.Prepare("UPDATE samples SET checksum = ? WHERE id = ?");
  std::vector<std::pair<std::int64_t, std::int64_t>> sums;  // written after the read
  reader.ForEachStoredSample([&](const StudyReader::StoredRows& row) {
    sums.emplace_back(row.id, SampleChecksum(c.digest, row.record));
  });
  for (const auto& [id, sum] : sums) update.Bind(1, sum).Bind(2, id).Run();
}

void EnsureOldResults(StudyContext& c) {
  if (c.version >= kPackedResultsVersion || c.old_results_copied) return;
  // A read-only connection writes its temporary schema only: a deferred transaction. (A copy
  // that failed part way, and was thrown, is begun again.)
  c.db.Exec("DROP TABLE IF EXISTS temp.sample_results");
  c.db.Exec(ResultsTableSql(c.effect_count(), /*temporary=*/true));
  c.db.Exec("BEGIN");
  try {
    CopyOldResults(c.db, "temp", c.version);
    c.db.Exec("COMMIT");
  } catch (...) {
    sqlite3_exec(c.db.handle(), "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
  c.old_results_copied = true;
}
}  // namespace bridgemc::storage

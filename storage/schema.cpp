#include "schema.hpp"

#include "bridgemc/effect_kind.hpp"
#include "daf_statistics_fields.hpp"

#include <algorithm>
#include <array>

namespace bridgemc::storage {

namespace {

// The tables of the quantities drawn per sample: version 3's addition to version 2's tables.
const std::string& ParametersTablesSql() {
  static const std::string sql = R"sql(
-- The quantities a study draws per sample (vehicle_parameters): factors on the configured
-- vehicle (unit '1'), each vehicle's gross mass, the speed. Names of several traffic vehicles'
-- parameters start with 'v1/', 'v2/', ...
CREATE TABLE parameters (
  id              INTEGER PRIMARY KEY,
  study_id        INTEGER NOT NULL REFERENCES studies(id) ON DELETE CASCADE,
  parameter_index INTEGER NOT NULL,
  name            TEXT NOT NULL,
  unit            TEXT NOT NULL,
  UNIQUE (study_id, parameter_index),
  UNIQUE (study_id, name)
);

CREATE TABLE sample_parameters (
  sample_id    INTEGER NOT NULL REFERENCES samples(id) ON DELETE CASCADE,
  parameter_id INTEGER NOT NULL REFERENCES parameters(id) ON DELETE CASCADE,
  value        REAL NOT NULL,
  PRIMARY KEY (sample_id, parameter_id)
) WITHOUT ROWID;
)sql";
  return sql;
}

// The statistics' columns of cell_effect_stats, a line each (daf_statistics_fields.hpp).
std::string StatisticsColumnsDdl() {
  std::string sql;
  for (const DafStatisticField& f : kDafStatisticFields) {
    std::string line = "\n  ";
    line += f.name;
    line += " REAL,";
    if (*f.what) {
      line.resize(std::max<std::size_t>(line.size(), 45), ' ');  // under n's comment
      line += "-- ";
      line += f.what;
    }
    sql += line;
  }
  return sql;
}

// The statistics a schema version added (since_version == version), as "prefix name" joined by
// ", ".
std::string StatisticsOf(int version, const char* prefix) {
  std::string list;
  for (const DafStatisticField& f : kDafStatisticFields) {
    if (f.since_version != version) continue;
    if (!list.empty()) list += ", ";
    list += prefix;
    list += f.name;
  }
  return list;
}

// ", NULL AS name" for each statistic a file of `version` lacks (invariant 3 of
// daf_statistics_fields.hpp).
std::string NullStatisticsAfter(int version) {
  std::string list;
  for (const DafStatisticField& f : kDafStatisticFields) {
    if (f.since_version <= version) continue;
    list += ", NULL AS ";
    list += f.name;
  }
  return list;
}

// The ALTERs that add the statistics of `version` to cell_effect_stats.
std::string StatisticsAddedSql(int version) {
  std::string sql;
  for (const DafStatisticField& f : kDafStatisticFields) {
    if (f.since_version != version) continue;
    sql += "ALTER TABLE cell_effect_stats ADD COLUMN ";
    sql += f.name;
    sql += " REAL;\n";
  }
  return sql;
}

// daf_stats' statistics after its cell and effect columns: each later version's on a line, up
// to `version`'s (a file of an older version keeps its view as that version made it).
std::string LaterStatisticsOfView(int version) {
  std::string sql;
  for (int v = 3; v <= version; ++v) {
    const std::string group = StatisticsOf(v, "s.");
    if (group.empty()) continue;
    sql += ",\n       ";
    sql += group;
  }
  return sql;
}

// The tables and indexes of version 5 but the results' table, which ResultsTableSql() makes for
// the study's number of effects.
// effects.kind's CHECK list: every kind of effect_kind.hpp, the one owner of their names (the
// kinds a later version adds are allowed in its new files; an older file never holds them).
std::string EffectKindList() {
  std::string list;
  for (const EffectKindInfo& k : kEffectKinds)
    list += (list.empty() ? "'" : ", '") + std::string(k.name) + "'";
  return list;
}

const std::string& TablesSql() {
  static const std::string tables = [] {
    std::string sql = R"sql(
CREATE TABLE studies (
  id              INTEGER PRIMARY KEY,
  name            TEXT NOT NULL,
  config_json     TEXT NOT NULL,            -- the whole study, base case inlined
  master_seed     INTEGER NOT NULL,
  program_version TEXT NOT NULL,
  state           TEXT NOT NULL CHECK (state IN ('pending', 'running', 'interrupted', 'complete')),
  samples_budget  INTEGER NOT NULL,         -- cells x samples per cell
  created_at      TEXT NOT NULL,            -- UTC, ISO 8601
  started_at      TEXT,
  finished_at     TEXT,
  runner_pid      INTEGER,
  runner_host     TEXT,
  last_error      TEXT,
  config_digest   TEXT NOT NULL             -- ConfigDigest(config_json) (invariant 10)
);

CREATE TABLE cells (
  id              INTEGER PRIMARY KEY,
  study_id        INTEGER NOT NULL REFERENCES studies(id) ON DELETE CASCADE,
  cell_index      INTEGER NOT NULL,
  road_class      TEXT NOT NULL,            -- 'A'..'H', 'smooth', or 'A_r=<value>'
  A_r_nominal     REAL NOT NULL,            -- m^3/cycle
  speed_kmh       REAL NOT NULL,
  load_path       TEXT NOT NULL,
  load_path_y     REAL NOT NULL,
  vehicle_mass_kg REAL NOT NULL,
  traffic         TEXT NOT NULL DEFAULT '', -- the label of grid.traffic's alternative, or ''
  samples_budget  INTEGER NOT NULL,
  state           TEXT NOT NULL DEFAULT 'open' CHECK (state IN ('open', 'stopped')),
  n_used          INTEGER,                  -- samples 0..n_used-1 when stopped
  UNIQUE (study_id, cell_index)
);

CREATE TABLE effects (
  id           INTEGER PRIMARY KEY,
  study_id     INTEGER NOT NULL REFERENCES studies(id) ON DELETE CASCADE,
  effect_index INTEGER NOT NULL,
  label        TEXT NOT NULL,
  kind         TEXT NOT NULL CHECK (kind IN ()sql" +
                      EffectKindList() + R"sql()),
  unit         TEXT NOT NULL,               -- SI: m, N m/m, N m, N
  x            REAL,                        -- m; NULL where the kind has no x
  y            REAL,                        -- m; deflections and moments per unit width
  y0           REAL,                        -- m; strips
  y1           REAL,
  support      INTEGER,                     -- reactions and shears: 1..spans+1 from x = 0
  side         TEXT,                        -- section shears: 'left' or 'right' of the support
  UNIQUE (study_id, effect_index),
  UNIQUE (study_id, label)
);

CREATE TABLE samples (
  id             INTEGER PRIMARY KEY,
  cell_id        INTEGER NOT NULL REFERENCES cells(id) ON DELETE CASCADE,
  sample_index   INTEGER NOT NULL,
  A_r            REAL NOT NULL,             -- the roughness this sample used
  status         TEXT NOT NULL CHECK (status IN ('ok', 'failed')),
  error          TEXT,                      -- why a failed sample failed
  lift_off_steps INTEGER NOT NULL,
  max_contact_N  REAL,
  w_max_abs_deck REAL,
  steps          INTEGER NOT NULL,
  wall_s         REAL NOT NULL,
  checksum       INTEGER NOT NULL,          -- SampleChecksum of the sample as stored (inv. 10)
  UNIQUE (cell_id, sample_index)
);

CREATE TABLE cell_effect_stats (
  cell_id   INTEGER NOT NULL REFERENCES cells(id) ON DELETE CASCADE,
  effect_id INTEGER NOT NULL REFERENCES effects(id) ON DELETE CASCADE,
  n         INTEGER NOT NULL,               -- successful samples summarised)sql" +
                      StatisticsColumnsDdl() + R"sql(
  PRIMARY KEY (cell_id, effect_id)
) WITHOUT ROWID;

CREATE TABLE commits (
  study_id     INTEGER NOT NULL REFERENCES studies(id) ON DELETE CASCADE,
  at_unix      REAL NOT NULL,               -- seconds since the epoch
  samples_done INTEGER NOT NULL
);

CREATE INDEX samples_by_cell ON samples (cell_id, sample_index);
CREATE INDEX commits_by_study ON commits (study_id, at_unix);


)sql" + ParametersTablesSql();
    return sql;
  }();
  return tables;
}

}  // namespace

namespace {

// The DAF envelope of a road class and effect: the largest mean, p95 and DAF over the class's
// cells with n > 0, each at the lower speed of a tie, then the lower cell index (version 7; 5 and
// 6 tied on the speed only, and had no cell columns: their view is kept as they made it).
std::string EnvelopeQuery(int version) {
  const bool cells = version >= kEnvelopeCellsVersion;
  const std::string tie = cells ? ", speed_kmh, cell_index)" : ", speed_kmh)";
  auto rank = [&](const char* statistic, const char* name) {
    return std::string(
               "    ROW_NUMBER() OVER (PARTITION BY study_id, road_class, effect ORDER BY ") +
           statistic + " DESC" + tie + " AS " + name;
  };
  return "WITH ranked AS (\n  SELECT *,\n" + rank("mean", "r_mean") + ",\n" + rank("p95", "r_p95") +
         ",\n" + rank("max", "r_max") + R"sql(
  FROM daf_stats WHERE n > 0
)
SELECT m.study_id, m.road_class, m.point,
       m.mean AS max_mean, m.speed_kmh AS speed_at_max_mean,
       q.p95 AS max_p95, q.speed_kmh AS speed_at_max_p95,
       x.max AS max_daf, x.speed_kmh AS speed_at_max_daf,
       m.effect, m.kind, m.unit, m.effect_index)sql" +
         std::string(cells ? R"sql(,
       m.cell_index AS cell_at_max_mean, q.cell_index AS cell_at_max_p95,
       x.cell_index AS cell_at_max_daf)sql"
                           : "") +
         R"sql(
FROM ranked m
JOIN ranked q ON q.study_id = m.study_id AND q.road_class = m.road_class AND q.effect = m.effect AND q.r_p95 = 1
JOIN ranked x ON x.study_id = m.study_id AND x.road_class = m.road_class AND x.effect = m.effect AND x.r_max = 1
WHERE m.r_mean = 1)sql";
}

std::vector<ViewDefinition> MakeViewList(int version) {
  return {
      {"daf_stats", R"sql(CREATE VIEW daf_stats AS
SELECT c.study_id, c.road_class, c.speed_kmh, c.load_path, c.vehicle_mass_kg,
       CASE WHEN e.kind = 'deflection' THEN e.label END AS point,
       s.n, )sql" + StatisticsOf(2, "s.") +
                        R"sql(,
       e.label AS effect, e.kind, e.unit, e.effect_index, c.traffic, c.cell_index)sql" +
                        LaterStatisticsOfView(version) + R"sql(
FROM cell_effect_stats s
JOIN cells c ON c.id = s.cell_id
JOIN effects e ON e.id = s.effect_id)sql"},
      {"daf_envelope", "CREATE VIEW daf_envelope AS\n" + EnvelopeQuery(version)},
      // Schema 1's tables, as views over the deflection effects: queries written for version 1 keep
      // working (point_index counts the deflections in effect order).
      {"points", R"sql(CREATE VIEW points AS
SELECT id, study_id,
       ROW_NUMBER() OVER (PARTITION BY study_id ORDER BY effect_index) - 1 AS point_index,
       label, x, y
FROM effects WHERE kind = 'deflection')sql"},
      {"sample_points", R"sql(CREATE VIEW sample_points AS
SELECT se.sample_id, se.effect_id AS point_id, se.daf,
       MAX(se.dyn_max, -se.dyn_min) AS w_dyn_max_abs,
       MAX(se.sta_max, -se.sta_min) AS w_sta_max_abs
FROM sample_effects se JOIN effects e ON e.id = se.effect_id
WHERE e.kind = 'deflection')sql"},
      {"cell_point_stats", R"sql(CREATE VIEW cell_point_stats AS
SELECT s.cell_id, s.effect_id AS point_id, s.n, s.mean, s.std, s.ci95_low, s.ci95_high,
       s.p50, s.p90, s.p95, s.p99, s.max
FROM cell_effect_stats s JOIN effects e ON e.id = s.effect_id
WHERE e.kind = 'deflection')sql"},
      {"cell_summary", R"sql(CREATE VIEW cell_summary AS
SELECT c.study_id, c.cell_index, c.road_class, c.speed_kmh, c.load_path, c.vehicle_mass_kg, c.state,
       c.samples_budget, c.traffic,
       COUNT(s.id) AS samples_done,
       SUM(s.status = 'ok') AS samples_ok,
       SUM(s.status = 'failed') AS samples_failed,
       AVG(s.lift_off_steps > 0) AS lift_off_share,
       AVG(s.max_contact_N) AS mean_max_contact_N
FROM cells c LEFT JOIN samples s ON s.cell_id = c.id
GROUP BY c.id)sql"},
      {"sample_parameter_values", R"sql(CREATE VIEW sample_parameter_values AS
SELECT c.study_id, c.cell_index, s.sample_index, s.id AS sample_id, s.status, p.name, p.unit,
       sp.value
FROM sample_parameters sp
JOIN samples s ON s.id = sp.sample_id
JOIN cells c ON c.id = s.cell_id
JOIN parameters p ON p.id = sp.parameter_id)sql"},
  };
}

}  // namespace

const std::vector<ViewDefinition>& ViewList(int version) {
  static const auto lists = [] {
    std::array<std::vector<ViewDefinition>, kSchemaVersion + 1> l;
    for (int v = kPackedResultsVersion; v <= kSchemaVersion; ++v) l[v] = MakeViewList(v);
    return l;
  }();
  return lists[std::clamp(version, kPackedResultsVersion, kSchemaVersion)];
}

int ResultColumns(int effects) { return std::clamp(effects, 1, kEffectsPerRow); }

int ResultParts(int effects) {
  const int k = ResultColumns(effects);
  return (std::max(effects, 1) + k - 1) / k;
}

const std::array<const char*, 5>& ResultQuantities() {
  static const std::array<const char*, 5> names = {"daf", "dyn_max", "dyn_min", "sta_max",
                                                   "sta_min"};
  return names;
}

std::string ResultColumn(const char* quantity, int j) {
  return std::string(quantity) + "_" + std::to_string(j);
}

std::string ResultColumnList(int effects, const std::string& prefix, bool daf_only) {
  std::string list;
  for (int j = 0; j < ResultColumns(effects); ++j) {
    for (const char* q : ResultQuantities()) {
      list += ", " + prefix;
      list += ResultColumn(q, j);
      if (daf_only) break;  // "daf" is the first quantity
    }
  }
  return list;
}

std::string ResultsInsertSql(const std::string& table, int effects) {
  std::string sql = "INSERT INTO " + table + " VALUES (?, ?";
  for (int i = 0; i < 5 * ResultColumns(effects); ++i) sql += ", ?";
  return sql + ")";
}

std::string ResultsTableSql(int effects, bool temporary) {
  std::string sql = R"sql(
-- Every successful sample's results, packed: one row per sample (per part of kEffectsPerRow
-- effects when a study has more), effect part * K + j in the columns daf_j, dyn_max_j,
-- dyn_min_j, sta_max_j, sta_min_j, K = min(effects, kEffectsPerRow); columns past the last
-- effect of the last part are NULL. The effect's unit; daf follows the DAF rule (README, "Load
-- effects"): max|dyn| / max|sta| for a deflection; for any other effect the static extreme of
-- larger magnitude against the dynamic extreme of the same sign. The view sample_effects shows
-- it a row per sample and effect.
CREATE TABLE )sql";
  // A temporary copy (an old file read) has no foreign key: its parent is in another schema.
  sql += temporary ? "temp.sample_results (\n  sample_id INTEGER NOT NULL,"
                   : "sample_results (\n  sample_id INTEGER NOT NULL REFERENCES samples(id) ON "
                     "DELETE CASCADE,";
  sql += "\n  part      INTEGER NOT NULL";
  const int k = ResultColumns(effects);
  for (int j = 0; j < k; ++j) {
    sql += ",\n ";
    for (const char* q : ResultQuantities()) {
      sql += ' ';  // (not " " + ...: GCC 12 warns falsely of -Wrestrict there)
      sql += ResultColumn(q, j);
      sql += " REAL,";
    }
    sql.pop_back();
  }
  sql += ",\n  PRIMARY KEY (sample_id, part)\n);\n";
  return sql;
}

namespace {

// The column of quantity q of the effect whose index within its part is `local`, as a search
// over [lo, hi): log2(K) comparisons a row, not K (a CASE of K arms took 15x as long).
std::string PickColumn(const char* q, const std::string& local, int lo, int hi) {
  if (hi - lo == 1) return "r." + ResultColumn(q, lo);
  const int mid = (lo + hi) / 2;
  return "CASE WHEN " + local + " < " + std::to_string(mid) + " THEN " +
         PickColumn(q, local, lo, mid) + " ELSE " + PickColumn(q, local, mid, hi) + " END";
}

}  // namespace

std::string ResultsViewStatement(int effects) {
  const int k = ResultColumns(effects);
  const bool parts = ResultParts(effects) > 1;
  const std::string local = parts ? "e.effect_index % " + std::to_string(k) : "e.effect_index";
  std::string sql = "CREATE VIEW sample_effects AS\nSELECT r.sample_id, e.id AS effect_id";
  for (const char* q : ResultQuantities()) sql += ",\n  " + PickColumn(q, local, 0, k) + " AS " + q;
  sql += "\nFROM effects e JOIN sample_results r";
  if (parts) sql += " ON r.part = e.effect_index / " + std::to_string(k);
  return sql;
}

std::string ResultsViewSql(int effects) {
  return "\n-- Version 4's table sample_effects, a row per successful sample and effect, as a view "
         "over\n-- sample_results.\n" +
         ResultsViewStatement(effects) + ";\n";
}

std::string ViewsSql(int version) {
  std::string sql;
  for (const ViewDefinition& v : ViewList(version)) {
    sql += '\n';  // (piece by piece: GCC 12 warns falsely of -Wrestrict on "\n" + std::string)
    sql += v.sql;
    sql += ";\n";
  }
  return sql;
}

std::string TemporaryViewsSql(int effects, const std::vector<std::string>& skip) {
  auto skipped = [&](const char* name) {
    return std::find(skip.begin(), skip.end(), name) != skip.end();
  };
  auto temporary = [](const std::string& statement) {
    // "CREATE VIEW name AS ..." -> "DROP VIEW IF EXISTS temp.name; CREATE TEMP VIEW name AS ..."
    const std::size_t name_at = std::string("CREATE VIEW ").size();
    const std::string name = statement.substr(name_at, statement.find(' ', name_at) - name_at);
    return "DROP VIEW IF EXISTS temp." + name + ";\nCREATE TEMP VIEW " + statement.substr(name_at) +
           ";\n";
  };
  std::string sql;
  if (!skipped("sample_effects")) sql += temporary(ResultsViewStatement(effects));
  for (const ViewDefinition& v : ViewList())
    if (!skipped(v.name)) sql += temporary(v.sql);
  return sql;
}

std::string SchemaSql(int effects, int version) {
  return TablesSql() + ResultsTableSql(effects) + ResultsViewSql(effects) + ViewsSql(version);
}

const std::string& MigrateSql(int version) {
  // Each version's step: version 3 added cells.traffic and the parameters tables; version 5
  // packed the results (the store's: MigrateResults); version 6 the digest and the checksums
  // (NULL here: the store computes them, invariant 10); and every version the statistics it
  // added (daf_statistics_fields.hpp: the p95's bounds with 3, the Gumbel fit with 4). Then the
  // views are made again, of this version.
  static const std::array<std::string, kSchemaVersion + 1> steps = [] {
    std::array<std::string, kSchemaVersion + 1> own;
    own[3] = "\nALTER TABLE cells ADD COLUMN traffic TEXT NOT NULL DEFAULT '';\n";
    own[6] =
        "\nALTER TABLE studies ADD COLUMN config_digest TEXT;\nALTER TABLE samples ADD COLUMN "
        "checksum INTEGER;\n";
    for (int v = 3; v <= kSchemaVersion; ++v) own[v] += StatisticsAddedSql(v);
    own[3] += ParametersTablesSql();
    return own;
  }();
  static const std::array<std::string, kSchemaVersion + 1> from = [] {
    std::string views;
    for (const ViewDefinition& v : ViewList())
      views += "DROP VIEW IF EXISTS " + std::string(v.name) + ";\n";
    views += ViewsSql();
    std::array<std::string, kSchemaVersion + 1> sql;
    for (int old = 2; old < kSchemaVersion; ++old) {
      for (int v = old + 1; v <= kSchemaVersion; ++v) sql[old] += steps[v];
      sql[old] += views;
    }
    return sql;
  }();
  return from[std::clamp(version, 2, kSchemaVersion)];
}

const std::string& OldVersionViewsSql(int version) {
  static const std::string common = R"sql(
CREATE TEMP VIEW cells AS SELECT *, '' AS traffic FROM main.cells;
CREATE TEMP VIEW parameters AS
SELECT NULL AS id, NULL AS study_id, NULL AS parameter_index, NULL AS name, NULL AS unit WHERE 0;
CREATE TEMP VIEW sample_parameters AS
SELECT NULL AS sample_id, NULL AS parameter_id, NULL AS value WHERE 0;
)sql";
  // Version 1's cell_effect_stats is Version1ViewsSql's, with the columns already.
  static const std::string v2 = common + R"sql(
CREATE TEMP VIEW cell_effect_stats AS
SELECT *)sql" + NullStatisticsAfter(2) +
                                R"sql( FROM main.cell_effect_stats;
)sql";
  // Version 3 lacks only the Gumbel columns.
  static const std::string v3 = "\nCREATE TEMP VIEW cell_effect_stats AS\nSELECT *" +
                                NullStatisticsAfter(3) + " FROM main.cell_effect_stats;\n";
  // Versions 4 and later lack the statistics added after them, if any (none so far).
  static const std::array<std::string, kSchemaVersion + 1> later = [] {
    std::array<std::string, kSchemaVersion + 1> sql;
    for (int v = 4; v <= kSchemaVersion; ++v) {
      const std::string nulls = NullStatisticsAfter(v);
      if (!nulls.empty())
        sql[v] = "\nCREATE TEMP VIEW cell_effect_stats AS\nSELECT *" + nulls +
                 " FROM main.cell_effect_stats;\n";
    }
    return sql;
  }();
  return version >= 4   ? later[std::min(version, kSchemaVersion)]
         : version == 3 ? v3
         : version == 2 ? v2
                        : common;
}

const std::string& Version1ViewsSql() {
  // A version-1 sample stored max |w| only, not the signed extremes: those are NULL here.
  static const std::string sql = R"sql(
CREATE TEMP VIEW effects AS
SELECT id, study_id, point_index AS effect_index, label, 'deflection' AS kind, 'm' AS unit, x, y,
       NULL AS y0, NULL AS y1, NULL AS support, NULL AS side
FROM main.points;

CREATE TEMP VIEW sample_effects AS
SELECT sample_id, point_id AS effect_id, daf, NULL AS dyn_max, NULL AS dyn_min, NULL AS sta_max,
       NULL AS sta_min
FROM main.sample_points;

CREATE TEMP VIEW cell_effect_stats AS
SELECT cell_id, point_id AS effect_id, n, )sql" +
                                 StatisticsOf(2, "") + NullStatisticsAfter(2) + R"sql(
FROM main.cell_point_stats;
)sql";
  return sql;
}

}  // namespace bridgemc::storage

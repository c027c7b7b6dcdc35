#include "store_checks.hpp"

#include <algorithm>
#include <cmath>

#include "migrations.hpp"
#include "packed_results.hpp"
#include "sample_checksum.hpp"
#include "schema.hpp"
#include "schema_objects.hpp"

namespace bridgemc::storage {

namespace {

// Every table and view with the columns this program reads and writes: a file that lacks one
// was not made by this schema, or was edited.
// Version 1's tables are main.points, main.sample_points and main.cell_point_stats (version 2
// has views of those names); the temporary views of Version1ViewsSql() stand in for version 2's.
// sample_results is checked with its columns once the effects are known (CheckResultsTable).
const char* const kRequiredColumns[] = {
    "SELECT id, name, config_json, master_seed, program_version, state, samples_budget, "
    "created_at, started_at, finished_at, runner_pid, runner_host, last_error FROM studies",
    "SELECT id, study_id, cell_index, road_class, A_r_nominal, speed_kmh, load_path, load_path_y, "
    "vehicle_mass_kg, samples_budget, state, n_used, traffic FROM cells",
    "SELECT id, study_id, effect_index, label, kind, unit, x, y, y0, y1, support, side FROM "
    "effects",
    "SELECT id, cell_id, sample_index, A_r, status, error, lift_off_steps, max_contact_N, "
    "w_max_abs_deck, steps, wall_s FROM samples",
    "SELECT sample_id, effect_id, daf, dyn_max, dyn_min, sta_max, sta_min FROM sample_effects",
    "SELECT cell_id, effect_id, n, mean, std, ci95_low, ci95_high, p50, p90, p95, p99, max FROM "
    "cell_effect_stats",
    "SELECT study_id, at_unix, samples_done FROM commits",
    "SELECT effect, kind, unit, effect_index, point, n, mean FROM daf_stats",
    "SELECT effect, kind, unit, effect_index, point, max_mean FROM daf_envelope",
    "SELECT * FROM cell_summary",
    "SELECT id, study_id, point_index, label, x, y FROM points",
    "SELECT sample_id, point_id, daf, w_dyn_max_abs, w_sta_max_abs FROM sample_points",
    "SELECT cell_id, point_id, n, mean, p95 FROM cell_point_stats",
    "SELECT id, study_id, parameter_index, name, unit FROM parameters",
    "SELECT sample_id, parameter_id, value FROM sample_parameters",
    "SELECT study_id, cell_index, sample_index, sample_id, status, name, unit, value FROM "
    "sample_parameter_values",
};

}  // namespace

void StoreChecks::CheckStructure(std::vector<std::string>* all) {
  // Problems of this check alone (*all may hold others already); each part says whether the
  // next can be asked of the file.
  std::vector<std::string> found;
  const bool ok =
      MakeViews(&found) && CheckTables(&found) && CheckStudyRow(&found) && CheckNumbering(&found);
  if (ok) CheckCells(&found);
  all->insert(all->end(), found.begin(), found.end());
}

// The views this connection reads an older or a read-only file through (invariant 9).
bool StoreChecks::MakeViews(std::vector<std::string>* problems) {
  if (c_.version == 1 && !c_.v1_views) {
    try {
      c_.db.Exec(Version1ViewsSql());
      c_.v1_views = true;
    } catch (const SqliteError& e) {
      problems->push_back(std::string("a version-1 file without its tables (") + e.what() + ")");
      return false;
    }
  }
  if (c_.version < kSchemaVersion && !c_.old_views) {
    c_.db.Exec(OldVersionViewsSql(c_.version));
    c_.old_views = true;
  }
  // Invariant 9: a reader reads through the schema's own views, never the file's (which may have
  // been replaced: readers take the file as they find it), but for the names that are tables in
  // an old file (and version 1's sample_effects, a shim of Version1ViewsSql).
  if (c_.db.read_only() && !c_.own_views) {
    std::vector<std::string> skip = TableNames(c_.db);
    if (c_.version == 1) skip.push_back("sample_effects");
    try {
      const auto effects = c_.db.QueryInt("SELECT COUNT(*) FROM effects").value_or(0);
      c_.db.Exec(
          TemporaryViewsSql(static_cast<int>(std::min<std::int64_t>(effects, 1000000)), skip));
      c_.own_views = true;
    } catch (const SqliteError& e) {
      problems->push_back(std::string("its views cannot be made over its tables (") + e.what() +
                          ")");
      return false;
    }
  }
  return true;
}

// The packed results' table and every table and view with the columns this program reads.
bool StoreChecks::CheckTables(std::vector<std::string>* problems) {
  // The packed results' columns first: the views over them read them.
  try {
    CheckResultsTable(problems);
  } catch (const SqliteError&) {
    // no effects table: said below
  }
  if (!problems->empty()) return false;
  for (const char* sql : kRequiredColumns) {
    try {
      c_.db.Prepare(std::string(sql) + " LIMIT 0");
    } catch (const SqliteError& e) {
      problems->push_back(std::string("the schema lacks what \"") + std::string(sql).substr(0, 40) +
                          "...\" reads (" + e.what() + ")");
      return false;  // nothing below can be asked of such a file
    }
  }
  return true;
}

// Exactly one study, of a known state, its configuration text (invariant 1's file).
bool StoreChecks::CheckStudyRow(std::vector<std::string>* problems) {
  const auto studies = c_.db.QueryInt("SELECT COUNT(*) FROM studies").value_or(0);
  if (studies != 1) {
    problems->push_back("it holds " + std::to_string(studies) + " studies, not one");
    return false;
  }
  {
    Statement s = c_.db.Prepare("SELECT id, state, typeof(config_json) FROM studies");
    s.Step();
    c_.study_id = s.Int(0);
    if (!ParseStudyState(s.Text(1)))
      problems->push_back("studies.state is \"" + s.Text(1) + "\", not a state");
    if (s.Text(2) != "text") problems->push_back("studies.config_json is not text");
  }
  return true;
}

// Cells and effects numbered 0..n-1, each once, all of this study.
bool StoreChecks::CheckNumbering(std::vector<std::string>* problems) {
  const struct {
    const char* table;
    const char* column;
  } numbered[] = {{"cells", "cell_index"}, {"effects", "effect_index"}};
  for (const auto& t : numbered) {
    Statement s = c_.db.Prepare(std::string("SELECT COUNT(*), COUNT(DISTINCT ") + t.column +
                                "), MIN(" + t.column + "), MAX(" + t.column +
                                "), SUM(study_id <> ?)"
                                " FROM " +
                                t.table);
    s.Bind(1, c_.study_id);
    s.Step();
    const auto n = s.Int(0);
    if (n == 0) {
      problems->push_back(std::string("it has no ") + t.table);
    } else if (s.Int(1) != n || s.Int(2) != 0 || s.Int(3) != n - 1) {
      problems->push_back(std::string(t.table) + "." + t.column + " must number them 0.." +
                          std::to_string(n - 1) + " (found " + std::to_string(s.Int(1)) +
                          " distinct values from " + std::to_string(s.Int(2)) + " to " +
                          std::to_string(s.Int(3)) + ")");
    }
    if (s.Int(4) != 0) problems->push_back(std::string(t.table) + " of another study");
  }
  return problems->empty();
}

// Per cell: its budget, its stop and the range of its sample indices (invariant 7: no sample at or
// past a stopped cell's n_used); the study's budget their sum.
void StoreChecks::CheckCells(std::vector<std::string>* problems) {
  // By the index on (cell_id, sample_index): cheap however many samples there are.
  Statement c = c_.db.Prepare(
      "SELECT c.cell_index, c.samples_budget, c.state, c.n_used, "
      "(SELECT MIN(sample_index) FROM samples WHERE cell_id = c.id), "
      "(SELECT MAX(sample_index) FROM samples WHERE cell_id = c.id) FROM cells c "
      "ORDER BY c.cell_index");
  long budget_sum = 0;
  while (c.Step()) {
    const std::string cell = "cell " + std::to_string(c.Int(0));
    const auto budget = c.Int(1);
    budget_sum += budget;
    if (budget < 1 || budget > 1000000000) {
      problems->push_back(cell + ": samples_budget " + std::to_string(budget) + " is not >= 1");
      continue;
    }
    const std::string state = c.Text(2);
    const bool stopped = state == "stopped";
    if (state != "open" && !stopped) problems->push_back(cell + ": state \"" + state + "\"");
    if (stopped == c.IsNull(3))
      problems->push_back(cell + ": n_used must be set exactly when the cell is stopped");
    if (!c.IsNull(3) && (c.Int(3) < 0 || c.Int(3) > budget))
      problems->push_back(cell + ": n_used " + std::to_string(c.Int(3)) + " outside 0.." +
                          std::to_string(budget));
    if (!c.IsNull(4)) {
      const auto limit = c.IsNull(3) ? budget : c.Int(3);
      if (c.Int(4) < 0 || c.Int(5) >= limit)
        problems->push_back(cell + ": a sample index outside 0.." + std::to_string(limit - 1) +
                            " (found " + std::to_string(c.Int(4)) + " to " +
                            std::to_string(c.Int(5)) + ")");
    }
  }
  const auto stored = c_.db.QueryInt("SELECT samples_budget FROM studies").value_or(-1);
  if (stored != budget_sum)
    problems->push_back("studies.samples_budget " + std::to_string(stored) +
                        " is not the sum of the cells' budgets, " + std::to_string(budget_sum));
}

void StoreChecks::CheckResultsTable(std::vector<std::string>* problems) {
  // An old file's table was checked with the other tables; its packed copy is made when read.
  if (c_.version < kPackedResultsVersion) return;
  const int n = static_cast<int>(EffectRowIds(c_.db).size()), k = PackedLayout(n).per_part();
  try {
    c_.db.Prepare("SELECT sample_id, part" + ResultColumnList(n, "") +
                  " FROM sample_results LIMIT 0");
  } catch (const SqliteError& e) {
    problems->push_back("sample_results lacks the columns of " + std::to_string(n) + " effects (" +
                        e.what() + ")");
    return;
  }
  const auto columns =
      c_.db.QueryInt("SELECT COUNT(*) FROM pragma_table_info('sample_results')").value_or(0);
  if (columns != 2 + 5 * k)
    problems->push_back("sample_results has " + std::to_string(columns) + " columns, not the " +
                        std::to_string(2 + 5 * k) + " of " + std::to_string(n) + " effects");
}

std::vector<std::string> StoreChecks::CheckInvariants() {
  std::vector<std::string> problems = c_.foreign;  // invariant 9
  CheckFile(&problems);
  CheckStructure(&problems);
  if (!problems.empty()) return problems;
  CheckDigest(&problems);
  CheckSamples(&problems);
  CheckParameters(&problems);
  CheckCompleteness(&problems);
  return problems;
}

// The file as SQLite sees it, the ground the numbered invariants stand on: its integrity check
// and every foreign key.
void StoreChecks::CheckFile(std::vector<std::string>* problems) {
  {
    Statement s = c_.db.Prepare("PRAGMA integrity_check");
    while (s.Step()) {
      if (s.Text(0) != "ok") problems->push_back("integrity_check: " + s.Text(0));
    }
  }
  {
    Statement s = c_.db.Prepare("PRAGMA foreign_key_check");
    long n = 0;
    std::string first;
    while (s.Step()) {
      if (n++ == 0) first = s.Text(0) + " row " + std::to_string(s.Int(1)) + " -> " + s.Text(2);
    }
    if (n)
      problems->push_back("foreign keys: " + std::to_string(n) + " rows refer to nothing (" +
                          first + ")");
  }
}

void StoreChecks::CheckDigest(std::vector<std::string>* problems) {
  // Invariant 10: the configuration's digest (a file of version 6; older ones have none).
  if (c_.version >= kChecksumVersion) {
    Statement d = c_.db.Prepare("SELECT config_digest, config_json FROM studies WHERE id = ?");
    d.Bind(1, c_.study_id);
    d.Step();
    if (d.IsNull(0) || d.Text(0) != ConfigDigest(d.Text(1)))
      problems->push_back(
          "studies.config_json is not the configuration its samples were computed from (its "
          "digest is not config_digest): the configuration, or the digest, was edited");
  }
}

void StoreChecks::CheckSamples(std::vector<std::string>* problems) {
  const bool checksums = c_.version >= kChecksumVersion;  // invariant 10
  // Every sample: its status, its error, its results' rows, and every number a finite REAL, with
  // the DAF exactly the rule applied to the stored extremes (a flipped bit shows here), written
  // out here as the README states it, not taken from the engine: for a deflection
  // max(|dyn_max|, |dyn_min|) / max(|sta_max|, |sta_min|), > 0; for any other effect the static
  // extreme of larger magnitude, against the dynamic extreme of its sign (invariant 5). (A
  // version-1 file's magnitudes show as +-|w|: its daf = w_dyn_max_abs / w_sta_max_abs.) And,
  // in a file of version 6, its checksum (invariant 10).
  const std::size_t np = c_.effect_id.size();
  auto rule_holds = [&](std::size_t e, const SampleRecord& r) {
    const double daf = r.daf[e], dyn_max = r.dyn_max[e], dyn_min = r.dyn_min[e],
                 sta_max = r.sta_max[e], sta_min = r.sta_min[e];
    if (c_.effect_kind[e] == EffectKind::kDeflection)
      return daf == std::max(std::abs(dyn_max), std::abs(dyn_min)) /
                        std::max(std::abs(sta_max), std::abs(sta_min)) &&
             daf > 0;
    const double sta = std::abs(sta_max) >= std::abs(sta_min) ? sta_max : sta_min;
    return daf == (sta > 0 ? dyn_max : dyn_min) / sta;
  };
  long bad = 0;
  auto report = [&](const std::string& what) {
    if (bad++ < 20) problems->push_back(what);
  };
  const std::size_t nparameters = c_.parameter_id.size();
  reader_.ForEachStoredSample([&](const StudyReader::StoredRows& x) {
    const SampleRecord& r = x.record;
    const std::string at =
        "cell " + std::to_string(r.cell_index) + " sample " + std::to_string(r.sample_index) + ": ";
    if (x.status == "ok") {
      if (x.results != static_cast<long>(np))
        report(at + "has " + std::to_string(x.results) + " effects' results, not " +
               std::to_string(np));
      long wrong = x.wrong;
      for (std::size_t e = 0; e < np; ++e)
        if (x.present[e] == 1 && !rule_holds(e, r)) ++wrong;
      if (wrong > 0)
        report(at + std::to_string(wrong) +
               " results that are not finite numbers, or whose DAF is not the DAF rule applied "
               "to the stored extremes");
      if (r.steps < 1) report(at + "ok with no time step");
      if (!r.error.empty()) report(at + "ok, yet it has an error text (\"" + r.error + "\")");
    } else if (x.status == "failed") {
      if (x.results != 0) report(at + "failed, yet it has effects' results");
      if (r.error.empty()) report(at + "failed without its reason");
    } else {
      report(at + "status \"" + x.status + "\"");
    }
    if (x.misplaced > 0)
      report(at + std::to_string(x.misplaced) +
             " results rows of a part it cannot have, or twice, or numbers past its last effect");
    if (x.a_r_type != "real" && x.a_r_type != "integer") report(at + "A_r is not a number");
    // Invariant 4, counted here; the parameters' values are checked below.
    if (r.parameters.size() != nparameters)
      report(at + std::to_string(r.parameters.size()) + " drawn parameters, not " +
             std::to_string(nparameters));
    if (checksums && (!x.checksum || *x.checksum != SampleChecksum(c_.digest, r)))
      report(at +
             "its numbers are not those it was stored with (its checksum differs): a value "
             "of it, its place, or the configuration was edited");
  });
  if (bad > 20) problems->push_back(std::to_string(bad - 20) + " more problems with samples");
}

// Invariant 4: every drawn parameter a finite number (their count per sample: CheckSamples).
void StoreChecks::CheckParameters(std::vector<std::string>* problems) {
  {
    const char* const finite = " BETWEEN -1.7976931348623157e308 AND 1.7976931348623157e308";
    Statement p = c_.db.Prepare(
        "SELECT c.cell_index, s.sample_index FROM sample_parameters sp JOIN samples s ON s.id = "
        "sp.sample_id JOIN cells c ON c.id = s.cell_id WHERE NOT (typeof(sp.value) IN ('real', "
        "'integer') AND sp.value" +
        std::string(finite) + ") ORDER BY c.cell_index, s.sample_index LIMIT 20");
    while (p.Step())
      problems->push_back("cell " + std::to_string(p.Int(0)) + " sample " +
                          std::to_string(p.Int(1)) +
                          ": a drawn parameter that is not a finite "
                          "number");
  }
}

// Samples of no cell; invariant 7: a complete study holds every sample its cells need.
void StoreChecks::CheckCompleteness(std::vector<std::string>* problems) {
  const auto orphans =
      c_.db.QueryInt("SELECT COUNT(*) FROM samples WHERE cell_id NOT IN (SELECT id FROM cells)")
          .value_or(0);
  if (orphans)
    problems->push_back(std::to_string(orphans) + " samples of cells that are not there");
  if (reader_.Study().state == StudyState::kComplete) {
    Statement c = c_.db.Prepare(
        "SELECT c.cell_index, COALESCE(c.n_used, c.samples_budget), (SELECT COUNT(*) FROM samples "
        "WHERE cell_id = c.id AND sample_index < COALESCE(c.n_used, c.samples_budget)) FROM "
        "cells c WHERE c.study_id = ? ORDER BY c.cell_index");
    c.Bind(1, c_.study_id);
    while (c.Step()) {
      if (c.Int(2) != c.Int(1))
        problems->push_back("cell " + std::to_string(c.Int(0)) + ": " + std::to_string(c.Int(2)) +
                            " of its " + std::to_string(c.Int(1)) +
                            " samples in a study marked complete (samples were deleted)");
    }
  }
}
}  // namespace bridgemc::storage

// The SQLite schema of a bridgemc study file: the study's single source of truth.
//
// What it stores: one study (its full configuration with the base case inlined, its master seed
// and state), its cells (one road, speed, load path and vehicle mass each), its load effects
// (deflections, moments, reactions, shears: kind, unit, location), every sample (one coupled run)
// and every sample's result for every effect, the statistics derived from them, and a log of
// commits for progress and rates, and the vehicle parameters drawn per sample.
//
// Version 5 packs a sample's results in one row of `sample_results` (five columns per effect,
// made for the study's number of effects; kEffectsPerRow effects a row, more rows a sample
// beyond), with `sample_effects`, version 4's table of a row per sample and effect, as a view
// over it: one insert a sample instead of one per effect, which is what lets one writer take
// 20 000 samples/s of 60 effects (README, "The writer's ceiling"); the same REAL values, so
// every query of version 4 reads the same numbers. New files have 16 KiB pages (a row of 60
// effects is 2.7 KB: on 4 KiB pages one row a page, 1.5x the file).
// Version 4 (bridgemc 0.5) had the table sample_effects; version 3 (bridgemc 0.3) also lacked
// the Gumbel fit's columns of cell_effect_stats; version 2 (bridgemc 0.2) also `parameters`,
// `sample_parameters` (no parameter was drawn) and `cells.traffic` (no grid over traffic):
// opened for writing either gains them (MigrateSql, then the results packed by the store),
// read-only it shows them (OldVersionViewsSql, and its results copied into a temporary
// sample_results when first read). Version 1 (bridgemc 0.1) had `points`, `sample_points` and
// `cell_point_stats` tables of deflections only: later versions keep them as views over the
// deflection effects, so queries written for version 1 still run.
//
// Version 6 (bridgemc 0.7) ties every sample to what it was computed from: the study's
// config_digest (of its config_json) and each sample's checksum (of the digest and every value
// the file holds of the sample); version 5 (0.6) lacked both. A file of version 2 to 5 opened
// for writing gains them, computed from the file as it is then (after `study verify`'s checks
// passed: study_service.cpp).
//
// Version 7 (bridgemc 0.8) changes a view only: daf_envelope breaks a tie of two cells at one
// speed by the lower cell index (version 6 left it to SQLite's row order) and names the cells of
// its maxima; it is the one envelope there is (the report reads it: study_queries.hpp). A file
// of version 6 opened for writing has its views made again; read, it is shown through them.
//
// Invariants (cited by number in the code that keeps them and in the tests that check them):
//  1. application_id = 'BRMC' and user_version = kSchemaVersion (1 to 6 read as older versions);
//     any other file is refused;
//  2. WAL journal, foreign keys on, synchronous FULL: a committed sample survives a crash;
//  3. a successful sample has ResultParts(effects) sample_results rows, every effect's five
//     numbers in them and NULL past the last effect; a failed sample has status 'failed', its
//     error text, and no sample_results rows; a successful one has no error text; one
//     transaction writes a sample and its rows;
//  4. in a study that draws parameters every sample, failed or not, has one sample_parameters row
//     per parameter (written in the same transaction); in one that draws none, there are none;
//  5. a stored daf is the DAF rule applied to the stored extremes, bit for bit;
//  6. (cell, sample_index) is unique: no sample is stored twice, whatever resumes happened;
//  7. a cell is stopped exactly where the study's stopping rule stops it on the cell's stored
//     samples (never without a rule), at n_used, and then holds samples 0..n_used-1 only; a
//     complete study holds every sample its cells need (0..n_used-1, or its whole budget);
//  8. cell_effect_stats is a pure function of the samples it summarises (taken in sample order),
//     so it is bit-identical however the samples were produced;
//  9. the file holds the schema objects bridgemc made and no other: no trigger, no table, index
//     or view of another name, every view's SQL and every index's the schema's, every table's
//     columns the schema's (schema_objects.hpp); a file that breaks this is never written, and
//     read only through bridgemc's own temporary views;
// 10. studies.config_digest is ConfigDigest(config_json) and every sample's checksum is
//     SampleChecksum(config_digest, the sample as stored) (sample_checksum.hpp): an edit of the
//     configuration, of a sample or of a result, down to one bit, is found by `study verify`.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace bridgemc::storage {

constexpr int kSchemaVersion = 7;
// The first version with studies.config_digest and samples.checksum (invariant 10).
constexpr int kChecksumVersion = 6;
// The first version whose daf_envelope ties on the speed, then the cell index, and names the
// cells of its maxima (cell_at_max_mean, cell_at_max_p95, cell_at_max_daf).
constexpr int kEnvelopeCellsVersion = 7;
// The first version that packs a sample's results in sample_results rows.
constexpr int kPackedResultsVersion = 5;
constexpr int kApplicationId = 0x42524D43;  // "BRMC"
// The page size of a new file: 16 KiB holds 5 result rows of 60 effects (2.7 KB each).
constexpr int kPageSize = 16384;
// Effects a sample_results row holds: 5 columns each plus 2 stay within SQLite's default
// limit of 2000 columns (SQLITE_MAX_COLUMN; kMaxEffects = 2000 effects take 10 rows).
constexpr int kEffectsPerRow = 200;

// K: effects in a row of sample_results for a study of `effects` effects; its rows a sample.
int ResultColumns(int effects);
int ResultParts(int effects);
// "daf", "dyn_max", "dyn_min", "sta_max", "sta_min": a row's quantities per effect, in order.
const std::array<const char*, 5>& ResultQuantities();
// The column of quantity `quantity` of the j-th effect of a part: "daf_3".
std::string ResultColumn(const char* quantity, int j);
// The columns of a sample_results row of a study of `effects` effects after a reader's own, each
// as ", " + prefix + column: every quantity of every effect of a part, or (daf_only) the DAFs.
std::string ResultColumnList(int effects, const std::string& prefix, bool daf_only = false);
// The insert of one sample_results row into `table` ("sample_results", "temp.sample_results"):
// sample_id, part, then 5 K values.
std::string ResultsInsertSql(const std::string& table, int effects);

// The DDL of version kSchemaVersion (tables, indexes, views) for a study of `effects` effects;
// with the views of `version` (5 or later), which a file of that version has (its tables are
// compared by their columns: schema_objects.cpp).
std::string SchemaSql(int effects, int version = kSchemaVersion);
// sample_results for a study of `effects` effects (temporary: temp.sample_results, without the
// foreign key, which a read-only connection fills from an old file), and the view
// sample_effects over it.
std::string ResultsTableSql(int effects, bool temporary = false);
std::string ResultsViewSql(int effects);
// The view sample_effects as the one statement SQLite keeps of it (sqlite_master.sql).
std::string ResultsViewStatement(int effects);

// A view of the schema but sample_effects: its name and its statement as sqlite_master keeps it.
struct ViewDefinition {
  const char* name;
  std::string sql;
};
// The views of `version` (5 or later; the statistics daf_stats shows are those the version has).
const std::vector<ViewDefinition>& ViewList(int version = kSchemaVersion);
// Every view of ViewList(version), as SQL that makes them.
std::string ViewsSql(int version = kSchemaVersion);
// Every view of the schema (sample_effects and ViewList()) as a temporary view of the same name,
// which shadows the file's own for this connection (invariant 9), but those named in `skip` (an
// old file's tables of those names, or its shims'). Drops a temporary view of the name first.
std::string TemporaryViewsSql(int effects, const std::vector<std::string>& skip);
// Brings a version-2 to -6 file's other tables to version 7, a step per version: (from 2)
// cells.traffic (''), the p95's bounds, the parameters tables (empty); (from 2 or 3) the Gumbel
// fit's columns (NULL until the statistics are recomputed); (all) the columns of the digest and
// the checksums, NULL, any statistic added since (daf_statistics_fields.hpp), and the views made
// again. The results' table and the checksums are the store's to migrate (they need the effects
// and every sample).
const std::string& MigrateSql(int version);
// Temporary views that show what later versions added for a read-only file of an older version:
// cells with traffic '', the parameters tables empty, the p95's bounds and the Gumbel fit NULL,
// any statistic added after its version NULL.
// (TemporaryViewsSql makes the schema's views over them.)
const std::string& OldVersionViewsSql(int version);
// Temporary views that show a version-1 file as version 2 to this connection (effects,
// sample_effects, cell_effect_stats).
const std::string& Version1ViewsSql();

}  // namespace bridgemc::storage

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
// Invariants:
//  - application_id = 'BRMC' and user_version = kSchemaVersion; any other file is refused;
//  - WAL journal, foreign keys on, synchronous FULL: a committed sample survives a crash;
//  - a successful sample has ResultParts(effects) sample_results rows, every effect's five
//    numbers in them and NULL past the last effect; a failed sample has status 'failed', its
//    error text, and no sample_results rows; one transaction writes a sample and its rows;
//  - in a study that draws parameters every sample, failed or not, has one sample_parameters row
//    per parameter (written in the same transaction); in one that draws none, there are none;
//  - a stored daf is the DAF rule applied to the stored extremes, bit for bit;
//  - (cell, sample_index) is unique: no sample is stored twice, whatever resumes happened;
//  - a cell stopped by the stopping rule at n_used holds samples 0..n_used-1 only;
//  - cell_effect_stats is a pure function of the samples it summarises (taken in sample order),
//    so it is bit-identical however the samples were produced.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace bridgemc::storage {

constexpr int kSchemaVersion = 5;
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

// The DDL of version kSchemaVersion (tables, indexes, views) for a study of `effects` effects.
std::string SchemaSql(int effects);
// sample_results for a study of `effects` effects (temporary: temp.sample_results, without the
// foreign key, which a read-only connection fills from an old file), and the view
// sample_effects over it.
std::string ResultsTableSql(int effects, bool temporary = false);
std::string ResultsViewSql(int effects);
// Brings a version-2, -3 or -4 file's other tables to version 5: (from 2) cells.traffic (''),
// the p95's bounds, the parameters tables (empty); (from 2 or 3) the Gumbel fit's columns (NULL
// until the statistics are recomputed); the views made again. The results' table is the
// store's to migrate (it needs the effects).
const std::string& MigrateSql(int version);
// Temporary views that show what later versions added for a read-only file of version 1, 2 or 3:
// cells with traffic '', the parameters tables empty, the p95's bounds and the Gumbel fit NULL.
const std::string& OldVersionViewsSql(int version);
// Temporary views that show a version-1 file as version 2 to this connection (effects,
// sample_effects, cell_effect_stats, and daf_stats / daf_envelope with their effect columns).
const std::string& Version1ViewsSql();

}  // namespace bridgemc::storage

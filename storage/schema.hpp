// The SQLite schema of a bridgemc study file: the study's single source of truth.
//
// What it stores: one study (its full configuration with the base case inlined, its master seed
// and state), its cells (one road, speed, load path and vehicle mass each), its load effects
// (deflections, moments, reactions, shears: kind, unit, location), every sample (one coupled run)
// and every sample's result for every effect, the statistics derived from them, and a log of
// commits for progress and rates, and the vehicle parameters drawn per sample. Version 4;
// version 3 (bridgemc 0.3) lacked the Gumbel fit's columns of cell_effect_stats; version 2
// (bridgemc 0.2) also `parameters`, `sample_parameters` (no parameter was drawn) and
// `cells.traffic` (no grid over traffic): opened for writing either gains them (MigrateSql),
// read-only it shows them empty (OldVersionViewsSql). Version 1 (bridgemc 0.1) had `points`,
// `sample_points` and `cell_point_stats` tables of deflections only: later versions keep them as
// views over the deflection effects, so queries written for version 1 still run.
//
// Invariants:
//  - application_id = 'BRMC' and user_version = kSchemaVersion; any other file is refused;
//  - WAL journal, foreign keys on, synchronous FULL: a committed sample survives a crash;
//  - a sample row exists only with all its sample_effects rows (one transaction writes both), and
//    a failed sample has status 'failed', its error text, and no sample_effects rows;
//  - in a study that draws parameters every sample, failed or not, has one sample_parameters row
//    per parameter (written in the same transaction); in one that draws none, there are none;
//  - a stored daf is the DAF rule applied to the stored extremes, bit for bit;
//  - (cell, sample_index) is unique: no sample is stored twice, whatever resumes happened;
//  - a cell stopped by the stopping rule at n_used holds samples 0..n_used-1 only;
//  - cell_effect_stats is a pure function of the samples it summarises (taken in sample order),
//    so it is bit-identical however the samples were produced.
#pragma once

#include <string>

namespace bridgemc::storage {

constexpr int kSchemaVersion = 4;
constexpr int kApplicationId = 0x42524D43;  // "BRMC"

// The DDL of version kSchemaVersion (tables, indexes, views).
const std::string& SchemaSql();
// Brings a version-2 or -3 file to version 4: (from 2) cells.traffic (''), the p95's bounds, the
// parameters tables (empty); the Gumbel fit's columns (NULL until the statistics are
// recomputed); the views made again.
const std::string& MigrateSql(int version);
// Temporary views that show what later versions added for a read-only file of version 1, 2 or 3:
// cells with traffic '', the parameters tables empty, the p95's bounds and the Gumbel fit NULL.
const std::string& OldVersionViewsSql(int version);
// Temporary views that show a version-1 file as version 2 to this connection (effects,
// sample_effects, cell_effect_stats, and daf_stats / daf_envelope with their effect columns).
const std::string& Version1ViewsSql();

}  // namespace bridgemc::storage

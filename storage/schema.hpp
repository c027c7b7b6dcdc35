// The SQLite schema of a bridgemc study file: the study's single source of truth.
//
// What it stores: one study (its full configuration with the base case inlined, its master seed
// and state), its cells (one road, speed, load path and vehicle mass each), its evaluation
// points, every sample (one coupled run) and every sample's result at every point, the
// statistics derived from them, and a log of commits for progress and rates.
//
// Invariants:
//  - application_id = 'BRMC' and user_version = kSchemaVersion; any other file is refused;
//  - WAL journal, foreign keys on, synchronous FULL: a committed sample survives a crash;
//  - a sample row exists only with all its sample_points rows (one transaction writes both), and
//    a failed sample has status 'failed', its error text, and no sample_points rows;
//  - (cell, sample_index) is unique: no sample is stored twice, whatever resumes happened;
//  - a cell stopped by the stopping rule at n_used holds samples 0..n_used-1 only;
//  - cell_point_stats is a pure function of the samples it summarises (taken in sample order),
//    so it is bit-identical however the samples were produced.
#pragma once

#include <string>

namespace bridgemc::storage {

constexpr int kSchemaVersion = 1;
constexpr int kApplicationId = 0x42524D43;  // "BRMC"

// The DDL of version kSchemaVersion (tables, indexes, views).
const std::string& SchemaSql();

}  // namespace bridgemc::storage

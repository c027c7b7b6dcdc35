// The rows a study file holds, as the program reads and writes them: the study, its cells,
// effects and drawn parameters, what a new file starts with, and a cell's DAF statistics
// (schema.hpp gives the tables and their invariants).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "bridgemc/effect_kind.hpp"
#include "daf_statistics_fields.hpp"
#include "study_state.hpp"

namespace bridgemc::storage {

struct StudyRow {
  std::int64_t id = 0;
  StudyState state = StudyState::kPending;
  std::string name, config_json, program_version;
  std::int64_t master_seed = 0, samples_budget = 0;
  std::string created_at, started_at, finished_at, runner_host, last_error;
  std::string config_digest;  // ConfigDigest(config_json) (invariant 10); "" before version 6
  std::int64_t runner_pid = 0;
};

struct CellRow {
  std::int64_t id = 0;
  int cell_index = 0;
  std::string road_class;
  double A_r_nominal = 0, speed_kmh = 0, load_path_y = 0, vehicle_mass_kg = 0;
  std::string load_path, state;
  std::string traffic;  // grid.traffic's label, or ""
  int samples_budget = 0;
  int n_used = -1;  // -1 while open
};

// One load effect of the study (a row of `effects`); locations a kind does not have are absent.
struct EffectRow {
  std::int64_t id = 0;
  int effect_index = 0;
  std::string label;
  EffectKind kind = EffectKind::kDeflection;
  std::optional<double> x, y, y0, y1;
  std::optional<int> support;
  std::optional<ShearSide> side;
};

// A quantity drawn per sample (a row of `parameters`).
struct ParameterRow {
  std::int64_t id = 0;
  int parameter_index = 0;
  std::string name, unit;
};

// What a new study file starts with.
struct NewStudy {
  std::string name, config_json, program_version;
  std::int64_t master_seed = 0;
  std::vector<CellRow> cells;            // ids ignored
  std::vector<EffectRow> effects;        // ids ignored
  std::vector<ParameterRow> parameters;  // ids ignored; empty: none drawn
};

// Statistics of the DAF of one effect in one cell (a row of cell_effect_stats).
// (daf_statistics_fields.hpp: the statistics, and the one list of them.)
struct StatsRow : DafStatistics {
  int cell_index = 0, effect_index = 0;
};

}  // namespace bridgemc::storage

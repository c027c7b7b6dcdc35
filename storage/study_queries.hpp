// What `status` and `report` read of a study file: its progress, every cell's statistics, the
// envelope of a road class and what the report says of a road class.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "study_context.hpp"
#include "study_reader.hpp"
#include "study_rows.hpp"

namespace bridgemc::storage {

// Progress of a study as `status` shows it.
struct ProgressRow {
  long done = 0, needed = 0, failed = 0, stopped_cells = 0, cells = 0;
  double rate = 0;  // samples/s over the commits of the last 30 s, 0 when unknown
};

// The statistics of one effect in one cell, with where the cell is (cell_effect_stats joined to
// cells and effects).
struct CellStatsRow {
  int cell_index = 0, effect_index = 0;
  std::string road_class, load_path, traffic, effect;
  double speed_kmh = 0, vehicle_mass_kg = 0;
  EffectKind kind = EffectKind::kDeflection;
  StatsRow stats;
};

// One row of the DAF envelope of a road class and effect, in report order: the largest mean, p95
// and DAF over the class's cells (speeds, paths, masses, traffic), each with the cell where it
// occurs (ties: the lower speed, then the lower cell index): a row of the view daf_envelope.
struct EnvelopeRow {
  std::string road_class, effect;
  EffectKind kind = EffectKind::kDeflection;
  double max_mean = 0, speed_at_max_mean = 0, max_p95 = 0, speed_at_max_p95 = 0, max_daf = 0,
         speed_at_max_daf = 0;
  // The cells of the three maxima.
  const CellStatsRow *at_max_mean = nullptr, *at_max_p95 = nullptr, *at_max_daf = nullptr;
};

// What the report says of one road class: its A_r, samples, failures and lift-off.
struct RoadSummaryRow {
  double A_r_nominal = 0;
  long samples_ok = 0, samples_failed = 0;
  double lift_off_share = 0;                                 // of the successful samples
  std::vector<std::pair<double, double>> lift_off_by_speed;  // (km/h, share)
};

class StudyQueries {
 public:
  StudyQueries(StudyContext& context, StudyReader& reader) : c_(context), reader_(reader) {}

  ProgressRow Progress();
  // Every cell's statistics (cells in index order, effects in effect order; n = 0 rows included).
  std::vector<CellStatsRow> CellStatistics();
  // cell_effect_stats as stored, by (cell index, effect index); NaN for NULL.
  std::vector<StatsRow> LoadStatistics();
  // The view daf_envelope of this study, in report order; its rows point into `cells`
  // (CellStatistics()).
  std::vector<EnvelopeRow> Envelope(const std::vector<CellStatsRow>& cells);
  RoadSummaryRow RoadSummary(const std::string& road_class);

 private:
  StudyContext& c_;
  StudyReader& reader_;
};

}  // namespace bridgemc::storage

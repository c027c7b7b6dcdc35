#include "study_verify.hpp"

#include <cmath>
#include <cstring>

#include "config_error.hpp"
#include "study_runner.hpp"
#include "validation.hpp"

namespace bridgemc::study {

namespace {

bool SameBits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0 || (std::isnan(a) && std::isnan(b));
}

std::string Where(const storage::StatsRow& r) {
  return "cell " + std::to_string(r.cell_index) + " point " + std::to_string(r.point_index);
}

}  // namespace

StudyConfig StoredStudyConfig(storage::StudyStore& store) {
  const storage::StudyRow row = store.Study();
  try {
    return ParseStudyConfig(ParseJsonText(row.config_json, "config_json"));
  } catch (const ConfigError& e) {
    throw storage::SqliteError(
        SQLITE_CORRUPT, store.db().path() + ": its stored configuration is damaged: " + e.what());
  }
}

std::vector<std::string> CompareWithConfig(storage::StudyStore& store, const StudyConfig& config) {
  std::vector<std::string> problems;
  const std::vector<Cell> cells = EnumerateCells(config);
  const std::vector<storage::CellRow> rows = store.Cells();
  if (rows.size() != cells.size()) {
    problems.push_back("the file has " + std::to_string(rows.size()) +
                       " cells, its configuration " + std::to_string(cells.size()));
    return problems;
  }
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const Cell& c = cells[i];
    const storage::CellRow& r = rows[i];
    if (r.cell_index != c.index || r.road_class != c.road_label || r.A_r_nominal != c.A_r_nominal ||
        r.speed_kmh != c.speed_kmh || r.load_path != c.load_path ||
        r.load_path_y != c.load_path_y || r.vehicle_mass_kg != c.vehicle_mass_kg ||
        r.samples_budget != CellBudget(config, c))
      problems.push_back("cell " + std::to_string(i) + " is not the configuration's (" +
                         c.road_label + ", " + Num(c.speed_kmh) + " km/h, " + c.load_path + ", " +
                         Num(c.vehicle_mass_kg) + " kg, " + std::to_string(CellBudget(config, c)) +
                         " samples)");
  }
  const auto points = store.Points();
  if (points.size() != config.base.points.size()) {
    problems.push_back("the file has " + std::to_string(points.size()) +
                       " points, its configuration " + std::to_string(config.base.points.size()));
    return problems;
  }
  for (std::size_t i = 0; i < points.size(); ++i) {
    const EvalPoint& p = config.base.points[i];
    if (points[i].label != p.label || points[i].x != p.x || points[i].y != p.y)
      problems.push_back("point " + std::to_string(i) + " is not the configuration's " + p.label);
  }
  return problems;
}

VerifyReport VerifyStudy(storage::StudyStore& store) {
  VerifyReport report;
  report.problems = store.CheckInvariants();
  if (!report.problems.empty()) return report;
  report.notes.push_back("integrity check, foreign keys and every sample row: sound");
  StudyConfig config;
  try {
    config = StoredStudyConfig(store);
  } catch (const storage::SqliteError& e) {
    report.problems.push_back(e.what());
    return report;
  }
  for (auto& p : CompareWithConfig(store, config)) report.problems.push_back(std::move(p));
  if (!report.problems.empty()) return report;
  report.notes.push_back("the stored configuration describes the file's cells and points");
  const storage::StudyRow row = store.Study();
  if (row.state != storage::StudyState::kComplete) {
    report.notes.push_back(std::string("statistics not compared: the study is ") +
                           storage::StateName(row.state) +
                           "; they are recomputed when it completes");
    return report;
  }
  const auto computed = ComputeStatistics(store);
  const auto stored = store.LoadStatistics();
  if (computed.size() != stored.size()) {
    report.problems.push_back("cell_point_stats has " + std::to_string(stored.size()) +
                              " rows, the samples give " + std::to_string(computed.size()));
    return report;
  }
  long differ = 0;
  for (std::size_t i = 0; i < computed.size(); ++i) {
    const auto& a = computed[i];
    const auto& b = stored[i];
    const bool same = a.cell_index == b.cell_index && a.point_index == b.point_index &&
                      a.n == b.n && SameBits(a.mean, b.mean) && SameBits(a.std, b.std) &&
                      SameBits(a.ci95_low, b.ci95_low) && SameBits(a.ci95_high, b.ci95_high) &&
                      SameBits(a.p50, b.p50) && SameBits(a.p90, b.p90) && SameBits(a.p95, b.p95) &&
                      SameBits(a.p99, b.p99) && SameBits(a.max, b.max);
    if (!same && differ++ < 10)
      report.problems.push_back("statistics of " + Where(b) +
                                " differ from those its samples give");
  }
  if (differ > 10)
    report.problems.push_back(std::to_string(differ - 10) + " more statistics rows differ");
  if (!differ)
    report.notes.push_back("statistics recomputed from the samples: identical to the last bit (" +
                           std::to_string(computed.size()) + " rows)");
  return report;
}

}  // namespace bridgemc::study

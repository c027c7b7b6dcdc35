#include "study_queries.hpp"

#include <cmath>
#include <map>

#include "schema.hpp"

namespace bridgemc::storage {

std::vector<StatsRow> StudyQueries::LoadStatistics() {
  std::vector<StatsRow> rows;
  for (const CellStatsRow& c : CellStatistics()) rows.push_back(c.stats);
  return rows;
}

ProgressRow StudyQueries::Progress() {
  ProgressRow p;
  for (const auto& c : reader_.Cells()) {
    ++p.cells;
    p.needed += c.n_used >= 0 ? c.n_used : c.samples_budget;
    if (c.n_used >= 0) ++p.stopped_cells;
  }
  p.done = reader_.SamplesDone();
  p.failed = c_.db.QueryInt("SELECT COUNT(*) FROM samples WHERE status = 'failed'").value_or(0);
  // Rate over the commits of the last 30 s (of this run: the log restarts counting at a resume).
  Statement s = c_.db.Prepare(
      "SELECT at_unix, samples_done FROM commits WHERE at_unix >= (SELECT MAX(at_unix) FROM "
      "commits) - 30 ORDER BY at_unix");
  double t0 = 0, t1 = 0;
  long d0 = 0, d1 = 0;
  bool first = true;
  while (s.Step()) {
    if (first) t0 = s.Double(0), d0 = static_cast<long>(s.Int(1)), first = false;
    t1 = s.Double(0), d1 = static_cast<long>(s.Int(1));
  }
  if (t1 > t0 && d1 > d0) p.rate = (d1 - d0) / (t1 - t0);
  return p;
}

std::vector<CellStatsRow> StudyQueries::CellStatistics() {
  std::string statistics;
  for (const DafStatisticField& f : kDafStatisticFields) {
    statistics += ", s.";
    statistics += f.name;
  }
  Statement s = c_.db.Prepare(
      "SELECT c.cell_index, e.effect_index, c.road_class, c.load_path, c.traffic, e.label, "
      "c.speed_kmh, c.vehicle_mass_kg, e.kind, s.n" +
      statistics +
      " FROM cell_effect_stats s JOIN cells c ON c.id = s.cell_id JOIN effects e ON e.id = "
      "s.effect_id WHERE c.study_id = ? ORDER BY c.cell_index, e.effect_index");
  s.Bind(1, c_.study_id);
  std::vector<CellStatsRow> rows;
  auto value = [&](int col) { return s.IsNull(col) ? std::nan("") : s.Double(col); };
  while (s.Step()) {
    CellStatsRow r;
    r.cell_index = static_cast<int>(s.Int(0));
    r.effect_index = static_cast<int>(s.Int(1));
    r.road_class = s.Text(2);
    r.load_path = s.Text(3);
    r.traffic = s.Text(4);
    r.effect = s.Text(5);
    r.speed_kmh = s.Double(6);
    r.vehicle_mass_kg = s.Double(7);
    r.kind = reader_.KindOf(s.Text(8), r.effect);
    StatsRow& t = r.stats;
    t.cell_index = r.cell_index, t.effect_index = r.effect_index;
    t.n = static_cast<long>(s.Int(9));
    int column = 10;
    for (const DafStatisticField& f : kDafStatisticFields) t.*f.value = value(column++);
    rows.push_back(std::move(r));
  }
  return rows;
}

std::vector<EnvelopeRow> StudyQueries::Envelope(const std::vector<CellStatsRow>& cells) {
  // The view daf_envelope is the one envelope and its tie rule (schema.hpp, version 7; an older
  // file read is shown through the current views, invariant 9); here its rows in report order,
  // road classes in the order of their first cell, effects in effect order, each maximum's cell
  // found among `cells`.
  std::map<std::pair<int, int>, const CellStatsRow*> by_index;
  for (const CellStatsRow& c : cells) by_index[{c.cell_index, c.effect_index}] = &c;
  Statement s = c_.db.Prepare(
      "SELECT e.road_class, e.effect_index, e.max_mean, e.speed_at_max_mean, e.max_p95, "
      "e.speed_at_max_p95, e.max_daf, e.speed_at_max_daf, e.cell_at_max_mean, e.cell_at_max_p95, "
      "e.cell_at_max_daf FROM daf_envelope e WHERE e.study_id = ? ORDER BY (SELECT "
      "MIN(c.cell_index) "
      "FROM cells c WHERE c.study_id = e.study_id AND c.road_class = e.road_class), "
      "e.effect_index");
  s.Bind(1, c_.study_id);
  std::vector<EnvelopeRow> rows;
  while (s.Step()) {
    EnvelopeRow r;
    r.road_class = s.Text(0);
    const int effect = static_cast<int>(s.Int(1));
    auto at = [&](int column) {
      const auto c = by_index.find({static_cast<int>(s.Int(column)), effect});
      if (c == by_index.end())
        throw SqliteError(SQLITE_CORRUPT, "daf_envelope names cell " + s.Text(column) +
                                              " for effect " + std::to_string(effect) +
                                              ", which has no statistics");
      return c->second;
    };
    r.max_mean = s.Double(2), r.speed_at_max_mean = s.Double(3);
    r.max_p95 = s.Double(4), r.speed_at_max_p95 = s.Double(5);
    r.max_daf = s.Double(6), r.speed_at_max_daf = s.Double(7);
    r.at_max_mean = at(8), r.at_max_p95 = at(9), r.at_max_daf = at(10);
    r.effect = r.at_max_mean->effect, r.kind = r.at_max_mean->kind;
    rows.push_back(std::move(r));
  }
  return rows;
}

RoadSummaryRow StudyQueries::RoadSummary(const std::string& road_class) {
  RoadSummaryRow r;
  Statement info = c_.db.Prepare(
      "SELECT MIN(c.A_r_nominal), SUM(samples_ok), SUM(samples_failed), "
      "SUM(lift_off_share * samples_ok) / NULLIF(SUM(samples_ok), 0) FROM cell_summary cs "
      "JOIN cells c ON c.study_id = cs.study_id AND c.cell_index = cs.cell_index WHERE "
      "cs.road_class = ?");
  info.Bind(1, road_class);
  if (info.Step()) {
    r.A_r_nominal = info.Double(0);
    r.samples_ok = static_cast<long>(info.Int(1));
    r.samples_failed = static_cast<long>(info.Int(2));
    r.lift_off_share = info.Double(3);
  }
  Statement speeds = c_.db.Prepare(
      "SELECT speed_kmh, SUM(lift_off_share * samples_ok) / NULLIF(SUM(samples_ok), 0) FROM "
      "cell_summary WHERE road_class = ? GROUP BY speed_kmh ORDER BY speed_kmh");
  speeds.Bind(1, road_class);
  while (speeds.Step()) r.lift_off_by_speed.emplace_back(speeds.Double(0), speeds.Double(1));
  return r;
}
}  // namespace bridgemc::storage

// Small studies for the study tests: configurations, in-process runs, and daf_stats as numbers.
#pragma once

#include <functional>
#include <sstream>
#include <tuple>

#include "study_runner.hpp"
#include "test_util.hpp"

namespace studytest {

using nlohmann::json;

// A resolved study (base case inlined) on the paper case; a few fast cells.
inline json Study(int samples, std::vector<std::string> classes = {"C"},
                  std::vector<double> speeds = {100.0}) {
  json j;
  j["name"] = "test study";
  j["base"] = testutil::PaperJson();
  j["grid"] = {{"road_classes", classes}, {"speeds_kmh", speeds}, {"load_cases", {3}}};
  j["samples_per_cell"] = samples;
  j["master_seed"] = 99;
  j["writer"] = {{"batch_samples", 8}, {"batch_seconds", 0.05}};
  return j;
}

// arm: called once the study is marked running, just before its samples run (fault injection).
// inject: see RunOptions::inject; batch: samples in lockstep.
inline bridgemc::study::RunReport RunInProcess(
    const std::string& db, const json& study, int threads, const char* vfs = nullptr,
    bool create = true, const std::function<void()>& arm = {},
    const std::function<void(const bridgemc::study::Cell&, int, bridgemc::RunSummary*)>& inject =
        {},
    int batch = bridgemc::study::kDefaultBatch) {
  const auto config = bridgemc::study::ParseStudyConfig(study);
  std::unique_ptr<bridgemc::storage::StudyStore> store =
      create ? bridgemc::storage::StudyStore::Create(
                   db, bridgemc::study::DescribeNewStudy(config, study.dump()), vfs)
             : bridgemc::storage::StudyStore::Open(db, false, vfs);
  store->writer().MarkRunning(1, "test");
  if (arm) arm();
  std::ostringstream out;
  bridgemc::study::RunOptions opt;
  opt.threads = threads;
  opt.out = &out;
  opt.resume_command = "resume";
  opt.inject = inject;
  opt.batch = batch;
  return bridgemc::study::RunStudy(*store, config, opt);
}

// Every stored sample-effect of the cells `where` selects (SQL over cells c), keyed: cell_index,
// sample_index, effect_index, then daf, dyn_max, dyn_min, sta_max, sta_min; in key order.
inline std::vector<std::vector<double>> SampleEffects(const std::string& db,
                                                      const std::string& where = "1") {
  auto store = bridgemc::storage::StudyStore::Open(db, true);
  auto s = store->Query(
      "SELECT c.cell_index, s.sample_index, e.effect_index, se.daf, se.dyn_max, se.dyn_min, "
      "se.sta_max, se.sta_min FROM sample_effects se JOIN samples s ON s.id = se.sample_id "
      "JOIN cells c ON c.id = s.cell_id JOIN effects e ON e.id = se.effect_id WHERE " +
      where + " ORDER BY 1, 2, 3");
  std::vector<std::vector<double>> out;
  while (s.Step()) {
    std::vector<double> r;
    for (int c = 0; c < 8; ++c) r.push_back(s.Double(c));
    out.push_back(r);
  }
  return out;
}

// daf_stats in a canonical order, every column as a number (NaN for NULL).
using StatsRow = std::vector<double>;
inline std::vector<StatsRow> DafStats(const std::string& db) {
  auto store = bridgemc::storage::StudyStore::Open(db, true);
  auto s = store->Query(
      "SELECT speed_kmh, vehicle_mass_kg, n, mean, std, ci95_low, ci95_high, p50, p90, p95, p99, "
      "max, road_class, "
      "load_path, point FROM daf_stats ORDER BY road_class, speed_kmh, load_path, vehicle_mass_kg, "
      "point");
  std::vector<StatsRow> rows;
  while (s.Step()) {
    StatsRow r;
    for (int c = 0; c < 12; ++c) r.push_back(s.IsNull(c) ? std::nan("") : s.Double(c));
    r.push_back(static_cast<double>(
        std::hash<std::string>{}(s.Text(12) + "|" + s.Text(13) + "|" + s.Text(14))));
    rows.push_back(r);
  }
  return rows;
}

// Every stored result, (cell, sample, point, daf, w_dyn, w_sta) in that order, as numbers.
inline std::vector<StatsRow> SamplePoints(const std::string& db) {
  auto store = bridgemc::storage::StudyStore::Open(db, true);
  auto s = store->Query(
      "SELECT c.cell_index, s.sample_index, p.point_index, sp.daf, sp.w_dyn_max_abs, "
      "sp.w_sta_max_abs FROM sample_points sp JOIN samples s ON s.id = sp.sample_id JOIN cells c "
      "ON c.id = s.cell_id JOIN points p ON p.id = sp.point_id ORDER BY c.cell_index, "
      "s.sample_index, p.point_index");
  std::vector<StatsRow> rows;
  while (s.Step()) {
    StatsRow r;
    for (int c = 0; c < 6; ++c) r.push_back(s.Double(c));
    rows.push_back(r);
  }
  return rows;
}

// Bit-for-bit equality (NaN equal to NaN).
inline bool Identical(const std::vector<StatsRow>& a, const std::vector<StatsRow>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].size() != b[i].size()) return false;
    for (std::size_t j = 0; j < a[i].size(); ++j) {
      if (std::memcmp(&a[i][j], &b[i][j], sizeof(double)) != 0 &&
          !(std::isnan(a[i][j]) && std::isnan(b[i][j])))
        return false;
    }
  }
  return true;
}

// Runs `study` into one.sqlite on one thread and two.sqlite on two threads in `dir`; true when
// both complete with bit-identical statistics.
inline bool SameOnOneAndTwoThreads(const testutil::TempDir& dir, const json& study) {
  const bool done =
      RunInProcess(dir.File("one.sqlite"), study, 1).outcome ==
          bridgemc::study::Outcome::kComplete &&
      RunInProcess(dir.File("two.sqlite"), study, 2).outcome == bridgemc::study::Outcome::kComplete;
  return done && Identical(DafStats(dir.File("one.sqlite")), DafStats(dir.File("two.sqlite")));
}

// A connection of its own to a study's file, to edit it as a hand from outside would (the store
// hands out none; its next read sees the edit).
inline std::unique_ptr<bridgemc::storage::Database> Edit(const bridgemc::storage::StudyStore& s) {
  return std::make_unique<bridgemc::storage::Database>(
      s.path(), bridgemc::storage::Database::Mode::kReadWrite);
}

}  // namespace studytest

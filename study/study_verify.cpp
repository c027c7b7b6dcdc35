#include "study_verify.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "bridgemc/config_error.hpp"
#include "bridgemc/validation.hpp"
#include "cell_stopper.hpp"
#include "study_runner.hpp"

namespace bridgemc::study {

bool SameBits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0 || (std::isnan(a) && std::isnan(b));
}

namespace {

std::string Where(const storage::StatsRow& r) {
  return "cell " + std::to_string(r.cell_index) + " effect " + std::to_string(r.effect_index);
}

}  // namespace

StudyConfig StoredStudyConfig(storage::StudyStore& store) {
  const storage::StudyRow row = store.reader().Study();
  try {
    return ParseStoredStudyConfig(row.config_json, "config_json");
  } catch (const ConfigError& e) {
    throw storage::SqliteError(SQLITE_CORRUPT,
                               store.path() + ": its stored configuration is damaged: " + e.what());
  }
}

std::vector<std::string> CompareWithConfig(storage::StudyStore& store, const StudyConfig& config) {
  std::vector<std::string> problems;
  const storage::StudyRow study = store.reader().Study();
  if (study.name != config.name)
    problems.push_back("studies.name \"" + study.name + "\" is not its configuration's \"" +
                       config.name + "\"");
  if (study.master_seed != static_cast<std::int64_t>(config.master_seed))
    problems.push_back("studies.master_seed " + std::to_string(study.master_seed) +
                       " is not its configuration's " + std::to_string(config.master_seed));
  // The drawn parameters' names and units, in order.
  const auto names = StoredParameters(config.vehicle_parameters, config.TrafficVehicleCount());
  const auto parameters = store.reader().Parameters();
  bool same = names.size() == parameters.size();
  for (std::size_t i = 0; same && i < names.size(); ++i)
    same = names[i].name == parameters[i].name && names[i].unit == parameters[i].unit;
  if (!same && store.schema_version() >= 3)
    problems.push_back("the file's drawn parameters are not its configuration's (" +
                       std::to_string(parameters.size()) + " against " +
                       std::to_string(names.size()) + ")");
  const std::vector<Cell> cells = EnumerateCells(config);
  const std::vector<storage::CellRow> rows = store.reader().Cells();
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
        r.traffic != c.traffic_label || r.samples_budget != CellBudget(config, c))
      problems.push_back("cell " + std::to_string(i) + " is not the configuration's (" +
                         c.road_label + ", " + Num(c.speed_kmh) + " km/h, " + c.load_path + ", " +
                         Num(c.vehicle_mass_kg) + " kg, " +
                         (c.traffic_label.empty() ? "" : "traffic " + c.traffic_label + ", ") +
                         std::to_string(CellBudget(config, c)) + " samples)");
  }
  // The file's effects are the configuration's (a version-1 file: its deflections). A section
  // shear's "auto" side is decided when the study is planned; a side given is compared.
  std::vector<storage::EffectRow> expected;
  for (const EffectConfig& e : config.base.effects) {
    if (store.schema_version() == 1 && e.kind != EffectKind::kDeflection) continue;
    expected.push_back(DescribeEffect(e, static_cast<int>(expected.size())));
  }
  const auto effects = store.reader().Effects();
  if (effects.size() != expected.size()) {
    problems.push_back("the file has " + std::to_string(effects.size()) +
                       " effects, its configuration " + std::to_string(expected.size()));
    return problems;
  }
  for (std::size_t i = 0; i < effects.size(); ++i) {
    const storage::EffectRow &a = effects[i], &b = expected[i];
    const bool side_given = b.side && *b.side != ShearSide::kAuto;
    if (a.label != b.label || a.kind != b.kind || a.x != b.x || a.y != b.y || a.y0 != b.y0 ||
        a.y1 != b.y1 || a.support != b.support || (side_given && a.side != b.side) ||
        a.side.has_value() != b.side.has_value())
      problems.push_back("effect " + std::to_string(i) + " is not the configuration's " + b.label);
  }
  return problems;
}

std::vector<std::string> CompareStops(storage::StudyStore& store, const StudyConfig& config) {
  // schema.hpp, invariant 7: the rule replayed on each cell's stored samples, in index order
  // (as a resume replays it), stops where the file says, or nowhere.
  std::vector<std::string> problems;
  const std::vector<storage::CellRow> rows = store.reader().Cells();
  const int np = static_cast<int>(store.reader().Effects().size());
  std::vector<CellStopper> stoppers;
  for (const storage::CellRow& r : rows)
    stoppers.emplace_back(config.stopping, r.samples_budget, np);
  store.reader().ForEachCellSamples(
      [&](int cell, const std::vector<storage::StudyReader::StoredSample>& samples) {
        if (cell < 0 || cell >= static_cast<int>(stoppers.size())) return;
        for (const auto& s : samples) stoppers[cell].Add(s.index, s.ok, s.daf);
      });
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const CellStopper& replay = stoppers[i];
    const int n_used = rows[i].n_used;
    if ((n_used >= 0) == replay.stopped() && (n_used < 0 || n_used == replay.n_used())) continue;
    const std::string cell = "cell " + std::to_string(rows[i].cell_index);
    if (n_used >= 0)
      problems.push_back(
          cell + " is marked stopped at " + std::to_string(n_used) + " samples, where " +
          (!config.stopping.enabled() ? std::string("the study has no stopping rule")
           : replay.stopped() ? "the stopping rule stops it at " + std::to_string(replay.n_used())
                              : std::string("the stopping rule does not stop it")));
    else
      problems.push_back(cell + " is open, where the stopping rule stops it at " +
                         std::to_string(replay.n_used()) + " samples");
  }
  return problems;
}

VerifyReport VerifyStudy(storage::StudyStore& store) {
  VerifyReport report;
  report.problems = store.checks().CheckInvariants();
  // A configuration that cannot be read is the first thing to say (its digest differs too).
  StudyConfig config;
  try {
    config = StoredStudyConfig(store);
  } catch (const storage::SqliteError& e) {
    report.problems.insert(report.problems.begin(), e.what());
  }
  if (!report.problems.empty()) return report;
  report.notes.push_back("integrity check, foreign keys and every sample row: sound");
  for (auto& p : CompareWithConfig(store, config)) report.problems.push_back(std::move(p));
  if (!report.problems.empty()) return report;
  report.notes.push_back("the stored configuration describes the file's cells and effects");
  for (auto& p : CompareStops(store, config)) report.problems.push_back(std::move(p));
  if (!report.problems.empty()) return report;
  report.notes.push_back(config.stopping.enabled()
                             ? "every cell stopped where the stopping rule stops it on its samples"
                             : "no cell stopped (the study has no stopping rule)");
  const storage::StudyRow row = store.reader().Study();
  const auto computed = ComputeStatistics(store);
  const auto stored = store.queries().LoadStatistics();
  // An unfinished study's statistics are those of its last run's end: compared when they are
  // of the samples now in the file (every row's n), else from before its last commits (a run
  // that was killed) and recomputed when it next ends.
  if (row.state != storage::StudyState::kComplete) {
    bool current = computed.size() == stored.size();
    for (std::size_t i = 0; current && i < computed.size(); ++i)
      current = computed[i].cell_index == stored[i].cell_index &&
                computed[i].effect_index == stored[i].effect_index && computed[i].n == stored[i].n;
    if (!current) {
      // A cell's samples are only ever added until it stops (the stop removes those past its
      // n_used): a row from before the last commits of a cell that has not stopped summarises
      // no more samples than the cell holds now, of an effect and cell the samples have.
      std::vector<bool> stopped;
      for (const storage::CellRow& c : store.reader().Cells()) {
        if (c.cell_index >= static_cast<int>(stopped.size())) stopped.resize(c.cell_index + 1);
        if (c.cell_index >= 0) stopped[c.cell_index] = c.n_used >= 0;
      }
      for (const auto& b : stored) {
        if (b.cell_index >= 0 && b.cell_index < static_cast<int>(stopped.size()) &&
            stopped[b.cell_index])
          continue;
        auto a = std::find_if(computed.begin(), computed.end(), [&](const auto& c) {
          return c.cell_index == b.cell_index && c.effect_index == b.effect_index;
        });
        const long have = a == computed.end() ? 0 : a->n;
        if (b.n > have) {
          report.problems.push_back("cell_effect_stats of cell " + std::to_string(b.cell_index) +
                                    ", effect " + std::to_string(b.effect_index) + " summarises " +
                                    std::to_string(b.n) + " samples, where the file holds " +
                                    std::to_string(have) + " (samples are never removed)");
          return report;
        }
      }
      report.notes.push_back(std::string("statistics not compared: the study is ") +
                             storage::StateName(row.state) +
                             " and they are from before its last commits; they are recomputed "
                             "when it next ends");
      return report;
    }
  }
  if (computed.size() != stored.size()) {
    report.problems.push_back("cell_effect_stats has " + std::to_string(stored.size()) +
                              " rows, the samples give " + std::to_string(computed.size()));
    return report;
  }
  // A file of this version is compared to the last bit. One written by another version may have
  // been summarised by code compiled differently (0.1.0 let the compiler contract a * b + c into
  // fused multiply-adds; 0.2.0 does not): its statistics are compared to 1e-12 relative, far
  // below any edit that matters and far above rounding (a few units in the last place).
  const bool exact = row.program_version == BRIDGEMC_VERSION;
  auto same_value = [&](double x, double y) {
    if (SameBits(x, y)) return true;
    return !exact && std::abs(x - y) <= 1e-12 * std::max(std::abs(x), std::abs(y));
  };
  // A statistic added after schema 2 (the p95's bounds with 3, the Gumbel fit with 4): a file
  // summarised by an older version stores none (NULL) until its statistics are recomputed
  // (storage/daf_statistics_fields.hpp, invariant 3).
  auto same_statistic = [&](const storage::DafStatisticField& f, double x, double y) {
    return (!exact && f.since_version > 2 && std::isnan(y)) || same_value(x, y);
  };
  long differ = 0;
  for (std::size_t i = 0; i < computed.size(); ++i) {
    const auto& a = computed[i];
    const auto& b = stored[i];
    bool same = a.cell_index == b.cell_index && a.effect_index == b.effect_index && a.n == b.n;
    for (const storage::DafStatisticField& f : storage::kDafStatisticFields)
      same = same && same_statistic(f, a.*f.value, b.*f.value);
    if (!same && differ++ < 10)
      report.problems.push_back("statistics of " + Where(b) +
                                " differ from those its samples give");
  }
  if (differ > 10)
    report.problems.push_back(std::to_string(differ - 10) + " more statistics rows differ");
  if (!differ)
    report.notes.push_back("statistics recomputed from the samples: " +
                           std::string(exact ? "identical to the last bit"
                                             : "equal to 1e-12 (the file is of bridgemc " +
                                                   row.program_version +
                                                   ", which may round differently)") +
                           " (" + std::to_string(computed.size()) + " rows)");
  return report;
}

}  // namespace bridgemc::study

#include "study_runner.hpp"

#include <algorithm>
#include <chrono>
#include <map>
#include <set>
#include <sstream>

#include "case_runner.hpp"
#include "config_error.hpp"
#include "daf_statistics.hpp"
#include "interrupt.hpp"
#include "lifecycle.hpp"
#include "progress_display.hpp"
#include "result_writer.hpp"
#include "sample_worker.hpp"

namespace bridgemc::study {

storage::EffectRow DescribeEffect(const EffectConfig& e, int index) {
  storage::EffectRow row;
  const EffectKindInfo& info = Info(e.kind);
  row.effect_index = index;
  row.label = e.label;
  row.kind = e.kind;
  if (info.at_x) row.x = e.x;
  if (info.at_y) row.y = e.y;
  if (info.strip) row.y0 = e.y0, row.y1 = e.y1;
  if (info.at_support) row.support = e.support;
  if (e.kind == EffectKind::kSectionShear) row.side = e.side;
  return row;
}

storage::NewStudy DescribeNewStudy(const StudyConfig& config, const std::string& config_json) {
  const CaseRunner runner(config.base);
  return DescribeNewStudy(config, runner.config().effects, config_json);
}

storage::NewStudy DescribeNewStudy(const StudyConfig& config,
                                   const std::vector<EffectConfig>& effects,
                                   const std::string& config_json) {
  storage::NewStudy s;
  s.name = config.name;
  s.config_json = config_json;
  s.master_seed = static_cast<std::int64_t>(config.master_seed);
  s.program_version = BRIDGEMC_VERSION;
  for (const Cell& c : EnumerateCells(config)) {
    storage::CellRow row;
    row.cell_index = c.index;
    row.road_class = c.road_label;
    row.A_r_nominal = c.A_r_nominal;
    row.speed_kmh = c.speed_kmh;
    row.load_path = c.load_path;
    row.load_path_y = c.load_path_y;
    row.vehicle_mass_kg = c.vehicle_mass_kg;
    row.traffic = c.traffic_label;
    row.samples_budget = CellBudget(config, c);
    s.cells.push_back(row);
  }
  for (std::size_t i = 0; i < effects.size(); ++i)
    s.effects.push_back(DescribeEffect(effects[i], static_cast<int>(i)));
  const auto names = StoredParameters(config.vehicle_parameters, config.TrafficVehicleCount());
  for (std::size_t i = 0; i < names.size(); ++i)
    s.parameters.push_back({0, static_cast<int>(i), names[i].name, names[i].unit});
  return s;
}

std::vector<storage::StatsRow> ComputeStatistics(storage::StudyStore& store) {
  const std::size_t np = store.Effects().size();
  const auto cells = store.Cells();
  auto row = [&](int cell_index, std::size_t p, const std::vector<double>& values) {
    storage::StatsRow r;
    static_cast<storage::DafStatistics&>(r) = Summarise(values);
    r.cell_index = cell_index;
    r.effect_index = static_cast<int>(p);
    return r;
  };
  // Every cell's rows, in cell order, those of a cell without samples n = 0; then each cell's
  // from its samples, one cell's samples in memory at a time.
  std::vector<storage::StatsRow> rows;
  std::map<int, std::size_t> position;  // cell_index -> its place in `cells`
  for (std::size_t c = 0; c < cells.size(); ++c) {
    position[cells[c].cell_index] = c;
    for (std::size_t p = 0; p < np; ++p) rows.push_back(row(cells[c].cell_index, p, {}));
  }
  store.ForEachCellSamples(
      [&](int cell_index, const std::vector<storage::StudyStore::StoredSample>& samples) {
        const auto it = position.find(cell_index);
        if (it == position.end()) return;
        const storage::CellRow& cell = cells[it->second];
        std::vector<std::vector<double>> values(np);
        for (const auto& s : samples) {
          if (!s.ok || (cell.n_used >= 0 && s.index >= cell.n_used)) continue;
          for (std::size_t p = 0; p < np; ++p) values[p].push_back(s.daf[p]);
        }
        for (std::size_t p = 0; p < np; ++p)
          rows[it->second * np + p] = row(cell_index, p, values[p]);
      });
  return rows;
}

void UpdateStatistics(storage::StudyStore& store) {
  store.ReplaceStatistics(ComputeStatistics(store));
}

StudyPlan::StudyPlan(const StudyConfig& config)
    : runner_(config.base), cells_(EnumerateCells(config)) {
  warnings_ = runner_.warnings();
  bool rough = false;
  for (const RoadEntry& r : config.roads) rough = rough || r.A_r > 0;
  std::set<std::string> seen(warnings_.begin(), warnings_.end());
  for (std::size_t i = 0; i < config.speeds_kmh.size(); ++i) {
    for (auto& w : runner_.CheckSpeed(config.speeds_kmh[i], rough,
                                      "grid.speeds_kmh[" + std::to_string(i) + "]")) {
      if (seen.insert(w).second) warnings_.push_back(std::move(w));
    }
  }
  for (std::size_t i = 0; i < config.vehicle_masses_kg.size(); ++i) {
    const std::string field = "grid.vehicle_masses_kg[" + std::to_string(i) + "]";
    for (auto& w :
         runner_.CheckVehicle(config.base.vehicle.WithMass(config.vehicle_masses_kg[i]), field)) {
      if (seen.insert(w).second) warnings_.push_back(std::move(w));
    }
  }
  // A traffic axis: a runner per traffic, on the same deck modes.
  for (int t = 0; t < static_cast<int>(config.traffics.size()); ++t)
    traffic_runners_.push_back(std::make_unique<CaseRunner>(config.CaseFor(t), runner_.modes()));
  // A traffic placed by time gaps or own speeds is placed for each speed: one crossing per cell's
  // speed then, else one for every speed. Whether it is, once per traffic.
  std::vector<char> per_speed;
  for (int t = 0; t < std::max<int>(1, static_cast<int>(traffic_runners_.size())); ++t)
    per_speed.push_back(RunnerFor(t).TrafficDependsOnSpeed());
  crossing_of_.resize(cells_.size());
  for (const Cell& c : cells_) {
    const auto key =
        std::make_tuple(c.mass, c.path, per_speed[c.traffic] ? c.speed : -1, c.traffic);
    if (!crossings_.count(key)) {
      try {
        crossings_[key] =
            RunnerFor(c.traffic).MakeCrossingFor(c.vehicle_mass_kg, c.load_path_y, c.speed_kmh);
        if (config.vehicle_parameters.draws_vehicle()) crossings_[key]->TabulateStatics();
      } catch (const ConfigError& e) {
        throw ConfigError(
            "grid: load path \"" + c.load_path + "\" with vehicle mass " +
            std::to_string(c.vehicle_mass_kg) + " kg" +
            (c.traffic_label.empty() ? "" : " and traffic \"" + c.traffic_label + "\"") + ": " +
            e.what());
      }
    }
    crossing_of_[c.index] = crossings_.at(key).get();
    auto& v = vehicles_[{c.mass, c.traffic}];
    if (v.empty()) v = RunnerFor(c.traffic).VehiclesFor(c.vehicle_mass_kg);
    vehicles_of_cell_.push_back(&v);
  }
  CheckVehicleParameters(config, seen);
}

void StudyPlan::CheckVehicleParameters(const StudyConfig& config, std::set<std::string>& seen) {
  const VehicleParameters& vp = config.vehicle_parameters;
  if (vp.speed_kmh) {
    bool per_speed = false;
    for (int t = 0; t < std::max<int>(1, static_cast<int>(traffic_runners_.size())); ++t)
      per_speed = per_speed || RunnerFor(t).TrafficDependsOnSpeed();
    if (per_speed)
      throw ConfigError("vehicle_parameters.speed_kmh",
                        "this traffic is placed by time gaps or own speeds, so per speed: give "
                        "grid.speeds_kmh instead");
    for (const char* end : {"min", "max"}) {
      const double v = std::string(end) == "min" ? vp.speed_kmh->min : vp.speed_kmh->max;
      for (auto& w :
           runner_.CheckSpeed(v, true, std::string("vehicle_parameters.speed_kmh.") + end))
        if (seen.insert(w).second) warnings_.push_back(std::move(w));
    }
  }
  if (!vp.draws_vehicle()) return;
  // The corners of the drawn factors (light and stiff: the highest frequencies; heavy and soft)
  // give valid vehicles whose modes the time step resolves, or the study is refused.
  for (const auto& [key, vehicles] : vehicles_) {
    for (const VehicleConfig& base : vehicles) {
      for (bool stiff : {true, false}) {
        const VehicleConfig v = ApplyFactors(base, CornerFactors(vp, stiff));
        const std::string field = std::string("vehicle_parameters (") + base.name + ", " +
                                  (stiff ? "light and stiff" : "heavy and soft") + " corner)";
        std::string why;
        if (!v.IsValid(&why)) throw ConfigError(field, "gives an invalid vehicle: " + why);
        for (auto& w : runner_.CheckVehicle(v, field))
          if (seen.insert(w).second) warnings_.push_back(std::move(w));
      }
    }
  }
}

RunReport RunStudy(storage::StudyStore& store, const StudyConfig& config,
                   const RunOptions& options) {
  const StudyPlan plan(config);
  return RunStudy(store, config, plan, options);
}

RunReport RunStudy(storage::StudyStore& store, const StudyConfig& config, const StudyPlan& plan,
                   const RunOptions& options) {
  SignalGuard signals;
  RunParts parts(store, config, plan, options);
  const auto start = std::chrono::steady_clock::now();
#pragma omp parallel num_threads(options.threads)
  Compute(config, plan, options, parts, [] { return PendingSignal() != 0; });
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  parts.writer.Finish();
  parts.progress.Finish(parts.writer.submitted());
  return ConcludeRun(
      store, parts.writer, parts.remaining.done_before, wall, "", options.resume_command,
      "on " + std::to_string(options.threads) + " thread" + (options.threads > 1 ? "s" : ""));
}

RunReport ConcludeRun(storage::StudyStore& store, const ResultWriter& writer, long done_before,
                      double wall, const std::string& fault, const std::string& resume_command,
                      const std::string& where) {
  RunReport report;
  report.wall_s = wall;
  std::ostringstream msg;
  const std::string resume = "resume with: " + resume_command;
  if (writer.failed()) {
    report.outcome = Outcome::kFileError;
    report.storage_condition = writer.disk_full_or_read_only();
    msg << "the study file cannot be written: " << writer.error()
        << "\nno committed sample is lost; when the file is writable again, " << resume;
    try {
      store.MarkState(StudyState::kInterrupted, writer.error());
    } catch (const storage::SqliteError&) {
      // The file is not writable: its state stays "running" with no lock holder, which status
      // and resume read as interrupted (lifecycle.hpp).
    }
    report.message = msg.str();
    return report;
  }
  // What this run added to the file, counted in the file: samples a stopped cell dropped are
  // not in it, so this agrees with `study status`. The statistics and the final state are
  // writes too: a storage error there is reported like one during the run (every sample is
  // committed; the next resume recomputes the statistics and completes the study). An ended run
  // is marked before its statistics are computed: under mpirun a process has one second between
  // SIGTERM and SIGKILL (Open MPI's odls_base_sigkill_timeout), and the state must be in the file
  // by then; the statistics of an unfinished study are recomputed by the resume that ends it.
  try {
    report.samples_run = store.SamplesDone() - done_before;
    report.sims_per_s = wall > 0 ? writer.submitted() / wall : 0;
    if (!fault.empty()) {
      report.outcome = Outcome::kWorkerFault;
      store.MarkState(StudyState::kInterrupted, fault);
      UpdateStatistics(store);
      msg << "the run failed: " << fault << "\nno committed sample is lost; " << resume;
    } else if (const int sig = PendingSignal(); sig != 0) {
      report.outcome = Outcome::kInterrupted;
      store.MarkState(StudyState::kInterrupted, SignalReason(sig));
      UpdateStatistics(store);
      msg << "interrupted: " << store.SamplesDone() << " samples are in the file; " << resume;
    } else {
      report.outcome = Outcome::kComplete;
      UpdateStatistics(store);
      store.MarkState(StudyState::kComplete);
      msg << "study complete: " << report.samples_run << " samples stored in " << wall << " s ("
          << report.sims_per_s << " sims/s " << where << ")";
    }
  } catch (const storage::SqliteError& e) {
    report.outcome = Outcome::kFileError;
    report.storage_condition = e.disk_full() || e.read_only() || e.io_error();
    msg.str("");
    msg << "the study file cannot be written: " << e.what()
        << "\nno committed sample is lost; when the file is writable again, " << resume;
  }
  report.message = msg.str();
  return report;
}

}  // namespace bridgemc::study

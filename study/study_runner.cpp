#include "study_runner.hpp"

#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <map>
#include <set>
#include <sstream>

#include "case_runner.hpp"
#include "config_error.hpp"
#include "daf_statistics.hpp"
#include "lifecycle.hpp"
#include "progress_display.hpp"
#include "result_writer.hpp"

namespace bridgemc::study {

namespace {

std::atomic<int> g_signal{0};

extern "C" void OnSignal(int sig) {
  if (g_signal.exchange(sig) != 0) _exit(128 + sig);  // a second signal: leave now
}

// SIGINT and SIGTERM ask the run to stop taking new samples; restored on destruction.
class SignalGuard {
 public:
  SignalGuard() {
    g_signal = 0;
    struct sigaction sa {};
    sa.sa_handler = OnSignal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
  }
  ~SignalGuard() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }

 private:
  struct sigaction old_int_ {
  }, old_term_{};
};

struct Task {
  int cell, sample;
};

// One sample's drawn vehicles and speed, ready to run: its variant (when vehicles are drawn),
// its speed, the values the file stores, and why it cannot run (a failed draw or vehicle).
struct PreparedSample {
  VehicleVariant variant;
  bool has_variant = false;
  double speed_kmh = 0;
  std::vector<double> parameters;
  std::string error;  // empty: it runs
};

PreparedSample PrepareSample(const StudyConfig& config, const StudyPlan& plan, const Cell& cell,
                             const SampleRandom& random) {
  PreparedSample p;
  p.speed_kmh = cell.speed_kmh;
  const VehicleParameters& vp = config.vehicle_parameters;
  if (!vp.enabled()) return p;
  const std::vector<VehicleConfig>& vehicles = plan.vehicles(cell.index);
  const SampleDraw draw = DrawSample(vp, static_cast<int>(vehicles.size()), random);
  if (vp.speed_kmh) p.speed_kmh = draw.speed_kmh;
  std::vector<double> gross;
  std::vector<VehicleModel> models;
  try {
    for (std::size_t i = 0; i < vehicles.size(); ++i) {
      const VehicleConfig v = ApplyFactors(vehicles[i], draw.factors[i]);
      gross.push_back(v.GrossMass());
      if (vp.draws_vehicle() && draw.ok) models.push_back(BuildVehicle(v));
    }
    if (vp.draws_vehicle() && draw.ok) {
      p.variant = plan.crossing(cell.index).MakeVariant(models);
      p.has_variant = true;
    }
  } catch (const ConfigError& e) {
    p.error = std::string("drawn vehicle: ") + e.what();
  }
  if (!draw.ok) p.error = "vehicle_parameters: " + draw.error;
  p.parameters = StoredValues(vp, draw, gross);
  return p;
}

// Runs the prepared samples of one batch: in lockstep when they share the speed (each lane with
// its own vehicles if they are drawn), one by one when each has its own speed. A sample that
// could not be prepared fails with its reason and runs nowhere.
void RunSamples(const CaseRunner& runner, const Crossing& crossing, const VehicleParameters& vp,
                const Cell& cell, const RoadSample* roads, const PreparedSample* prepared,
                int count, RunWorkspace* ws, RunSummary* out) {
  std::vector<int> lanes;
  for (int l = 0; l < count; ++l) {
    if (prepared[l].error.empty()) {
      lanes.push_back(l);
    } else {
      out[l] = RunSummary{};
      out[l].ok = false;
      out[l].error = prepared[l].error;
    }
  }
  if (lanes.empty()) return;
  auto variant = [&](int l) { return prepared[l].has_variant ? &prepared[l].variant : nullptr; };
  if (vp.speed_kmh) {
    for (int l : lanes) {
      const VehicleVariant* v = variant(l);
      runner.RunBatch(crossing, prepared[l].speed_kmh, &roads[l], 1, ws, &out[l], v ? &v : nullptr);
    }
    return;
  }
  if (static_cast<int>(lanes.size()) == count && !vp.draws_vehicle()) {
    runner.RunBatch(crossing, cell.speed_kmh, roads, count, ws, out);
    return;
  }
  std::vector<RoadSample> r;
  std::vector<const VehicleVariant*> v;
  for (int l : lanes) r.push_back(roads[l]), v.push_back(variant(l));
  std::vector<RunSummary> runs(lanes.size());
  runner.RunBatch(crossing, cell.speed_kmh, r.data(), static_cast<int>(lanes.size()), ws,
                  runs.data(), vp.draws_vehicle() ? v.data() : nullptr);
  for (std::size_t i = 0; i < lanes.size(); ++i) out[lanes[i]] = std::move(runs[i]);
}

RunReport Finished(RunReport report, const std::string& message) {
  report.message = message;
  return report;
}

storage::SampleRecord ToRecord(const Cell& cell, int sample, double ar, const RunSummary& s,
                               std::vector<double> parameters) {
  storage::SampleRecord r;
  r.parameters = std::move(parameters);
  r.cell_index = cell.index;
  r.sample_index = sample;
  r.A_r = ar;
  r.ok = s.ok;
  r.error = s.error;
  r.lift_off_steps = s.lift_off_steps;
  r.max_contact_N = s.max_contact_N;
  r.w_max_abs_deck = s.w_max_abs_deck;
  r.steps = s.steps;
  r.wall_s = s.wall_s;
  if (s.ok) {
    for (const EffectResult& e : s.effects) {
      r.daf.push_back(e.daf);
      r.dyn_max.push_back(e.dyn_max);
      r.dyn_min.push_back(e.dyn_min);
      r.sta_max.push_back(e.sta_max);
      r.sta_min.push_back(e.sta_min);
    }
  }
  return r;
}

}  // namespace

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
    const DafSummary d = Summarise(values);
    return storage::StatsRow{cell_index,
                             static_cast<int>(p),
                             d.n,
                             d.mean,
                             d.std,
                             d.ci95_low,
                             d.ci95_high,
                             d.p50,
                             d.p90,
                             d.p95,
                             d.p99,
                             d.max,
                             d.p95_ci_low,
                             d.p95_ci_high,
                             d.p95_upper95,
                             d.gumbel_loc,
                             d.gumbel_scale,
                             d.gumbel_ad,
                             d.gumbel_p999};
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

ReplayedSample ReplaySample(const StudyConfig& config, const StudyPlan& plan, const Cell& cell,
                            int sample, StepObserver* observer) {
  const CaseRunner& runner = plan.runner();
  const auto index = static_cast<std::uint32_t>(sample);
  const SampleRandom random = RandomFor(config, cell, index);
  const RoadSample road = runner.DrawRoad(SampleAr(config, cell, index), random,
                                          plan.crossing(cell.index).road_tracks() / 2);
  PreparedSample prepared = PrepareSample(config, plan, cell, random);
  ReplayedSample r;
  r.speed_kmh = prepared.speed_kmh;
  if (prepared.error.empty()) {
    RunWorkspace ws;
    r.run = runner.Run(plan.crossing(cell.index), prepared.speed_kmh, road, &ws, observer,
                       prepared.has_variant ? &prepared.variant : nullptr);
  } else {
    r.run.ok = false;
    r.run.error = prepared.error;
  }
  r.record = ToRecord(cell, sample, road.A_r, r.run, prepared.parameters);
  return r;
}

RunReport RunStudy(storage::StudyStore& store, const StudyConfig& config,
                   const RunOptions& options) {
  const StudyPlan plan(config);
  return RunStudy(store, config, plan, options);
}

RunReport RunStudy(storage::StudyStore& store, const StudyConfig& config, const StudyPlan& plan,
                   const RunOptions& options) {
  std::ostream& out = *options.out;
  const std::vector<Cell>& cells = plan.cells();
  const int np = static_cast<int>(plan.runner().config().effects.size());
  const int ncells = static_cast<int>(cells.size());

  // What the file holds decides what is left: replay it through the stopping rule. Per cell,
  // the stored sample indices (ascending) and the first index no longer needed.
  // The file is read one cell at a time (ForEachCellSamples); what stays is each cell's stopper
  // and its stored indices (4 bytes a sample).
  const long done_before = store.SamplesDone();
  std::vector<CellStopper> stoppers;
  std::vector<std::vector<int>> have(cells.size());
  for (const Cell& c : cells) stoppers.emplace_back(config.stopping, CellBudget(config, c), np);
  store.ForEachCellSamples(
      [&](int cell_index, const std::vector<storage::StudyStore::StoredSample>& samples) {
        if (cell_index < 0 || cell_index >= ncells) return;  // CheckStructure refuses such files
        for (const auto& s : samples) {
          have[cell_index].push_back(s.index);
          stoppers[cell_index].Add(s.index, s.ok, s.daf);
        }
      });
  long needed = 0;
  for (const Cell& c : cells) {
    const CellStopper& stopper = stoppers[c.index];
    const int limit = stopper.stopped() ? stopper.n_used() : CellBudget(config, c);
    needed += limit - static_cast<long>(
                          std::lower_bound(have[c.index].begin(), have[c.index].end(), limit) -
                          have[c.index].begin());
  }
  const CaseRunner& runner = plan.runner();

  ProgressDisplay progress(out, needed, options.tty);
  ResultWriter writer(store, config.writer, std::move(stoppers),
                      [&](long done) { progress.Update(done); });
  SignalGuard signals;
  writer.Start();
  const auto start = std::chrono::steady_clock::now();
  // Tasks are batches of one cell: samples b B .. (b + 1) B - 1 of cell c, in the order
  // (b, c), so that every cell's statistics grow together; enumerated on the fly, never held as
  // a list. A batch's lanes are the samples of its range still needed (a resumed cell's batch may
  // be short); a sample's numbers do not depend on its batch (crossing.hpp).
  const int batch = std::clamp(options.batch, 1, kMaxBatch);
  const long per_cell = (config.samples_per_cell + batch - 1) / batch;
  const long ntasks = per_cell * ncells;

#pragma omp parallel num_threads(options.threads)
  {
    RunWorkspace ws;
    std::vector<RoadSample> roads(batch);
    std::vector<RunSummary> runs(batch);
    std::vector<PreparedSample> prepared(batch);
    std::vector<int> samples;
    samples.reserve(batch);
#pragma omp for schedule(dynamic, 1)
    for (long t = 0; t < ntasks; ++t) {
      if (g_signal.load(std::memory_order_relaxed) != 0 || writer.failed()) continue;
      const int c = static_cast<int>(t % ncells);
      const Cell& cell = cells[c];
      const int first = static_cast<int>(t / ncells) * batch;
      const int last = std::min(first + batch, CellBudget(config, cell));
      samples.clear();
      for (int i = first; i < last; ++i) {
        if (!std::binary_search(have[c].begin(), have[c].end(), i) && writer.Needed(c, i))
          samples.push_back(i);
      }
      if (samples.empty()) continue;
      const int lanes = static_cast<int>(samples.size());
      std::vector<storage::SampleRecord> records(lanes);
      try {
        for (int l = 0; l < lanes; ++l) {
          const auto sample = static_cast<std::uint32_t>(samples[l]);
          const double ar = SampleAr(config, cell, sample);
          const SampleRandom random = RandomFor(config, cell, sample);
          roads[l] = runner.DrawRoad(ar, random, plan.crossing(cell.index).road_tracks() / 2);
          prepared[l] = PrepareSample(config, plan, cell, random);
        }
        RunSamples(runner, plan.crossing(cell.index), config.vehicle_parameters, cell, roads.data(),
                   prepared.data(), lanes, &ws, runs.data());
        for (int l = 0; l < lanes; ++l) {
          if (options.inject) options.inject(cell, samples[l], &runs[l]);
          records[l] =
              ToRecord(cell, samples[l], roads[l].A_r, runs[l], std::move(prepared[l].parameters));
        }
      } catch (const std::exception& e) {
        for (int l = 0; l < lanes; ++l) {
          records[l] = storage::SampleRecord{};
          records[l].cell_index = cell.index;
          records[l].sample_index = samples[l];
          records[l].ok = false;
          records[l].error = std::string("exception: ") + e.what();
          records[l].parameters = prepared[l].parameters;
        }
      }
      for (auto& r : records) writer.Submit(std::move(r));
    }
  }
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  writer.Finish();
  progress.Finish(writer.submitted());

  RunReport report;
  report.wall_s = wall;
  std::ostringstream msg;
  if (writer.failed()) {
    report.outcome = RunReport::kStorageError;
    report.storage_condition = writer.disk_full_or_read_only();
    msg << "the study file cannot be written: " << writer.error()
        << "\nno committed sample is lost; when the file is "
        << "writable again, resume with: " << options.resume_command;
    try {
      store.MarkState(StudyState::kInterrupted, writer.error());
    } catch (const storage::SqliteError&) {
      // The file is not writable: its state stays "running" with no lock holder, which status
      // and resume read as interrupted (lifecycle.hpp).
    }
    return Finished(report, msg.str());
  }
  // What this run added to the file, counted in the file: samples a stopped cell dropped are
  // not in it, so this agrees with `study status`. The statistics and the final state are
  // writes too: a storage error there is reported like one during the run (every sample is
  // committed; the next resume recomputes the statistics and completes the study).
  try {
    report.samples_run = store.SamplesDone() - done_before;
    report.sims_per_s = wall > 0 ? writer.submitted() / wall : 0;
    if (g_signal != 0) {
      report.outcome = RunReport::kInterrupted;
      UpdateStatistics(store);
      store.MarkState(StudyState::kInterrupted,
                      "stopped by signal " + std::to_string(g_signal.load()));
      msg << "interrupted: " << store.SamplesDone()
          << " samples are in the file; resume with: " << options.resume_command;
    } else {
      report.outcome = RunReport::kComplete;
      UpdateStatistics(store);
      store.MarkState(StudyState::kComplete);
      msg << "study complete: " << report.samples_run << " samples stored in " << wall << " s ("
          << report.sims_per_s << " sims/s on " << options.threads << " thread"
          << (options.threads > 1 ? "s" : "") << ")";
    }
  } catch (const storage::SqliteError& e) {
    report.outcome = RunReport::kStorageError;
    report.storage_condition = e.disk_full() || e.read_only() || e.io_error();
    msg.str("");
    msg << "the study file cannot be written: " << e.what()
        << "\nno committed sample is lost; when the file is writable again, resume with: "
        << options.resume_command;
  }
  return Finished(report, msg.str());
}

}  // namespace bridgemc::study

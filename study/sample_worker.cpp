#include "sample_worker.hpp"

#include <algorithm>
#include <span>

#include "bridgemc/config_error.hpp"

namespace bridgemc::study {

// One sample's drawn vehicles and speed, ready to run: its variant (when vehicles are drawn),
// its speed, the values the file stores, and why it cannot run (a failed draw or vehicle).
struct PreparedSample {
  std::vector<VehicleModel> models;  // the drawn vehicles, until their variant is made
  VehicleVariant variant;
  bool has_variant = false;
  double speed_kmh = 0;
  std::vector<double> parameters;
  std::string error;  // empty: it runs
};

namespace {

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
    if (vp.draws_vehicle() && draw.ok) p.models = std::move(models);
  } catch (const ConfigError& e) {
    p.error = std::string("drawn vehicle: ") + e.what();
  }
  if (!draw.ok) p.error = "vehicle_parameters: " + draw.error;
  p.parameters = StoredValues(vp, draw, gross);
  return p;
}

// The drawn vehicles of prepared samples as variants of `crossing`, all at once (their static
// references in one pass: Crossing::MakeVariants, each the bits of its own).
void MakeVariants(const Crossing& crossing, std::span<PreparedSample> prepared) {
  std::vector<PreparedSample*> drawn;
  std::vector<const std::vector<VehicleModel>*> sets;
  for (PreparedSample& p : prepared) {
    if (!p.error.empty() || p.models.empty()) continue;
    drawn.push_back(&p);
    sets.push_back(&p.models);
  }
  std::vector<VehicleVariant> variants(drawn.size());
  std::vector<std::string> errors(drawn.size());
  crossing.MakeVariants(sets, variants, errors);
  for (std::size_t i = 0; i < drawn.size(); ++i) {
    PreparedSample& p = *drawn[i];
    p.models.clear();
    if (!errors[i].empty()) {
      p.error = "drawn vehicle: " + errors[i];
      continue;
    }
    p.variant = std::move(variants[i]);
    p.has_variant = true;
  }
}

// Runs the prepared samples of one batch: in lockstep when they share the speed (each lane with
// its own vehicles if they are drawn), one by one when each has its own speed. A sample that
// could not be prepared fails with its reason and runs nowhere.
void RunSamples(const CaseRunner& runner, const Crossing& crossing, const VehicleParameters& vp,
                const Cell& cell, std::span<const RoadSample> roads,
                std::span<const PreparedSample> prepared, RunWorkspace* ws,
                std::span<RunSummary> out) {
  const int count = static_cast<int>(roads.size());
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
      runner.RunBatch(crossing, prepared[l].speed_kmh, roads.subspan(l, 1), ws, out.subspan(l, 1),
                      v ? std::span<const VehicleVariant* const>(&v, 1)
                        : std::span<const VehicleVariant* const>());
    }
    return;
  }
  if (static_cast<int>(lanes.size()) == count && !vp.draws_vehicle()) {
    runner.RunBatch(crossing, cell.speed_kmh, roads, ws, out);
    return;
  }
  std::vector<RoadSample> r;
  std::vector<const VehicleVariant*> v;
  for (int l : lanes) r.push_back(roads[l]), v.push_back(variant(l));
  std::vector<RunSummary> runs(lanes.size());
  runner.RunBatch(crossing, cell.speed_kmh, r, ws, runs,
                  vp.draws_vehicle() ? std::span<const VehicleVariant* const>(v)
                                     : std::span<const VehicleVariant* const>());
  for (std::size_t i = 0; i < lanes.size(); ++i) out[lanes[i]] = std::move(runs[i]);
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

ReplayedSample ReplaySample(const StudyConfig& config, const StudyPlan& plan, const Cell& cell,
                            int sample, StepObserver* observer) {
  const CaseRunner& runner = plan.runner();
  const auto index = static_cast<std::uint32_t>(sample);
  const SampleRandom random = RandomFor(config, cell, index);
  const RoadSample road = runner.DrawRoad(SampleAr(config, cell, index), random,
                                          plan.crossing(cell.index).road_tracks() / 2);
  PreparedSample prepared = PrepareSample(config, plan, cell, random);
  MakeVariants(plan.crossing(cell.index), {&prepared, 1});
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

SampleWorker::SampleWorker(const StudyConfig& config, const StudyPlan& plan, int batch,
                           Inject inject)
    : config_(config),
      plan_(plan),
      inject_(std::move(inject)),
      roads_(batch),
      runs_(batch),
      prepared_(batch) {}

SampleWorker::~SampleWorker() = default;

void SampleWorker::Run(const WorkItem& item, std::vector<storage::SampleRecord>* out) {
  const Cell& cell = plan_.cells()[item.cell];
  const CaseRunner& runner = plan_.runner();
  const Crossing& crossing = plan_.crossing(cell.index);
  const int lanes = static_cast<int>(item.samples.size());
  const std::size_t first = out->size();
  out->resize(first + lanes);
  storage::SampleRecord* records = out->data() + first;
  try {
    // Stages: each lane's road and drawn vehicles from its counter, their variants, the batch
    // in lockstep, the records.
    for (int l = 0; l < lanes; ++l) {
      const auto sample = static_cast<std::uint32_t>(item.samples[l]);
      const SampleRandom random = RandomFor(config_, cell, sample);
      roads_[l] =
          runner.DrawRoad(SampleAr(config_, cell, sample), random, crossing.road_tracks() / 2);
      prepared_[l] = PrepareSample(config_, plan_, cell, random);
    }
    MakeVariants(crossing, std::span<PreparedSample>(prepared_).first(lanes));
    RunSamples(runner, crossing, config_.vehicle_parameters, cell,
               std::span<const RoadSample>(roads_).first(lanes),
               std::span<const PreparedSample>(prepared_).first(lanes), &ws_,
               std::span<RunSummary>(runs_).first(lanes));
    for (int l = 0; l < lanes; ++l) {
      if (inject_) inject_(cell, item.samples[l], &runs_[l]);
      records[l] = ToRecord(cell, item.samples[l], roads_[l].A_r, runs_[l],
                            std::move(prepared_[l].parameters));
    }
  } catch (const std::exception& e) {
    for (int l = 0; l < lanes; ++l) {
      records[l] = storage::SampleRecord{};
      records[l].cell_index = cell.index;
      records[l].sample_index = item.samples[l];
      records[l].ok = false;
      records[l].error = std::string("exception: ") + e.what();
      records[l].parameters = prepared_[l].parameters;
    }
  }
}

Remaining ReadRemaining(storage::StudyStore& store, const StudyConfig& config,
                        const StudyPlan& plan) {
  const std::vector<Cell>& cells = plan.cells();
  const int np = static_cast<int>(plan.runner().config().effects.size());
  const int ncells = static_cast<int>(cells.size());
  Remaining r;
  r.done_before = store.reader().SamplesDone();
  r.have.resize(cells.size());
  for (const Cell& c : cells) r.stoppers.emplace_back(config.stopping, CellBudget(config, c), np);
  store.reader().ForEachCellSamples(
      [&](int cell_index, const std::vector<storage::StudyReader::StoredSample>& samples) {
        if (cell_index < 0 || cell_index >= ncells) return;  // CheckStructure refuses such files
        for (const auto& s : samples) {
          r.have[cell_index].push_back(s.index);
          r.stoppers[cell_index].Add(s.index, s.ok, s.daf);
        }
      });
  for (const Cell& c : cells) {
    const CellStopper& stopper = r.stoppers[c.index];
    const std::vector<int>& have = r.have[c.index];
    const int limit = stopper.stopped() ? stopper.n_used() : CellBudget(config, c);
    r.needed +=
        limit - static_cast<long>(std::lower_bound(have.begin(), have.end(), limit) - have.begin());
  }
  return r;
}

WorkQueue::WorkQueue(const StudyConfig& config, const std::vector<Cell>& cells,
                     const std::vector<std::vector<int>>& have, int batch)
    : cells_(cells), have_(have), batch_(std::clamp(batch, 1, kMaxBatch)) {
  for (const Cell& c : cells) budget_.push_back(CellBudget(config, c));
  const long per_cell = (config.samples_per_cell + batch_ - 1) / batch_;
  ntasks_ = per_cell * static_cast<long>(cells.size());
}

bool WorkQueue::Next(const Needed& needed, WorkItem* item) {
  const long ncells = static_cast<long>(cells_.size());
  for (long t = next_.fetch_add(1); t < ntasks_; t = next_.fetch_add(1)) {
    const int c = static_cast<int>(t % ncells);
    const int first = static_cast<int>(t / ncells) * batch_;
    const int last = std::min(first + batch_, budget_[c]);
    item->cell = c;
    item->samples.clear();
    const std::vector<int>& have = have_[c];
    for (int i = first; i < last; ++i) {
      if (!std::binary_search(have.begin(), have.end(), i) && needed(c, i))
        item->samples.push_back(i);
    }
    if (!item->samples.empty()) return true;
  }
  return false;
}

RunParts::RunParts(storage::StudyStore& store, const StudyConfig& config, const StudyPlan& plan,
                   const RunOptions& options)
    : remaining(ReadRemaining(store, config, plan)),
      progress(*options.out, remaining.needed, options.tty),
      writer(store, config.writer, std::move(remaining.stoppers),
             [this](long done, long spared) { progress.Update(done, spared); }),
      work(config, plan.cells(), remaining.have, options.batch),
      needed([this](int c, int i) { return writer.Needed(c, i); }) {
  writer.Start();
}

void Compute(const StudyConfig& config, const StudyPlan& plan, const RunOptions& options,
             RunParts& parts, const std::function<bool()>& stop) {
  SampleWorker worker(config, plan, std::clamp(options.batch, 1, kMaxBatch), options.inject);
  WorkItem item;
  std::vector<storage::SampleRecord> records;
  while (!stop() && !parts.writer.failed() && parts.work.Next(parts.needed, &item)) {
    records.clear();
    worker.Run(item, &records);
    for (auto& r : records) parts.writer.Submit(std::move(r));
  }
}

}  // namespace bridgemc::study

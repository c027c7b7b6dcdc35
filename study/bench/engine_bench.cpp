#include "bench/engine_bench.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <stdexcept>

#include "bridgemc/case_runner.hpp"
#include "bridgemc/config_error.hpp"

namespace bridgemc::study {

CaseConfig DefaultBenchCase() {
  CaseConfig c;                     // the struct defaults are the paper's deck and truck
  c.road.iso_class.assign(1, 'C');  // (not = "C": GCC 12 warns falsely, -Wrestrict)
  c.deck.modes.count = 25;          // the paper's modes and step, stated, as every bench figure
  c.solver.dt = 1e-3;               // since issue 9 (coarser than a 1 % tolerance needs: warned)
  c.run.speed_kmh = 100;
  c.run.load_case = 3;
  c.solver.approach_auto = false;  // the paper's start, as every bench figure since issue 9
  c.ApplyDefaults();
  return c;
}

CaseConfig DeflectionsOnly(CaseConfig config) {
  config.ApplyDefaults();
  std::vector<EffectConfig> deflections;
  for (const EffectConfig& e : config.effects)
    if (e.kind == EffectKind::kDeflection) deflections.push_back(e);
  if (deflections.empty()) throw ConfigError("--deflections-only", "the case has no deflection");
  config.effects = std::move(deflections);
  config.effects_given = true;
  config.ApplyDefaults();
  return config;
}

EngineBenchResult MeasureEngine(const EngineBenchOptions& options) {
  const CaseConfig& config = options.config;
  const int threads = options.threads, batch = options.batch;
  const double seconds = options.seconds;
  const long sims = options.sims;
  EngineBenchResult result;
  // 1. Setup, timed apart (a study pays it once): modes, the crossing, its static reference.
  RequireMemory(PlannedMemoryBytes(config, threads, 0), "--threads");
  const auto t0 = std::chrono::steady_clock::now();
  const CaseRunner runner(config);
  std::vector<std::string> warnings = runner.warnings();
  for (auto& w :
       runner.CheckSpeed(config.run.speed_kmh, config.road.EffectiveAr() > 0, "run.speed_kmh"))
    warnings.push_back(std::move(w));
  if (options.warn) options.warn(warnings);
  const auto crossing = runner.MakeCrossingFor(0, config.load_paths[config.run.load_case - 1].y,
                                               config.run.speed_kmh);
  const double setup_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double A_r = config.road.EffectiveAr();

  // 2. Calibrate on one batch, then size the measurement for the requested duration.
  auto roads_of = [&](long first, std::vector<RoadSample>* roads) {
    for (int l = 0; l < batch; ++l)
      (*roads)[l] = runner.DrawRoad(
          A_r, SampleRandom(config.road.seed, 0, static_cast<std::uint32_t>(first + l)),
          crossing->road_tracks() / 2);
  };
  std::vector<RoadSample> probe(batch);
  std::vector<RunSummary> probe_out(batch);
  RunWorkspace probe_ws;
  roads_of(0, &probe);
  runner.RunBatch(*crossing, config.run.speed_kmh, probe, &probe_ws, probe_out);
  if (!probe_out[0].ok) throw std::runtime_error("the benchmark case fails: " + probe_out[0].error);
  const double per_run = probe_out[0].wall_s;  // the batch's time per run
  const long batches =
      sims > 0
          ? (sims + batch - 1) / batch
          : std::max<long>(2L * threads, static_cast<long>(seconds * threads / (per_run * batch)));
  const long total = sims > 0 ? sims : batches * batch;

  // 3. The road of one run alone, as a run builds it: its phases drawn and its tracks' grids
  // built by FFT (a measured road's from its series, the same in every run).
  double road_s = 0;
  {
    RunWorkspace ws;
    const int n = 200;
    const auto t = std::chrono::steady_clock::now();
    for (int i = 0; i < n; ++i) {
      const RoadSample r =
          runner.DrawRoad(A_r, SampleRandom(config.road.seed, 1, i), crossing->road_tracks() / 2);
      runner.BuildRoads(*crossing, {&r, 1}, 1, &ws);
    }
    road_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count() / n;
  }

  // 4. The measurement: batches of runs on every thread, each on a new road.
  long steps = 0, failed = 0;
  const auto start = std::chrono::steady_clock::now();
#pragma omp parallel num_threads(threads) reduction(+ : steps, failed)
  {
    RunWorkspace ws;
    std::vector<RoadSample> roads(batch);
    std::vector<RunSummary> out(batch);
#pragma omp for schedule(dynamic)
    for (long b = 0; b < batches; ++b) {
      const int count = static_cast<int>(std::min<long>(batch, total - b * batch));
      roads_of(b * batch, &roads);
      runner.RunBatch(*crossing, config.run.speed_kmh,
                      std::span<const RoadSample>(roads).first(count), &ws,
                      std::span<RunSummary>(out).first(count));
      for (int i = 0; i < count; ++i) {
        steps += out[i].steps;
        failed += out[i].ok ? 0 : 1;
      }
    }
  }
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double sims_per_s = total / wall;
  // Time per step of one run on one thread: the wall time of all threads over all runs' steps.
  const double ns_per_step = 1e9 * wall * threads / steps;
  const double road_share = road_s * sims_per_s / threads;

  result.sims_per_s = sims_per_s;
  result.ns_per_step = ns_per_step;
  result.road_s = road_s;
  result.road_share = road_share;
  result.setup_s = setup_s;
  result.wall_s = wall;
  result.sims = total;
  result.failed = failed;
  result.steps = steps;
  result.modes = runner.modes()->count();
  result.effects = crossing->effects().size();
  result.vehicle = crossing->vehicle().name;
  result.path_y = crossing->path_y();
  result.A_r = A_r;
  return result;
}

}  // namespace bridgemc::study

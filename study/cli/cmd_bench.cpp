// bridgemc bench [CONFIG] [--threads N] [--seconds S] [--json]
//
// Runs the default paper case (100 km/h, load case 3, ISO class C, 25 modes, dt = 1 ms) or the
// given case over and over, each run on a new random road as a study would, and reports the
// throughput. Setup (modes, static reference) is timed apart: a study pays it once.
#include <omp.h>

#include <chrono>
#include <cstdio>
#include <iostream>

#include "case_runner.hpp"
#include "cli_common.hpp"

namespace bridgemc::cli {

namespace {

CaseConfig DefaultBenchCase() {
  CaseConfig c;  // the struct defaults are the paper's deck and truck
  c.road.iso_class = "C";
  c.deck.modes.count = 25;
  c.run.speed_kmh = 100;
  c.run.load_case = 3;
  c.ApplyDefaults();
  return c;
}

}  // namespace

int RunBench(const std::vector<std::string>& args) {
  po::options_description o("bench options");
  o.add_options()("config", po::value<std::string>(),
                  "case configuration (default: the paper case)")(
      "threads", po::value<int>()->default_value(1), "worker threads")(
      "seconds", po::value<double>()->default_value(3.0),
      "approximate duration of the measurement")("json", "print JSON");
  po::positional_options_description pos;
  pos.add("config", 1);
  po::variables_map vm;
  if (!Parse(args, o, pos, "bridgemc bench [CONFIG] [--threads N] [--seconds S] [--json]", &vm))
    return kOk;
  const int threads = ThreadsOption(vm, "bench");
  const double seconds = vm["seconds"].as<double>();
  if (!(seconds > 0) || !(seconds <= 3600)) throw UsageError("--seconds: must be > 0 and <= 3600");

  const CaseConfig config =
      vm.count("config") ? LoadCaseConfig(vm["config"].as<std::string>()) : DefaultBenchCase();
  RequireMemory(PlannedMemoryBytes(config, threads, 0), "--threads");
  const auto t0 = std::chrono::steady_clock::now();
  const CaseRunner runner(config);
  std::vector<std::string> warnings = runner.warnings();
  for (auto& w :
       runner.CheckSpeed(config.run.speed_kmh, config.road.EffectiveAr() > 0, "run.speed_kmh"))
    warnings.push_back(std::move(w));
  PrintWarnings("bench", warnings);
  const auto crossing = runner.MakeCrossingFor(0, config.load_paths[config.run.load_case - 1].y);
  const double setup_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double A_r = config.road.EffectiveAr();

  // Calibrate on one run, then size the batch for the requested duration.
  RunWorkspace probe_ws;
  const RoadSample probe =
      DrawRoadSample(config.road, runner.terms(), A_r, SampleRandom(config.road.seed, 0, 0));
  const RunSummary first = runner.Run(*crossing, config.run.speed_kmh, probe, &probe_ws);
  if (!first.ok) throw std::runtime_error("the benchmark case fails: " + first.error);
  const long total =
      std::max<long>(2L * threads, static_cast<long>(seconds * threads / first.wall_s));

  long steps = 0, failed = 0;
  double busy = 0;
  const auto start = std::chrono::steady_clock::now();
#pragma omp parallel num_threads(threads) reduction(+ : steps, failed, busy)
  {
    RunWorkspace ws;
#pragma omp for schedule(dynamic)
    for (long i = 0; i < total; ++i) {
      const RoadSample road =
          DrawRoadSample(config.road, runner.terms(), A_r,
                         SampleRandom(config.road.seed, 0, static_cast<std::uint32_t>(i)));
      const RunSummary s = runner.Run(*crossing, config.run.speed_kmh, road, &ws);
      steps += s.steps;
      busy += s.wall_s;
      failed += s.ok ? 0 : 1;
    }
  }
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double sims_per_s = total / wall;
  const double ns_per_step = 1e9 * busy / steps;

  if (vm.count("json")) {
    PrintJson({{"sims_per_s", sims_per_s},
               {"ns_per_step", ns_per_step},
               {"threads", threads},
               {"sims", total},
               {"failed", failed},
               {"steps_per_sim", static_cast<double>(steps) / total},
               {"modes", runner.modes()->count()},
               {"wall_s", wall},
               {"setup_s", setup_s}});
  } else {
    std::printf("case: %s, %.0f km/h, load path y = %.4f m, %d modes, dt = %g s, A_r = %.3g\n",
                crossing->vehicle().name.c_str(), config.run.speed_kmh, crossing->path_y(),
                runner.modes()->count(), config.solver.dt, A_r);
    std::printf("threads: %d, sims: %ld (%ld failed), %.0f steps each, setup %.3f s\n", threads,
                total, failed, static_cast<double>(steps) / total, setup_s);
    std::printf("sims_per_s: %.1f\nns_per_step: %.1f\n", sims_per_s, ns_per_step);
  }
  return kOk;
}

}  // namespace bridgemc::cli

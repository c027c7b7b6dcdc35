// bridgemc bench [CONFIG] [--threads N] [--batch B] [--seconds S] [--json]
// bridgemc bench --writer [--effects E] [--samples M] [--writer-batch B] [--wire] [--json]
//
// Runs the default paper case (100 km/h, load case 3, ISO class C, 25 modes, dt = 1 ms) or the
// given case over and over, each run on a new random road as a study would, in batches of B runs
// in lockstep (the study's default unless given), and reports the throughput. Setup (modes,
// static reference) is timed apart: a study pays it once. The road's FFT is timed apart too, as
// a share of a run.
//
// --writer measures the other end: how many samples a second the study's one writer
// (ResultWriter on a StudyStore) takes and commits, fed by a synthetic producer that submits
// ready records of E effects (no engine) into a new study file in a temporary directory, as
// fast as it can. The time runs from the first Submit to Finish (everything committed). With
// --wire the records come as a study on MPI sends them (wire_format.hpp: messages of 64,
// encoded by a producer thread in a worker's place) and rank 0's work is timed with them: each
// message decoded, each record through the RecordGate, then submitted.
#include <omp.h>

#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <iostream>
#include <mutex>
#include <thread>

#include <unistd.h>

#include <filesystem>

#include "bench/writer_bench.hpp"
#include "bridgemc/case_runner.hpp"
#include "bridgemc/limits.hpp"
#include "cli_common.hpp"
#include "study_config.hpp"

namespace bridgemc::cli {

namespace {

CaseConfig DefaultBenchCase() {
  CaseConfig c;  // the struct defaults are the paper's deck and truck
  c.road.iso_class = "C";
  c.deck.modes.count = 25;
  c.run.speed_kmh = 100;
  c.run.load_case = 3;
  c.solver.approach_auto = false;  // the paper's start, as every bench figure since issue 9
  c.ApplyDefaults();
  return c;
}

int RunWriterBench(int effects, long samples, int writer_batch, bool wire_format, bool json) {
  const study::WriterBenchResult m =
      study::MeasureWriter({effects, samples, writer_batch, wire_format});
  const long committed = m.committed;
  const double seconds = m.seconds, bytes = m.file_bytes;
  const double rate = committed / seconds;
  if (json) {
    PrintJson({{"mode", "writer"},
               {"wire", wire_format},
               {"effects", effects},
               {"samples", committed},
               {"writer_batch", writer_batch},
               {"wall_s", seconds},
               {"samples_per_s", rate},
               {"file_bytes", bytes}});
  } else {
    std::printf(
        "writer%s: %ld samples of %d effects committed in %.3f s: %.0f samples/s "
        "(batches of %d; %.0f bytes a sample on disk)\n",
        wire_format ? " (through the wire format and rank 0's gate)" : "", committed, effects,
        seconds, rate, writer_batch, bytes / committed);
  }
  return kOk;
}

}  // namespace

int RunBench(const std::vector<std::string>& args) {
  po::options_description o("bench options");
  o.add_options()("config", po::value<std::string>(),
                  "case configuration (default: the paper case)")(
      "threads", po::value<int>()->default_value(1), "worker threads")(
      "batch", po::value<int>()->default_value(study::kDefaultBatch), "runs in lockstep (1..16)")(
      "seconds", po::value<double>()->default_value(3.0),
      "approximate duration of the measurement")(
      "sims", po::value<long>(), "run exactly this many runs instead (for instruction counts)")(
      "deflections-only",
      "compute only the case's deflection effects (to measure what the other effects cost)")(
      "json", "print JSON")("writer", "measure the study writer instead (synthetic records)")(
      "wire", "--writer: records sent as wire messages, decoded and checked as rank 0 does")(
      "effects", po::value<int>()->default_value(15), "--writer: effects per sample")(
      "samples", po::value<long>()->default_value(100000), "--writer: samples to commit")(
      "writer-batch", po::value<int>()->default_value(study::WriterConfig{}.batch_samples),
      "--writer: samples per transaction");
  po::positional_options_description pos;
  pos.add("config", 1);
  po::variables_map vm;
  if (!Parse(args, o, pos,
             "bridgemc bench [CONFIG] [--threads N] [--batch B] [--seconds S | --sims N] "
             "[--deflections-only] [--json]\n       bridgemc bench --writer [--effects E] "
             "[--samples M] [--writer-batch B] [--wire] [--json]",
             &vm))
    return kOk;
  if (vm.count("writer")) {
    for (const char* engine_only : {"config", "sims", "deflections-only"})
      if (vm.count(engine_only))
        throw UsageError(std::string("--") + engine_only + ": not with --writer");
    const int effects = vm["effects"].as<int>();
    const long samples = vm["samples"].as<long>();
    const int batch_samples = vm["writer-batch"].as<int>();
    if (effects < 1 || effects > limits::kMaxEffects)
      throw UsageError("--effects: must be from 1 to " + std::to_string(limits::kMaxEffects));
    if (samples < 20 || samples > 100000000) throw UsageError("--samples: must be from 20 to 1e8");
    if (batch_samples < 1 || batch_samples > 1000000)
      throw UsageError("--writer-batch: must be from 1 to 1e6");
    return RunWriterBench(effects, samples, batch_samples, vm.count("wire") > 0,
                          vm.count("json") > 0);
  }
  if (vm.count("wire")) throw UsageError("--wire: only with --writer");
  const int threads = ThreadsOption(vm, "bench");
  const int batch = vm["batch"].as<int>();
  if (batch < 1 || batch > kMaxBatch)
    throw UsageError("--batch: must be from 1 to " + std::to_string(kMaxBatch));
  const double seconds = vm["seconds"].as<double>();
  if (!(seconds > 0) || !(seconds <= 3600)) throw UsageError("--seconds: must be > 0 and <= 3600");
  // --sims: exactly that many runs (for instruction counts), instead of a duration.
  long sims = 0;
  if (vm.count("sims")) {
    if (!vm["seconds"].defaulted())
      throw UsageError("--sims and --seconds: give one (a number of runs or a duration)");
    sims = vm["sims"].as<long>();
    if (sims < 1 || sims > 100000000)
      throw UsageError("--sims: must be from 1 to 1e8, got " + std::to_string(sims));
  }

  CaseConfig config =
      vm.count("config") ? LoadCaseConfig(vm["config"].as<std::string>()) : DefaultBenchCase();
  if (vm.count("deflections-only")) {
    config.ApplyDefaults();
    std::vector<EffectConfig> deflections;
    for (const EffectConfig& e : config.effects)
      if (e.kind == EffectKind::kDeflection) deflections.push_back(e);
    if (deflections.empty()) throw UsageError("--deflections-only: the case has no deflection");
    config.effects = std::move(deflections);
    config.effects_given = true;
    config.ApplyDefaults();
  }
  RequireMemory(PlannedMemoryBytes(config, threads, 0), "--threads");
  const auto t0 = std::chrono::steady_clock::now();
  const CaseRunner runner(config);
  std::vector<std::string> warnings = runner.warnings();
  for (auto& w :
       runner.CheckSpeed(config.run.speed_kmh, config.road.EffectiveAr() > 0, "run.speed_kmh"))
    warnings.push_back(std::move(w));
  PrintWarnings("bench", warnings);
  const auto crossing = runner.MakeCrossingFor(0, config.load_paths[config.run.load_case - 1].y,
                                               config.run.speed_kmh);
  const double setup_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double A_r = config.road.EffectiveAr();

  // Calibrate on one batch, then size the measurement for the requested duration.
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

  // The road of one run alone, as a run builds it: its phases drawn and its tracks' grids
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

  if (vm.count("json")) {
    PrintJson({{"sims_per_s", sims_per_s},
               {"ns_per_step", ns_per_step},
               {"threads", threads},
               {"batch", batch},
               {"road_fft_us", 1e6 * road_s},
               {"road_share", road_share},
               {"sims", total},
               {"failed", failed},
               {"steps_per_sim", static_cast<double>(steps) / total},
               {"modes", runner.modes()->count()},
               {"effects", crossing->effects().size()},
               {"wall_s", wall},
               {"setup_s", setup_s}});
  } else {
    std::printf(
        "case: %s, %.0f km/h, load path y = %.4f m, %d modes, dt = %g s, A_r = %.3g, %zu "
        "effects\n",
        crossing->vehicle().name.c_str(), config.run.speed_kmh, crossing->path_y(),
        runner.modes()->count(), config.solver.dt, A_r, crossing->effects().size());
    std::printf("threads: %d, batch: %d, sims: %ld (%ld failed), %.0f steps each, setup %.3f s\n",
                threads, batch, total, failed, static_cast<double>(steps) / total, setup_s);
    std::printf("road of one run (phases and FFT): %.1f us, %.1f %% of a run\n", 1e6 * road_s,
                100 * road_share);
    std::printf("sims_per_s: %.1f\nns_per_step: %.1f\n", sims_per_s, ns_per_step);
  }
  return kOk;
}

}  // namespace bridgemc::cli

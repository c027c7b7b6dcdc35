// bridgemc bench [CONFIG] [--threads N] [--batch B] [--seconds S | --sims N] [--json]
// bridgemc bench --writer [--effects E] [--samples M] [--writer-batch B] [--wire] [--json]
//
// The command line of the benchmarks: its options parsed and checked, the measurement made by
// the benchmarks target (bench/engine_bench.hpp: the engine's throughput on random roads, setup
// and the road's FFT timed apart; bench/writer_bench.hpp: the study writer's, with --wire
// through the wire format and rank 0's gate), and the result printed.
#include <cstdio>

#include "bench/engine_bench.hpp"
#include "bench/writer_bench.hpp"
#include "bridgemc/case_runner.hpp"
#include "bridgemc/limits.hpp"
#include "cli_common.hpp"
#include "result_writer.hpp"
#include "study_config.hpp"

namespace bridgemc::cli {

namespace {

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

  CaseConfig config = vm.count("config") ? LoadCaseConfig(vm["config"].as<std::string>())
                                         : study::DefaultBenchCase();
  if (vm.count("deflections-only")) {
    try {
      config = study::DeflectionsOnly(std::move(config));
    } catch (const ConfigError& e) {
      throw UsageError(std::string(e.what()));
    }
  }
  // What the case leaves to its DAF tolerance, chosen for its run (as simulate does).
  ChooseSettings(&config, TopSpeedKmh(config), RoadIsRough(config));
  study::EngineBenchOptions options{
      config,  threads, batch,
      seconds, sims,    [](const std::vector<std::string>& w) {
                                      PrintWarnings("bench", w); }};
  const study::EngineBenchResult m = study::MeasureEngine(options);
  const double sims_per_s = m.sims_per_s, ns_per_step = m.ns_per_step, road_s = m.road_s,
               road_share = m.road_share, setup_s = m.setup_s, wall = m.wall_s, A_r = m.A_r;
  const long total = m.sims, failed = m.failed, steps = m.steps;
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
               {"modes", m.modes},
               {"effects", m.effects},
               {"wall_s", wall},
               {"setup_s", setup_s}});
  } else {
    std::printf(
        "case: %s, %.0f km/h, load path y = %.4f m, %d modes, dt = %g s, A_r = %.3g, %zu "
        "effects\n",
        m.vehicle.c_str(), config.run.speed_kmh, m.path_y, m.modes, config.solver.dt, A_r,
        m.effects);
    std::printf("threads: %d, batch: %d, sims: %ld (%ld failed), %.0f steps each, setup %.3f s\n",
                threads, batch, total, failed, static_cast<double>(steps) / total, setup_s);
    std::printf("road of one run (phases and FFT): %.1f us, %.1f %% of a run\n", 1e6 * road_s,
                100 * road_share);
    std::printf("sims_per_s: %.1f\nns_per_step: %.1f\n", sims_per_s, ns_per_step);
  }
  return kOk;
}

}  // namespace bridgemc::cli

// The engine's benchmark (`bridgemc bench`): the default paper case (100 km/h, load case 3, ISO
// class C, 25 modes, dt = 1 ms) or a given case run over and over, each run on a new random road
// as a study would, in batches of runs in lockstep, on some threads. In stages: the setup (modes,
// crossing, static reference: a study pays it once), timed apart; a calibration batch that sizes
// the measurement for the requested duration (or exactly `sims` runs); the road of one run alone
// (phases and FFT), timed apart as a share of a run; the measurement.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "bridgemc/case_config.hpp"

namespace bridgemc::study {

// The paper case as every bench figure since issue 9 measured it (the paper's start).
CaseConfig DefaultBenchCase();
// `config` with its deflection effects only (ConfigError naming --deflections-only if it has
// none): what the other effects cost.
CaseConfig DeflectionsOnly(CaseConfig config);

struct EngineBenchOptions {
  CaseConfig config;
  int threads = 1;
  int batch = 16;      // runs in lockstep
  double seconds = 3;  // approximate duration, unless sims > 0
  long sims = 0;       // exactly this many runs (for instruction counts)
  // Receives the case's warnings once it is set up (before the measurement).
  std::function<void(const std::vector<std::string>&)> warn;
};

struct EngineBenchResult {
  double sims_per_s = 0, ns_per_step = 0;  // ns_per_step: one run's step on one thread
  double road_s = 0, road_share = 0;       // one run's road (phases and FFT), and its share
  double setup_s = 0, wall_s = 0;
  long sims = 0, failed = 0, steps = 0;
  int modes = 0;
  std::size_t effects = 0;
  std::string vehicle;
  double path_y = 0, A_r = 0;
};

EngineBenchResult MeasureEngine(const EngineBenchOptions& options);

}  // namespace bridgemc::study

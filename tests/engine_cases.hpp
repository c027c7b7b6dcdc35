// Cases the engine tests share: the paper's case, a simply supported beam as a one-span deck,
// and a one-call runner.
#pragma once

#include <cmath>
#include <map>
#include <numbers>
#include <string>

#include "bridgemc/case_runner.hpp"
#include "test_util.hpp"

namespace testcase {

using namespace bridgemc;

inline CaseConfig Paper() { return LoadCaseConfig(testutil::Source("examples/paper.json")); }

// A simply supported beam (length L, EI, mass per length m) as a one-span deck of unit width
// with one transverse term and nu_xy = 0: the plate is then exactly the Euler-Bernoulli beam.
inline CaseConfig Beam(double L, double EI, double m, int modes) {
  CaseConfig c;
  c.deck.spans = {L};
  c.deck.width = 1.0;
  c.deck.thickness = 1.0;
  c.deck.density = m;
  c.deck.D_x = EI;
  c.deck.D_y = 1e6;  // irrelevant with one (uniform) transverse term
  c.deck.D_xy = 1e6;
  c.deck.nu_xy = 0.0;
  c.deck.damping_ratio = 0.0;
  c.deck.modes.count = modes;
  c.deck.basis.beam_modes = std::max(modes, 10);
  c.deck.basis.transverse_terms = 1;
  c.deck.basis.static_transverse_terms = 1;  // the static solver sees the same beam
  c.deck.basis.elements_per_span = 60;
  c.points = {{"mid", L / 2, 0.5}};
  c.load_paths = {{"centre", 0.5}};
  c.run.load_case = 1;
  c.solver.approach_auto = false;  // the classic cases start with the load entering the span
  return c;
}

// One run of a case: speed in km/h, path y (m, < 0 for the case's load case), a road sample.
struct Runner {
  explicit Runner(const CaseConfig& c, double mass = 0, double path_y = -1)
      : runner(c),
        crossing(runner.MakeCrossingFor(
            mass, path_y >= 0 ? path_y : c.load_paths[c.run.load_case - 1].y)) {}
  RunSummary Run(double speed_kmh, const RoadSample& road) {
    return runner.Run(*crossing, speed_kmh, road, &ws);
  }
  RunSummary Run(double speed_kmh, std::uint64_t seed = 1) {
    return Run(speed_kmh,
               runner.DrawRoad(runner.config().road.EffectiveAr(), SampleRandom(seed, 0, 0)));
  }
  CaseRunner runner;
  std::shared_ptr<Crossing> crossing;
  RunWorkspace ws;
};

inline std::map<std::string, double> Dafs(const RunSummary& s) {
  std::map<std::string, double> m;
  for (const auto& p : s.points) m[p.label] = p.daf;
  return m;
}

// Largest relative difference of the DAFs of two runs over all points.
inline double MaxRelativeDafChange(const RunSummary& a, const RunSummary& b) {
  double worst = 0;
  for (std::size_t i = 0; i < a.points.size(); ++i)
    worst = std::max(worst, std::abs(b.points[i].daf / a.points[i].daf - 1));
  return worst;
}

}  // namespace testcase

// Cases the engine tests share: the paper's case, a simply supported beam as a one-span deck,
// and a one-call runner.
#pragma once

#include <cmath>
#include <cstring>
#include <map>
#include <numbers>
#include <string>

#include "bridgemc/case_runner.hpp"
#include "test_util.hpp"

namespace testcase {

using namespace bridgemc;

// One effect, its location fields given (those its kind does not take left at 0).
inline EffectConfig Effect(EffectKind kind, const std::string& label, double x = 0, double y = 0,
                           int support = 0, ShearSide side = ShearSide::kAuto) {
  EffectConfig e;
  e.kind = kind, e.label = label, e.x = x, e.y = y, e.support = support, e.side = side;
  return e;
}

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

// Two doubles, bit for bit.
inline bool Same(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Every number of two summaries, bit for bit (the batch tests: a run's numbers whatever batch,
// lane, deck model ran it); `what` names the first that differs.
inline bool Identical(const RunSummary& a, const RunSummary& b, std::string* what) {
  auto differ = [&](const std::string& w) {
    *what = w;
    return false;
  };
  if (a.ok != b.ok || a.error != b.error) return differ("ok/error: " + a.error + " | " + b.error);
  if (a.steps != b.steps || a.lift_off_steps != b.lift_off_steps) return differ("steps/lift-off");
  if (!Same(a.w_max_abs_deck, b.w_max_abs_deck) || !Same(a.max_contact_N, b.max_contact_N) ||
      !Same(a.mean_iterations, b.mean_iterations))
    return differ("deck max / contact max / iterations");
  if (a.points.size() != b.points.size() || a.effects.size() != b.effects.size() ||
      a.wheels.size() != b.wheels.size())
    return differ("sizes");
  for (std::size_t p = 0; p < a.points.size(); ++p) {
    const auto &x = a.points[p], &y = b.points[p];
    if (!Same(x.daf, y.daf) || !Same(x.w_dyn_max_abs, y.w_dyn_max_abs) ||
        !Same(x.t_at_max, y.t_at_max))
      return differ("point " + x.label);
  }
  for (std::size_t e = 0; e < a.effects.size(); ++e) {
    const auto &x = a.effects[e], &y = b.effects[e];
    if (!Same(x.daf, y.daf) || !Same(x.dyn_max, y.dyn_max) || !Same(x.dyn_min, y.dyn_min) ||
        !Same(x.sta_max, y.sta_max) || !Same(x.sta_min, y.sta_min))
      return differ("effect " + x.label);
  }
  for (std::size_t j = 0; j < a.wheels.size(); ++j) {
    const auto &x = a.wheels[j], &y = b.wheels[j];
    if (!Same(x.max_N, y.max_N) || !Same(x.min_N, y.min_N) || !Same(x.dlc, y.dlc) ||
        x.lift_off_steps != y.lift_off_steps)
      return differ("wheel " + x.wheel);
  }
  return true;
}

}  // namespace testcase

// What one crossing produced: the DAF and peak deflections at every evaluation point, each
// wheel's contact force statistics, lift-off, cost, and whether the run succeeded.
#pragma once

#include <string>
#include <vector>

#include "bridgemc/effects.hpp"
#include "bridgemc/json_reader.hpp"

namespace bridgemc {

struct PointResult {
  std::string label;
  double x = 0, y = 0;
  double daf = 0;            // w_dyn_max_abs / w_sta_max_abs
  double w_dyn_max_abs = 0;  // max over time of |w(P, t)| (m)
  double w_sta_max_abs = 0;  // max over positions of |w_static(P)| (m)
  double t_at_max = 0;       // time of the dynamic maximum (s)
};

// One effect of a run: its extremes, those of its quasi-static reference, and its DAF. For a
// deflection the DAF is max |w_dyn| / max |w_sta| (docs/model.md); for every other effect it is
// taken on the extreme of the static reference with the larger magnitude, against the dynamic
// extreme of the same sign.
struct EffectResult {
  std::string label;
  EffectKind kind = EffectKind::kDeflection;
  double x = 0, y = 0, y0 = 0, y1 = 0;
  int support = 0;
  ShearSide side = ShearSide::kAuto;
  double daf = 0;
  double dyn_max = 0, dyn_min = 0, sta_max = 0, sta_min = 0;
  double t_at_max_abs = 0;  // deflections: the time of max |w| (0 for the other kinds)
};

// The DAF of extremes by the rule above.
double EffectDaf(EffectKind kind, double dyn_max, double dyn_min, double sta_max, double sta_min);

struct WheelResult {
  std::string wheel;
  double static_N = 0;
  double max_N = 0;
  double min_N = 0;
  double dlc = 0;  // std of (P - W) over the run divided by W
  long lift_off_steps = 0;
};

struct RunSummary {
  // False for a run that diverged, produced NaN or broke a solver limit; `error` says why and no
  // number of this run may be used.
  bool ok = true;
  std::string error;
  std::vector<PointResult> points;    // the deflections, as today
  std::vector<EffectResult> effects;  // every effect, deflections included
  std::vector<WheelResult> wheels;
  long lift_off_steps = 0;  // steps with at least one wheel lifted (P < 0, or airborne)
  long steps = 0;
  double wall_s = 0;
  double w_max_abs_deck = 0;   // largest |w| seen at the evaluation points and under the wheels
  double max_contact_N = 0;    // largest contact force of any wheel
  double mean_iterations = 0;  // iterative coupling: mean iterations per step
  double speed_kmh = 0;
  double A_r = 0;

  std::string BriefReport() const;
  std::string FullReport() const;
  Json ToJson() const;
};

}  // namespace bridgemc

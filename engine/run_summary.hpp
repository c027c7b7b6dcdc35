// What one crossing produced: the DAF and peak deflections at every evaluation point, each
// wheel's contact force statistics, lift-off, cost, and whether the run succeeded.
#pragma once

#include <string>
#include <vector>

#include "json_reader.hpp"

namespace bridgemc {

struct PointResult {
  std::string label;
  double x = 0, y = 0;
  double daf = 0;            // w_dyn_max_abs / w_sta_max_abs
  double w_dyn_max_abs = 0;  // max over time of |w(P, t)| (m)
  double w_sta_max_abs = 0;  // max over positions of |w_static(P)| (m)
  double t_at_max = 0;       // time of the dynamic maximum (s)
};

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
  std::vector<PointResult> points;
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

// One sample as the study file stores it: which run it was, how it went, and its result at
// every evaluation point. A failed sample carries its reason and no numbers.
#pragma once

#include <string>
#include <vector>

namespace bridgemc::storage {

struct SampleRecord {
  int cell_index = 0;
  int sample_index = 0;
  double A_r = 0;
  bool ok = true;
  std::string error;
  long lift_off_steps = 0;
  double max_contact_N = 0;
  double w_max_abs_deck = 0;
  long steps = 0;
  double wall_s = 0;
  // One value per evaluation point, in point order; empty for a failed sample.
  std::vector<double> daf, w_dyn_max_abs, w_sta_max_abs;
};

// A cell the stopping rule closed: its statistics use samples 0..n_used-1 and the file keeps
// no sample beyond them.
struct StopDecision {
  int cell_index = 0;
  int n_used = 0;
};

}  // namespace bridgemc::storage

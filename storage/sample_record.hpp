// One sample as the study file stores it: which run it was, how it went, and its result for
// every load effect. A failed sample carries its reason and no numbers.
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
  // One value per effect, in effect order (the study's `effects`); empty for a failed sample.
  // The DAF, the dynamic extremes and those of the quasi-static reference, in the effect's unit.
  std::vector<double> daf, dyn_max, dyn_min, sta_max, sta_min;
  // Its drawn parameters, in the study's parameter order (the `parameters` table); empty when the
  // study draws none. Present for a failed sample too.
  std::vector<double> parameters;
};

// A cell the stopping rule closed: its statistics use samples 0..n_used-1 and the file keeps
// no sample beyond them.
struct StopDecision {
  int cell_index = 0;
  int n_used = 0;
};

}  // namespace bridgemc::storage

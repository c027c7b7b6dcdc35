// The stopping rule of one cell. Samples arrive in any order (threads finish when they finish);
// the rule only ever looks at the contiguous prefix 0..n-1 of the cell's samples, and only at the
// checkpoints n = min_samples, min_samples + check_every, ..., so whether and where a cell stops
// is a function of the samples' values alone, never of timing or of resumes. It watches the
// mean's 95 % half-width (running sums) and, if asked, the width of the p95's order-statistic
// interval (the prefix's values kept per effect, sorted at each checkpoint: the bounds are those
// Summarise stores, OrderStatisticBounds of the successful samples).
#pragma once

#include <map>
#include <vector>

#include "study_config.hpp"

namespace bridgemc::study {

class CellStopper {
 public:
  CellStopper(const StoppingRule& rule, int budget, int points);

  // A sample of this cell (successful with one DAF per point, or failed with none). Returns
  // true when this sample made the cell stop.
  bool Add(int index, bool ok, const std::vector<double>& daf);

  bool stopped() const { return n_used_ >= 0; }
  // Samples the cell's statistics use when stopped; -1 while open.
  int n_used() const { return n_used_; }
  // Length of the contiguous prefix seen so far.
  int prefix() const { return prefix_; }
  int budget() const { return budget_; }
  // The samples the cell is expected to use in all, for the progress shown (never for what
  // runs): n_used once stopped; while open, from the prefix's spread, the larger over effects
  // and rules of SamplesForMeanInterval and SamplesForP95Interval (daf_statistics.hpp; the
  // Gumbel's scale from the spread's moments), rounded up to a checkpoint and kept within
  // [prefix, budget]; the budget with the rule off or before min_samples (too few to tell).
  long Expected() const;
  // Whether sample `index` is still needed.
  bool Needs(int index) const { return index < budget_ && (n_used_ < 0 || index < n_used_); }

 private:
  struct Pending {
    bool ok;
    std::vector<double> daf;
  };
  bool CheckpointMet() const;
  // The sample variance (divisor n - 1) of effect p over the prefix's ok_ successful samples.
  double Variance(std::size_t p) const;

  StoppingRule rule_;
  int budget_;
  int prefix_ = 0;
  int n_used_ = -1;
  long ok_ = 0;
  std::vector<double> sum_, sum2_;
  std::vector<std::vector<double>> values_;  // per effect, the prefix's successful values
  std::map<int, Pending> pending_;
};

}  // namespace bridgemc::study

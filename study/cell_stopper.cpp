#include "cell_stopper.hpp"

#include <algorithm>
#include <cmath>

#include "daf_statistics.hpp"

namespace bridgemc::study {

CellStopper::CellStopper(const StoppingRule& rule, int budget, int points)
    : rule_(rule), budget_(budget), sum_(points, 0.0), sum2_(points, 0.0), values_(points) {}

bool CellStopper::Add(int index, bool ok, const std::vector<double>& daf) {
  if (stopped() || index < prefix_) return false;
  pending_[index] = Pending{ok, daf};
  // Consume the prefix as far as it is contiguous, checking the rule at every checkpoint.
  while (!stopped()) {
    auto it = pending_.find(prefix_);
    if (it == pending_.end()) break;
    if (it->second.ok) {
      ++ok_;
      for (std::size_t p = 0; p < sum_.size(); ++p) {
        sum_[p] += it->second.daf[p];
        sum2_[p] += it->second.daf[p] * it->second.daf[p];
        if (rule_.p95_ci_width > 0) values_[p].push_back(it->second.daf[p]);
      }
    }
    pending_.erase(it);
    ++prefix_;
    if (CheckpointMet()) {
      n_used_ = prefix_;
      pending_.clear();
      return true;
    }
  }
  return false;
}

long CellStopper::Expected() const {
  if (stopped()) return n_used_;
  if (!rule_.enabled() || prefix_ < rule_.min_samples || ok_ < 2) return budget_;
  long need = 0;
  for (std::size_t p = 0; p < sum_.size(); ++p) {
    const double sd = std::sqrt(Variance(p));
    if (rule_.ci95_half_width > 0)
      need = std::max(need, SamplesForMeanInterval(sd, rule_.ci95_half_width));
    if (rule_.p95_ci_width > 0)
      need = std::max(need, SamplesForP95Interval(sd * std::sqrt(6.0) / M_PI, rule_.p95_ci_width,
                                                  MinSamplesForP95Interval()));
  }
  // The rule looks at min_samples + k check_every only.
  const long k = need <= rule_.min_samples
                     ? 0
                     : (need - rule_.min_samples + rule_.check_every - 1) / rule_.check_every;
  return std::clamp<long>(rule_.min_samples + k * rule_.check_every, prefix_, budget_);
}

double CellStopper::Variance(std::size_t p) const {
  const double n = static_cast<double>(ok_);
  return std::max(0.0, (sum2_[p] - sum_[p] * sum_[p] / n) / (n - 1));
}

bool CellStopper::CheckpointMet() const {
  if (!rule_.enabled() || prefix_ < rule_.min_samples) return false;
  if ((prefix_ - rule_.min_samples) % rule_.check_every != 0) return false;
  if (ok_ < 2) return false;
  const double n = static_cast<double>(ok_);
  if (rule_.ci95_half_width > 0) {
    const double t = StudentT975(ok_ - 1);
    for (std::size_t p = 0; p < sum_.size(); ++p) {
      if (t * std::sqrt(Variance(p) / n) > rule_.ci95_half_width) return false;
    }
  }
  if (rule_.p95_ci_width > 0) {
    long low, high, upper;
    OrderStatisticBounds(ok_, 0.95, 0.95, &low, &high, &upper);
    if (low < 0 || high < 0) return false;  // too few samples for the interval
    for (const std::vector<double>& v : values_) {
      std::vector<double> sorted = v;
      std::sort(sorted.begin(), sorted.end());
      if (sorted[static_cast<std::size_t>(high)] - sorted[static_cast<std::size_t>(low)] >
          rule_.p95_ci_width)
        return false;
    }
  }
  return true;
}

}  // namespace bridgemc::study

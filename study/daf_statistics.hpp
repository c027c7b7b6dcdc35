// Statistics of one cell's DAF at one point: what daf_stats shows.
//
// Definitions (README, "Statistics"): mean and sample standard deviation (divisor n - 1), summed
// in sample order; the 95 % confidence interval of the mean, mean -+ t(0.975, n - 1) s / sqrt(n)
// with Student's t; quantiles by linear interpolation between order statistics (Hyndman and
// Fan's type 7, numpy's default): Q(p) = x_(j) + (h - j)(x_(j+1) - x_(j)), h = (n - 1) p, j = floor
// h, on the values sorted ascending (x_(0) the smallest).
#pragma once

#include <vector>

namespace bridgemc::study {

struct DafSummary {
  long n = 0;
  // NaN where undefined: everything for n = 0, std and the interval for n = 1.
  double mean, std, ci95_low, ci95_high, p50, p90, p95, p99, max;
};

// `values` in sample order: the order fixes the rounding of the sums, so equal inputs give
// bit-identical summaries.
DafSummary Summarise(const std::vector<double>& values);
// Type-7 quantile of ascending `sorted`, 0 <= p <= 1.
double Quantile(const std::vector<double>& sorted, double p);
// t(0.975, dof), the two-sided 95 % point of Student's t (Boost.Math).
double StudentT975(long dof);

}  // namespace bridgemc::study

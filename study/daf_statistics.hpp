// Statistics of one cell's DAF at one point: what daf_stats shows.
//
// Definitions (README, "Statistics"): mean and sample standard deviation (divisor n - 1), summed
// in sample order; the 95 % confidence interval of the mean, mean -+ t(0.975, n - 1) s / sqrt(n)
// with Student's t; quantiles by linear interpolation between order statistics (Hyndman and
// Fan's type 7, numpy's default): Q(p) = x_(j) + (h - j)(x_(j+1) - x_(j)), h = (n - 1) p, j = floor
// h, on the values sorted ascending (x_(0) the smallest). The uncertainty of the p95, free of
// any assumption on the distribution: the count of samples below the true p95 is binomial (n,
// 0.95), so order statistics bound it with known confidence (OrderStatisticBounds):
//  - p95_ci_low, p95_ci_high: x_(r) and x_(s), the two-sided interval holding the true p95 with
//    probability >= 95 % (each tail <= 2.5 %);
//  - p95_upper95, the characteristic value: x_(k), the one-sided bound the true p95 stays below
//    with probability >= 95 % (a DAF not exceeded with 95 % probability, at 95 % confidence).
// A bound the sample is too small for (r < 0, s or k beyond the largest; n < 59 for the
// characteristic value) is NaN (NULL in the file).
//
// The tail beyond the data: a Gumbel distribution F(x) = exp(-exp(-(x - loc) / scale)) (the
// limit law of maxima, which a DAF is a ratio of) fitted by maximum likelihood (FitGumbel), its
// goodness of fit as Anderson-Darling's A^2 against the fitted F, modified for estimated
// parameters to A*^2 = A^2 (1 + 0.2 / sqrt(n)) (Stephens 1977; D'Agostino and Stephens 1986,
// table 4.17): the fit is rejected at 5 % when A*^2 > 0.757 (a test checks that rate on Gumbel
// samples), and gumbel_p999 = loc - scale ln(-ln 0.999), the DAF one crossing in a thousand
// exceeds, means something only where the fit holds. NaN for n < kMinGumbelSamples.
#pragma once

#include <vector>

#include "daf_statistics_fields.hpp"

namespace bridgemc::study {

// The statistics, declared once with their names (storage/daf_statistics_fields.hpp); NaN where
// undefined: everything for n = 0, std and the interval for n = 1.
using DafSummary = storage::DafStatistics;

// The Gumbel fit of a sample: location, scale (maximum likelihood), A*^2 and the 0.999 quantile.
struct GumbelFit {
  double loc, scale, ad, p999;
};
constexpr long kMinGumbelSamples = 10;
// The 5 % critical value of A*^2 for a Gumbel fit with both parameters estimated.
constexpr double kGumbelAd5 = 0.757;
// NaN everywhere for fewer than kMinGumbelSamples values or no spread. FitGumbelSorted takes
// them ascending (as Summarise has them), FitGumbel in any order.
GumbelFit FitGumbelSorted(const std::vector<double>& sorted);
GumbelFit FitGumbel(std::vector<double> values);

// 0-based order-statistic indices for the p-quantile of n samples: *low, *high (two-sided,
// each tail <= (1 - confidence) / 2) and *upper (one-sided, <= 1 - confidence); -1 where n is too
// small. From the binomial (n, p) distribution (Boost.Math).
void OrderStatisticBounds(long n, double p, double confidence, long* low, long* high, long* upper);

// `values` in sample order: the order fixes the rounding of the sums, so equal inputs give
// bit-identical summaries.
DafSummary Summarise(const std::vector<double>& values);
// Type-7 quantile of ascending `sorted`, 0 <= p <= 1.
double Quantile(const std::vector<double>& sorted, double p);
// t(0.975, dof), the two-sided 95 % point of Student's t (Boost.Math).
double StudentT975(long dof);

// Samples a cell needs, estimated from a pilot of its samples (converge on a study):
//  - for the 95 % interval of the mean DAF to be within +- half_width: (1.96 sd / half_width)^2
//    (the normal approximation of the mean, sd the pilot's);
//  - for the p95's two-sided order-statistic interval to be narrower than width: its
//    asymptotic width 2 (1.96) sqrt(p (1 - p) / n) / f(x_p) set equal to width, f the density at
//    the p95 of a Gumbel law of scale gumbel_scale (the DAF is a ratio of maxima; a normal law of
//    the same spread would give 2.7 times fewer): n = (13.67 sd_G / width)^2 with sd_G the
//    Gumbel's standard deviation, pi scale / sqrt(6); at least the n the interval needs
//    (MinSamplesForP95Interval, 72). Checked against drawn Gumbel samples (test_statistics.cpp).
// Both are estimates from a pilot's spread, as good as it is; 0 for a zero spread.
long SamplesForMeanInterval(double sd, double half_width);
long SamplesForP95Interval(double gumbel_scale, double width, long at_least);

}  // namespace bridgemc::study

#include "daf_statistics.hpp"

#include <algorithm>
#include <boost/math/distributions/binomial.hpp>
#include <boost/math/distributions/students_t.hpp>
#include <cmath>
#include <limits>

namespace bridgemc::study {

double StudentT975(long dof) {
  return boost::math::quantile(
      boost::math::students_t_distribution<double>(static_cast<double>(dof)), 0.975);
}

long SamplesForMeanInterval(double sd, double half_width) {
  if (!(sd > 0)) return 0;
  return static_cast<long>(std::ceil(std::pow(1.959964 * sd / half_width, 2)));
}

long SamplesForP95Interval(double gumbel_scale, double width, long at_least) {
  if (!(gumbel_scale > 0)) return 0;
  const double p = 0.95;
  // The Gumbel's density at its p quantile: F = exp(-e^-z) = p, f = e^-z F / scale.
  const double f = -std::log(p) * p / gumbel_scale;
  const double n = std::pow(2 * 1.959964 * std::sqrt(p * (1 - p)) / (f * width), 2);
  return std::max(at_least, static_cast<long>(std::ceil(n)));
}

double Quantile(const std::vector<double>& sorted, double p) {
  if (sorted.empty()) return std::numeric_limits<double>::quiet_NaN();
  const double h = (static_cast<double>(sorted.size()) - 1) * p;
  const std::size_t j = static_cast<std::size_t>(std::floor(h));
  if (j + 1 >= sorted.size()) return sorted.back();
  return sorted[j] + (h - static_cast<double>(j)) * (sorted[j + 1] - sorted[j]);
}

void OrderStatisticBounds(long n, double p, double confidence, long* low, long* high, long* upper) {
  *low = *high = *upper = -1;
  if (n < 1) return;
  const boost::math::binomial_distribution<double> b(static_cast<double>(n), p);
  // B = the number of samples below the true quantile Q. x_(i) (0-based) <= Q exactly when
  // B >= i + 1, so P(x_(i) > Q) = P(B <= i) and P(x_(j) < Q) = P(B >= j + 1) = 1 - P(B <= j).
  auto cdf = [&](long k) { return k < 0 ? 0.0 : boost::math::cdf(b, static_cast<double>(k)); };
  // The smallest k with cdf(k) >= level, by bisection over 0..n (cdf is increasing).
  auto first_at_least = [&](double level) {
    long lo = 0, hi = n;
    if (cdf(hi) < level) return n + 1;
    while (lo < hi) {
      const long mid = lo + (hi - lo) / 2;
      if (cdf(mid) >= level)
        hi = mid;
      else
        lo = mid + 1;
    }
    return lo;
  };
  const double tail = (1 - confidence) / 2;
  // low: the largest i with P(B <= i) <= tail, i.e. P(x_(i) > Q) <= tail.
  const long i = first_at_least(tail) - (cdf(first_at_least(tail)) > tail ? 1 : 0);
  if (i >= 0 && i < n) *low = i;
  // high: the smallest j with 1 - P(B <= j) <= tail.
  const long j = first_at_least(1 - tail);
  if (j < n) *high = j;
  // upper: the smallest k with P(B <= k) >= confidence: x_(k) >= Q with that probability.
  const long k = first_at_least(confidence);
  if (k < n) *upper = k;
}

GumbelFit FitGumbel(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  return FitGumbelSorted(values);
}

GumbelFit FitGumbelSorted(const std::vector<double>& values) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  GumbelFit f{nan, nan, nan, nan};
  const auto n = static_cast<double>(values.size());
  if (values.size() < static_cast<std::size_t>(kMinGumbelSamples)) return f;
  double mean = 0;
  for (double v : values) mean += v / n;
  double ss = 0;
  for (double v : values) ss += (v - mean) * (v - mean);
  const double sd = std::sqrt(ss / (n - 1));
  if (values.front() == values.back() || !std::isfinite(sd)) return f;  // no spread: no fit
  // The likelihood equation for the scale: g(s) = mean - sum x e^{-x/s} / sum e^{-x/s} - s = 0,
  // x taken from the smallest value (every weight <= 1, the smallest's 1: no overflow). g > 0 as
  // s -> 0 (the weighted mean tends to the smallest value) and g < 0 for s >= 10 sd: bisect.
  const double least = values.front();
  auto g = [&](double scale) {
    double sw = 0, swx = 0;
    for (double v : values) {
      const double w = std::exp(-(v - least) / scale);
      sw += w, swx += w * (v - least);
    }
    return (mean - least) - swx / sw - scale;
  };
  double lo = 1e-6 * sd, hi = 10 * sd;
  if (!(g(lo) > 0 && g(hi) < 0)) return f;
  for (int k = 0; k < 200; ++k) {
    const double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) break;
    (g(mid) > 0 ? lo : hi) = mid;
  }
  f.scale = 0.5 * (lo + hi);
  double sw = 0;
  for (double v : values) sw += std::exp(-(v - least) / f.scale);
  f.loc = least - f.scale * std::log(sw / n);
  // Anderson-Darling on the fitted F, values ascending: A^2 = -n - (1/n) sum (2i - 1)
  // [ln F(x_(i)) + ln(1 - F(x_(n+1-i)))].
  std::vector<double> u(values.size());
  for (std::size_t i = 0; i < u.size(); ++i)
    u[i] = std::exp(-std::exp(-(values[i] - f.loc) / f.scale));
  const double tiny = 1e-300;
  double a2 = 0;
  const std::size_t m = u.size();
  for (std::size_t i = 0; i < m; ++i)
    a2 += (2.0 * i + 1) *
          (std::log(std::max(u[i], tiny)) + std::log(std::max(1 - u[m - 1 - i], tiny)));
  a2 = -n - a2 / n;
  f.ad = a2 * (1 + 0.2 / std::sqrt(n));
  f.p999 = f.loc - f.scale * std::log(-std::log(0.999));
  return f;
}

DafSummary Summarise(const std::vector<double>& values) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  DafSummary s;
  for (const storage::DafStatisticField& f : storage::kDafStatisticFields) s.*f.value = nan;
  s.n = static_cast<long>(values.size());
  if (s.n == 0) return s;
  double sum = 0;
  for (double v : values) sum += v;
  s.mean = sum / static_cast<double>(s.n);
  if (s.n > 1) {
    double ss = 0;
    for (double v : values) ss += (v - s.mean) * (v - s.mean);
    s.std = std::sqrt(ss / static_cast<double>(s.n - 1));
    const double half = StudentT975(s.n - 1) * s.std / std::sqrt(static_cast<double>(s.n));
    s.ci95_low = s.mean - half;
    s.ci95_high = s.mean + half;
  }
  std::vector<double> sorted = values;
  std::sort(sorted.begin(), sorted.end());
  s.p50 = Quantile(sorted, 0.50);
  s.p90 = Quantile(sorted, 0.90);
  s.p95 = Quantile(sorted, 0.95);
  s.p99 = Quantile(sorted, 0.99);
  s.max = sorted.back();
  long low, high, upper;
  OrderStatisticBounds(s.n, 0.95, 0.95, &low, &high, &upper);
  if (low >= 0) s.p95_ci_low = sorted[low];
  if (high >= 0) s.p95_ci_high = sorted[high];
  if (upper >= 0) s.p95_upper95 = sorted[upper];
  const GumbelFit gumbel = FitGumbelSorted(sorted);
  s.gumbel_loc = gumbel.loc, s.gumbel_scale = gumbel.scale;
  s.gumbel_ad = gumbel.ad, s.gumbel_p999 = gumbel.p999;
  return s;
}

}  // namespace bridgemc::study

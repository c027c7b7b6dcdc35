#include "daf_statistics.hpp"

#include <algorithm>
#include <boost/math/distributions/students_t.hpp>
#include <cmath>
#include <limits>

namespace bridgemc::study {

double StudentT975(long dof) {
  return boost::math::quantile(
      boost::math::students_t_distribution<double>(static_cast<double>(dof)), 0.975);
}

double Quantile(const std::vector<double>& sorted, double p) {
  if (sorted.empty()) return std::numeric_limits<double>::quiet_NaN();
  const double h = (static_cast<double>(sorted.size()) - 1) * p;
  const std::size_t j = static_cast<std::size_t>(std::floor(h));
  if (j + 1 >= sorted.size()) return sorted.back();
  return sorted[j] + (h - static_cast<double>(j)) * (sorted[j + 1] - sorted[j]);
}

DafSummary Summarise(const std::vector<double>& values) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  DafSummary s{0, nan, nan, nan, nan, nan, nan, nan, nan, nan};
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
  return s;
}

}  // namespace bridgemc::study

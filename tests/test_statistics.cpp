// The statistics daf_stats shows, and the stopping rule's independence from arrival order.
#include <catch2/catch.hpp>
#include <cmath>
#include <numeric>
#include <random>

#include <boost/math/distributions/binomial.hpp>

#include "cell_stopper.hpp"
#include "daf_statistics.hpp"
#include "study_helpers.hpp"

using namespace bridgemc::study;

TEST_CASE("quantiles interpolate linearly between order statistics (type 7)", "[unit]") {
  const std::vector<double> v = {1, 2, 3, 4};
  CHECK(Quantile(v, 0.0) == 1.0);
  CHECK(Quantile(v, 0.5) == 2.5);
  CHECK(Quantile(v, 0.9) == Approx(3.7));  // h = 2.7: 3 + 0.7 (4 - 3)
  CHECK(Quantile(v, 1.0) == 4.0);
  CHECK(Quantile({5.0}, 0.95) == 5.0);
  // numpy.percentile([3, 1, 4, 1, 5, 9, 2, 6], [50, 90, 95, 99]) = 3.5, 6.9, 7.95, 8.79
  const DafSummary s = Summarise({3, 1, 4, 1, 5, 9, 2, 6});
  CHECK(s.p50 == Approx(3.5));
  CHECK(s.p90 == Approx(6.9));
  CHECK(s.p95 == Approx(7.95));
  CHECK(s.p99 == Approx(8.79));
  CHECK(s.max == 9.0);
  CHECK(s.mean == Approx(3.875));
  CHECK(s.std == Approx(2.748376).epsilon(1e-6));  // sample std, divisor n - 1
}

TEST_CASE("the confidence interval uses Student's t", "[unit]") {
  // Tables: t(0.975, 1) = 12.7062, (10) 2.22814, (30) 2.04227, (63) 1.99834, (1000) 1.96234.
  CHECK(StudentT975(1) == Approx(12.7062).epsilon(1e-5));
  CHECK(StudentT975(10) == Approx(2.22814).epsilon(1e-5));
  CHECK(StudentT975(30) == Approx(2.04227).epsilon(1e-5));
  CHECK(StudentT975(63) == Approx(1.99834).epsilon(1e-5));
  CHECK(StudentT975(1000) == Approx(1.96234).epsilon(1e-5));
  const DafSummary s = Summarise({1.1, 1.3, 1.2, 1.4});
  const double half = 3.18245 * s.std / 2;  // t(0.975, 3) s / sqrt(4)
  CHECK(s.ci95_high - s.mean == Approx(half).epsilon(1e-5));
  CHECK(s.mean - s.ci95_low == Approx(half).epsilon(1e-5));
  CHECK(std::isnan(Summarise({1.0}).std));
  CHECK(Summarise({}).n == 0);
}

TEST_CASE("the stopping rule decides on the prefix, whatever the arrival order", "[unit]") {
  StoppingRule rule;
  rule.ci95_half_width = 0.02;
  rule.min_samples = 16;
  rule.check_every = 8;
  std::mt19937 rng(5);
  std::normal_distribution<double> daf(1.2, 0.08);
  std::vector<std::vector<double>> values(200);
  for (auto& v : values) v = {daf(rng), daf(rng)};
  std::vector<bool> ok(200, true);
  ok[7] = ok[30] = false;  // failed samples count in the prefix, not in the statistics

  CellStopper in_order(rule, 200, 2);
  int stop_at = -1;
  for (int i = 0; i < 200 && stop_at < 0; ++i) {
    if (in_order.Add(i, ok[i], ok[i] ? values[i] : std::vector<double>{}))
      stop_at = in_order.n_used();
  }
  REQUIRE(stop_at > 0);
  CHECK((stop_at - 16) % 8 == 0);
  // Independently: at n_used the half-width is below the target at both points, and at the
  // checkpoint before it is not.
  auto half_width = [&](int n, int point) {
    std::vector<double> x;
    for (int i = 0; i < n; ++i)
      if (ok[i]) x.push_back(values[i][point]);
    const DafSummary s = Summarise(x);
    return s.ci95_high - s.mean;
  };
  CHECK(std::max(half_width(stop_at, 0), half_width(stop_at, 1)) <= 0.02);
  CHECK(std::max(half_width(stop_at - 8, 0), half_width(stop_at - 8, 1)) > 0.02);

  for (int trial = 0; trial < 5; ++trial) {
    std::vector<int> order(200);
    std::iota(order.begin(), order.end(), 0);
    std::shuffle(order.begin(), order.end(), rng);
    CellStopper shuffled(rule, 200, 2);
    for (int i : order) shuffled.Add(i, ok[i], ok[i] ? values[i] : std::vector<double>{});
    CHECK(shuffled.n_used() == stop_at);
    CHECK_FALSE(shuffled.Needs(stop_at));
    CHECK(shuffled.Needs(stop_at - 1));
  }
}

TEST_CASE("road seeding by sample: road k is one profile in every cell, by cell: its own",
          "[study]") {
  // Common random numbers: under by_sample, sample k of every cell draws the same phases (and a
  // log-uniform A_r from the same uniform), so the cells differ only by what they vary. Under
  // by_cell (files of bridgemc <= 0.2) each cell draws its own. A new study's resolved
  // configuration says by_sample; one without the key is read as by_cell.
  using namespace bridgemc::study;
  nlohmann::json j = studytest::Study(4, {"B", "C"}, {60.0, 100.0});
  j["road_seeding"] = "by_sample";
  const StudyConfig crn = ParseStudyConfig(j);
  j.erase("road_seeding");
  const StudyConfig old = ParseStudyConfig(j);
  CHECK(old.seeding == RoadSeeding::kByCell);
  const auto cells = EnumerateCells(crn);
  REQUIRE(cells.size() == 4);
  const bridgemc::CaseRunner runner(crn.base);
  auto phases = [&](const StudyConfig& c, const Cell& cell, int k) {
    return bridgemc::DrawRoadSample(c.base.road, runner.terms(), 1.0, RandomFor(c, cell, k)).left;
  };
  for (int k = 0; k < 4; ++k) {
    for (const Cell& cell : cells) CHECK(phases(crn, cell, k) == phases(crn, cells[0], k));
    CHECK(phases(old, cells[1], k) != phases(old, cells[0], k));
    CHECK(phases(old, cells[0], k) != phases(crn, cells[0], k));
  }
  CHECK(phases(crn, cells[0], 0) != phases(crn, cells[0], 1));
  // The resolved configuration of a new study holds the scheme, so a resume reads it back.
  nlohmann::json unresolved = j;
  unresolved["base"] = testutil::Source("examples/paper.json");
  const auto resolved = ResolveStudyJson(unresolved, ".");
  CHECK(resolved["road_seeding"] == "by_sample");
  CHECK(ParseStudyConfig(resolved).seeding == RoadSeeding::kBySample);
  j["road_seeding"] = "by_road";
  CHECK_THROWS_WITH(ParseStudyConfig(j),
                    Catch::Contains("road_seeding: must be \"by_cell\" or \"by_sample\""));
  j.erase("road_seeding");
  j["roughness"] = "log_normal";
  CHECK_THROWS_WITH(ParseStudyConfig(j),
                    Catch::Contains("roughness: must be \"class_mean\" or \"log_uniform\""));
}

TEST_CASE("the p95's order-statistic bounds cover the true p95 as often as the binomial says",
          "[unit]") {
  // 4000 synthetic cells of n exponential samples (true p95 = ln 20): the two-sided interval
  // holds the true p95 in a share of them within 3.5 binomial standard deviations of its exact
  // coverage P(r < B <= s), B ~ binomial(n, 0.95), which is >= 95 %; the characteristic value
  // (one-sided) lies above it within the same band of its exact P(B <= k) >= 95 %.
  using namespace bridgemc::study;
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double truth = std::log(20.0);
  for (long n : {100L, 200L, 1000L}) {
    long low, high, upper;
    OrderStatisticBounds(n, 0.95, 0.95, &low, &high, &upper);
    REQUIRE(low >= 0);
    REQUIRE(high > low);
    REQUIRE(upper >= 0);
    const boost::math::binomial_distribution<double> b(static_cast<double>(n), 0.95);
    const double two_sided = boost::math::cdf(b, static_cast<double>(high)) -
                             boost::math::cdf(b, static_cast<double>(low));
    const double one_sided = boost::math::cdf(b, static_cast<double>(upper));
    CHECK(two_sided >= 0.95);
    CHECK(one_sided >= 0.95);
    const int trials = 4000;
    int covered = 0, below = 0;
    std::vector<double> x(n);
    for (int t = 0; t < trials; ++t) {
      for (auto& v : x) v = -std::log(1.0 - u(rng));
      const DafSummary s = Summarise(x);
      if (s.p95_ci_low <= truth && truth <= s.p95_ci_high) ++covered;
      if (truth <= s.p95_upper95) ++below;
    }
    auto band = [&](double p) { return 3.5 * std::sqrt(p * (1 - p) / trials); };
    INFO("n = " << n << ": two-sided " << covered << " of " << trials << " (exact " << two_sided
                << "), one-sided " << below << " (exact " << one_sided << ")");
    CHECK(std::abs(covered / double(trials) - two_sided) <= band(two_sided));
    CHECK(std::abs(below / double(trials) - one_sided) <= band(one_sided));
  }
  // Too few samples for a bound: NaN, not a number that claims a confidence it has not.
  const DafSummary small = Summarise(std::vector<double>(58, 1.0));
  CHECK(std::isnan(small.p95_upper95));
  CHECK(std::isnan(Summarise(std::vector<double>(20, 1.0)).p95_ci_high));
  CHECK(!std::isnan(Summarise(std::vector<double>(59, 1.0)).p95_upper95));
  // The two-sided interval needs 1 - 0.95^n >= 97.5 %: n >= 72.
  CHECK(std::isnan(Summarise(std::vector<double>(71, 1.0)).p95_ci_high));
  CHECK(!std::isnan(Summarise(std::vector<double>(72, 1.0)).p95_ci_high));
}

namespace {
// x = loc - scale ln(-ln u): a Gumbel draw by inversion (std::mt19937_64, not the engine's Philox).
std::vector<double> GumbelDraws(std::mt19937_64& g, int n, double loc, double scale) {
  std::uniform_real_distribution<double> u(1e-300, 1.0);
  std::vector<double> x(n);
  for (double& v : x) v = loc - scale * std::log(-std::log(u(g)));
  return x;
}
}  // namespace

TEST_CASE("the Gumbel fit recovers its distribution and its A*^2 rejects at the stated rate",
          "[physics]") {
  std::mt19937_64 g(17);
  // Maximum likelihood on 20000 draws of loc 1.3, scale 0.12: the estimates' sd are 1.05 and
  // 0.78 scale / sqrt(n) (Fisher information), 8.9e-4 and 6.6e-4; held to 4 sd.
  const GumbelFit f = FitGumbel(GumbelDraws(g, 20000, 1.3, 0.12));
  CHECK(f.loc == Approx(1.3).margin(4 * 8.9e-4));
  CHECK(f.scale == Approx(0.12).margin(4 * 6.6e-4));
  // The 0.999 quantile from the fit against the closed form of the true distribution:
  // q = 1.3 - 0.12 ln(-ln 0.999) = 2.1288; its sd from the estimates' (delta method) ~5e-3.
  CHECK(f.p999 == Approx(1.3 - 0.12 * std::log(-std::log(0.999))).margin(0.02));
  // Stephens' 5 % point of A*^2 with both parameters estimated, 0.757: over 2000 Gumbel samples
  // of n = 50 and of n = 200 the fit is rejected at a rate within 3.5 binomial sd (0.017) of 5 %.
  for (int n : {50, 200}) {
    int rejected = 0;
    for (int r = 0; r < 2000; ++r)
      rejected += FitGumbel(GumbelDraws(g, n, 1.3, 0.12)).ad > kGumbelAd5;
    INFO("n = " << n << ": rejected " << rejected << " of 2000");
    CHECK(std::abs(rejected / 2000.0 - 0.05) < 3.5 * std::sqrt(0.05 * 0.95 / 2000));
  }
  // And the test has power: uniform samples of n = 200 (no tail at all) are rejected nearly
  // always, a normal's (a lighter tail) more often than 5 %.
  std::uniform_real_distribution<double> uni(1.0, 1.5);
  std::normal_distribution<double> normal(1.3, 0.1);
  int uniform_rejected = 0, normal_rejected = 0;
  for (int r = 0; r < 200; ++r) {
    std::vector<double> a(200), b(200);
    for (double& v : a) v = uni(g);
    for (double& v : b) v = normal(g);
    uniform_rejected += FitGumbel(a).ad > kGumbelAd5;
    normal_rejected += FitGumbel(b).ad > kGumbelAd5;
  }
  CHECK(uniform_rejected > 190);
  CHECK(normal_rejected > 30);
  // Too few samples, or none that differ: no fit.
  CHECK(std::isnan(FitGumbel({1, 2, 3}).loc));
  CHECK(std::isnan(FitGumbel(std::vector<double>(20, 1.2)).scale));
  const DafSummary s = Summarise(GumbelDraws(g, 100, 1.3, 0.12));
  CHECK(std::isfinite(s.gumbel_ad));
}

TEST_CASE("the stopping rule on the p95's interval stops where the interval first fits", "[unit]") {
  // Exponential DAF excesses of two effects (a heavy-ish tail); the rule: the p95's two-sided
  // order-statistic interval narrower than 0.1 at both. Checked independently: the interval's
  // indices from the binomial written out (not OrderStatisticBounds), at every checkpoint.
  StoppingRule rule;
  rule.p95_ci_width = 0.1;
  rule.min_samples = 32;
  rule.check_every = 16;
  std::mt19937_64 g(23);
  std::exponential_distribution<double> ex(1 / 0.08);
  const int budget = 4000;
  std::vector<std::vector<double>> values(budget);
  for (auto& v : values) v = {1 + ex(g), 1 + 0.7 * ex(g)};
  auto width = [&](int n, int e) {
    std::vector<double> x;
    for (int i = 0; i < n; ++i) x.push_back(values[i][e]);
    std::sort(x.begin(), x.end());
    // P(B <= k) for B ~ binomial(n, 0.95), summed from the pmf in logs.
    auto cdf = [&](int k) {
      double c = 0;
      for (int j = 0; j <= k; ++j)
        c += std::exp(std::lgamma(n + 1.0) - std::lgamma(j + 1.0) - std::lgamma(n - j + 1.0) +
                      j * std::log(0.95) + (n - j) * std::log(0.05));
      return c;
    };
    int r = -1, s = -1;
    for (int k = 0; k < n; ++k) {
      const double c = cdf(k);
      if (c <= 0.025) r = k;
      if (s < 0 && c >= 0.975) s = k;
    }
    return r < 0 || s < 0 ? 1e9 : x[s] - x[r];
  };
  CellStopper stopper(rule, budget, 2);
  int stop_at = -1;
  for (int i = 0; i < budget && stop_at < 0; ++i)
    if (stopper.Add(i, true, values[i])) stop_at = stopper.n_used();
  REQUIRE(stop_at > 72);  // the interval exists from n = 72
  CHECK((stop_at - 32) % 16 == 0);
  CHECK(std::max(width(stop_at, 0), width(stop_at, 1)) <= 0.1);
  for (int n = 32; n < stop_at; n += 16) CHECK(std::max(width(n, 0), width(n, 1)) > 0.1);
  // Both criteria together: the later of the two stops.
  rule.ci95_half_width = 0.004;  // reached near n = (1.96 x 0.08 / 0.004)^2 = 1537
  CellStopper both(rule, budget, 2);
  int both_at = -1;
  for (int i = 0; i < budget && both_at < 0; ++i)
    if (both.Add(i, true, values[i])) both_at = both.n_used();
  CHECK(both_at > stop_at);
}

TEST_CASE("the samples a pilot says a cell needs give the intervals asked for", "[unit]") {
  // Gumbel DAFs (loc 1.1, scale 0.05: the spread of a rough-road cell): with the n that
  // SamplesForP95Interval gives for a p95 interval 0.03 wide, 300 synthetic cells of n samples
  // have a median interval width (Summarise's, the stored one) within 10 % of 0.03; with the n
  // of SamplesForMeanInterval for +- 0.004, a median half-width within 5 % of it. A normal law
  // of the same spread would ask 2.7 times fewer samples for the p95 (its interval 1.6 times
  // too wide): the test tells the two apart.
  using namespace bridgemc::study;
  const double loc = 1.1, scale = 0.05, sd = scale * M_PI / std::sqrt(6.0);
  const long n_p95 = SamplesForP95Interval(scale, 0.03, MinSamplesForP95Interval());
  const long n_mean = SamplesForMeanInterval(sd, 0.004);
  CHECK(n_p95 > 500);
  CHECK(n_p95 < 1500);
  CHECK(SamplesForP95Interval(scale, 1.0, MinSamplesForP95Interval()) == 72);
  CHECK(SamplesForP95Interval(0.0, 0.03, 72) == 0);
  std::mt19937_64 rng(2027);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  auto median_of = [&](long n, auto what) {
    std::vector<double> widths, x(n);
    for (int t = 0; t < 300; ++t) {
      for (auto& v : x) v = loc - scale * std::log(-std::log(u(rng)));
      widths.push_back(what(Summarise(x)));
    }
    std::nth_element(widths.begin(), widths.begin() + 150, widths.end());
    return widths[150];
  };
  const double p95_width =
      median_of(n_p95, [](const DafSummary& s) { return s.p95_ci_high - s.p95_ci_low; });
  CHECK(p95_width == Approx(0.03).epsilon(0.10));
  const double half = median_of(n_mean, [](const DafSummary& s) { return s.ci95_high - s.mean; });
  CHECK(half == Approx(0.004).epsilon(0.05));
}

TEST_CASE("a cell's expected samples: from its prefix's spread, then where it stopped", "[unit]") {
  // Normal DAFs of sd 0.08 and the rule +- 0.01 on the mean: (1.96 x 0.08 / 0.01)^2 = 246 samples
  // in truth. From min_samples on, Expected() estimates it from the prefix (within 25 % of 246
  // at 64 samples, a checkpoint, within [prefix, budget]); before min_samples it is the budget;
  // once stopped, n_used, which lies within 25 % of 246 too. A rule on the p95's interval asks
  // for at least the 72 it needs.
  using namespace bridgemc::study;
  StoppingRule rule;
  rule.ci95_half_width = 0.01;
  rule.min_samples = 32;
  rule.check_every = 16;
  std::mt19937 rng(11);
  std::normal_distribution<double> daf(1.3, 0.08);
  CellStopper cell(rule, 1000, 1);
  for (int i = 0; i < 31; ++i) cell.Add(i, true, {daf(rng)});
  CHECK(cell.Expected() == 1000);
  int i = 31;
  for (; i < 64; ++i) cell.Add(i, true, {daf(rng)});
  const long early = cell.Expected();
  CHECK((early - 32) % 16 == 0);
  CHECK(early == Approx(246).epsilon(0.25));
  while (!cell.stopped()) cell.Add(i++, true, {daf(rng)});
  CHECK(cell.Expected() == cell.n_used());
  CHECK(cell.n_used() == Approx(246).epsilon(0.25));
  StoppingRule p95;
  p95.p95_ci_width = 10.0;  // met at once: the interval's 72 samples are what it needs
  p95.min_samples = 32;
  p95.check_every = 8;
  CellStopper wide(p95, 500, 1);
  for (int k = 0; k < 40; ++k) wide.Add(k, true, {daf(rng)});
  CHECK(wide.Expected() == 72);
  CellStopper off(StoppingRule{}, 300, 1);
  for (int k = 0; k < 100; ++k) off.Add(k, true, {daf(rng)});
  CHECK(off.Expected() == 300);
}

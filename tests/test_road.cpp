// The road: ISO 8608 mapping, the FFT grid against the series, the spectrum of the generated
// profiles (variance, Welch PSD against ISO's G_d and its n^-2 slope), the tyre patch, and the
// counter-based phases.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <unsupported/Eigen/FFT>

#include "bridgemc/road_config.hpp"
#include "bridgemc/road_phases.hpp"
#include "bridgemc/road_sample.hpp"
#include "road/road_profile.hpp"

using namespace bridgemc;
using namespace bridgemc::internal;

TEST_CASE("ISO 8608 classes map onto A_r through G_d = 2 S", "[unit]") {
  // G_d(n) = 2 A_r (2 pi n)^-2 must equal G_d(0.1) (n / 0.1)^-2: A_r = 0.02 pi^2 G_d(0.1).
  for (const IsoClass& c : IsoClasses()) {
    const double ar = ArFromGd(c.gd_0_1);
    const double n = 0.37;
    CHECK(2 * ar * std::pow(2 * std::numbers::pi * n, -2) ==
          Approx(c.gd_0_1 * std::pow(n / 0.1, -2)).epsilon(1e-12));
    CHECK(ClassifyAr(ar) == std::string(1, c.name));
    double lo, hi;
    IsoClassArRange(c, &lo, &hi);
    CHECK(hi / lo == Approx(4.0));
    CHECK(ClassifyAr(lo * 1.0001) == std::string(1, c.name));
    CHECK(ClassifyAr(hi * 0.9999) == std::string(1, c.name));
  }
  CHECK(ArFromGd(256e-6) == Approx(5.0532e-5).epsilon(1e-4));
  CHECK(ClassifyAr(150e-6) == "D");  // the paper's "bad" road: G_d(0.1) = 760e-6 m^3
  CHECK(ClassifyAr(0.0) == "smooth");
  RoadConfig r;
  r.iso_class = "c";
  CHECK(r.EffectiveAr() == ArFromGd(256e-6));
  CHECK(r.EffectiveTerms(78.0) == 442);  // 442 / 156 m = 2.833 cycles/m >= 2.83
  CHECK(r.EffectivePeriod(78.0) == 156.0);
}

TEST_CASE("the FFT grid reproduces the series within 1e-4 of its standard deviation",
          "[unit][physics]") {
  const int N = 442;
  const double Lc = 156.0, ar = 5e-5;
  for (double patch : {0.0, 0.25}) {
    RoadProfile road(N, Lc, patch);
    const std::vector<double> phases = SampleRandom(11, 2, 3).Phases(SampleRandom::kPhaseLeft, N);
    road.Build(ar, phases.data());
    double sd_slope2 = 0;
    for (int i = 1; i <= N; ++i) {
      const double k = 2 * std::numbers::pi * i / Lc;
      sd_slope2 += 0.5 * std::pow(road.Amplitude(i) * k, 2);
    }
    const double sd = std::sqrt(road.Variance()), sd_slope = std::sqrt(sd_slope2);
    double err = 0, err_slope = 0;
    for (int s = 0; s < 3000; ++s) {
      const double x = -40.0 + 240.0 * s / 3000.0 + 0.00123 * s;  // the approach and beyond L_c
      double r, dr, r0, dr0;
      road.Evaluate(x, &r, &dr);
      RoadProfile::DirectSum(ar, Lc, patch, phases.data(), N, x, &r0, &dr0);
      err = std::max(err, std::abs(r - r0));
      err_slope = std::max(err_slope, std::abs(dr - dr0));
    }
    INFO("patch " << patch << ": max error " << err / sd << " sd, slope " << err_slope / sd_slope
                  << " sd");
    CHECK(err < 1e-4 * sd);
    CHECK(err_slope < 2e-3 * sd_slope);
  }
}

TEST_CASE("the grid is exact at the seams of its period, a hair either side included", "[unit]") {
  // Regression: at 93 km/h a wheel stood at x = -8.9e-16; the wrapped grid index was right but its
  // local coordinate was the whole period, and the run diverged. Every x near a multiple of L_c.
  const int N = 442;
  const double Lc = 156.0, ar = 1e-4;
  RoadProfile road(N, Lc, 0.0);
  const std::vector<double> phases = SampleRandom(3, 0, 0).Phases(SampleRandom::kPhaseLeft, N);
  road.Build(ar, phases.data());
  const double sd = std::sqrt(road.Variance());
  for (int k = -3; k <= 3; ++k) {
    for (double eps : {0.0, 1e-16, -1e-16, 8.9e-16, -8.9e-16, 1e-12, -1e-12, 1e-9, -1e-9}) {
      const double x = k * Lc + eps;
      double r, dr, r0, dr0;
      road.Evaluate(x, &r, &dr);
      RoadProfile::DirectSum(ar, Lc, 0.0, phases.data(), N, x, &r0, &dr0);
      INFO("x = " << x);
      CHECK(std::abs(r - r0) < 1e-4 * sd);
    }
  }
  for (double x : {-8.881784197001252e-16, -0.0, -5e-324}) {
    double r, dr;
    road.Evaluate(x, &r, &dr);
    CHECK(std::abs(r) < 10 * sd);
  }
}

TEST_CASE("over 200 seeds the profile variance is the integral of its one-sided density",
          "[physics]") {
  // Var r = sum_i G_d(n_i) dn over the N terms (G_d = 2 S one-sided), with S from A_r alone: the
  // generator must not lose a factor 2 between one- and two-sided densities, nor the FFT's 1/M.
  const int N = 442;
  const double Lc = 156.0, ar = ArFromGd(256e-6), n0 = 1 / (2 * std::numbers::pi);
  double target = 0;
  for (int i = 1; i <= N; ++i) {
    const double n = i / Lc;
    target += 2 * ar * std::pow(n / n0, -2) / Lc;
  }
  RoadProfile road(N, Lc, 0.0);
  double sum = 0, sum2 = 0;
  long count = 0;
  for (int seed = 0; seed < 200; ++seed) {
    const std::vector<double> ph = SampleRandom(1234, 0, seed).Phases(SampleRandom::kPhaseLeft, N);
    road.Build(ar, ph.data());
    for (double x = 0; x < 78.0; x += 0.05) {  // over the deck only: half a period
      double r, dr;
      road.Evaluate(x, &r, &dr);
      sum += r;
      sum2 += r * r;
      ++count;
    }
  }
  const double var = sum2 / count - std::pow(sum / count, 2);
  INFO("variance " << var << " m^2, integral of G_d " << target << " m^2");
  CHECK(var == Approx(target).epsilon(0.03));
}

TEST_CASE("a Welch estimate of the PSD follows ISO's G_d(n) and its n^-2 slope", "[physics]") {
  // One-sided PSD of 200 class-C profiles, Hann-windowed segments of 512 samples at 0.05 m
  // (25.6 m, 50 % overlap), against G_d(n) = 256e-6 (n / 0.1)^-2 m^3 between 0.15 and 2 cycles/m:
  // the Hann main lobe is +-2 bins wide, so the lowest bins carry leakage from the steeper end.
  const int N = 442, seg = 512;
  const double Lc = 156.0, dx = 0.05, gd = 256e-6;
  RoadProfile road(N, Lc, 0.0);
  Eigen::FFT<double> fft;
  std::vector<double> w(seg), buf(seg), psd(seg / 2 + 1, 0.0);
  double wsum2 = 0;
  for (int i = 0; i < seg; ++i) {
    w[i] = 0.5 - 0.5 * std::cos(2 * std::numbers::pi * i / seg);
    wsum2 += w[i] * w[i];
  }
  std::vector<std::complex<double>> spec;
  int segments = 0;
  for (int seed = 0; seed < 200; ++seed) {
    const std::vector<double> ph = SampleRandom(99, 1, seed).Phases(SampleRandom::kPhaseLeft, N);
    road.Build(ArFromGd(gd), ph.data());
    const int total = static_cast<int>(Lc / dx);
    for (int start = 0; start + seg <= total; start += seg / 2) {
      for (int i = 0; i < seg; ++i) {
        double r, dr;
        road.Evaluate((start + i) * dx, &r, &dr);
        buf[i] = r * w[i];
      }
      fft.fwd(spec, buf);
      for (int k = 1; k <= seg / 2; ++k) psd[k] += 2 * std::norm(spec[k]) * dx / wsum2;
      ++segments;
    }
  }
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int points = 0;
  for (int k = 1; k <= seg / 2; ++k) {
    const double n = k / (seg * dx);
    if (n < 0.15 || n > 2.0) continue;
    const double g = psd[k] / segments;
    CHECK(g == Approx(gd * std::pow(n / 0.1, -2)).epsilon(0.15));  // ~2200 averages: ~4 % noise
    sx += std::log(n), sy += std::log(g), sxx += std::log(n) * std::log(n),
        sxy += std::log(n) * std::log(g);
    ++points;
  }
  const double slope = (points * sxy - sx * sy) / (points * sxx - sx * sx);
  INFO("fitted slope " << slope << " over " << points << " bins");
  CHECK(slope == Approx(-2.0).margin(0.05));
}

TEST_CASE("a tyre patch averages the road under it", "[unit][physics]") {
  const int N = 200;
  const double Lc = 100.0, ar = 1e-4, l = 0.3;
  const std::vector<double> ph = SampleRandom(5, 0, 0).Phases(SampleRandom::kPhaseLeft, N);
  for (double x : {3.0, 41.7, -12.2}) {
    double rp, drp;
    RoadProfile::DirectSum(ar, Lc, l, ph.data(), N, x, &rp, &drp);
    // Simpson's rule of the point profile over [x - l/2, x + l/2].
    const int m = 2000;
    double s = 0;
    for (int i = 0; i <= m; ++i) {
      double r, dr;
      RoadProfile::DirectSum(ar, Lc, 0.0, ph.data(), N, x - l / 2 + l * i / m, &r, &dr);
      s += (i == 0 || i == m ? 1 : (i % 2 ? 4 : 2)) * r;
    }
    CHECK(rp == Approx(s / (3 * m)).margin(1e-9));
  }
}

TEST_CASE("road phases depend on (seed, cell, sample) only", "[unit]") {
  const SampleRandom a(42, 3, 17), b(42, 3, 17);
  const auto pa = a.Phases(SampleRandom::kPhaseLeft, 500),
             pb = b.Phases(SampleRandom::kPhaseLeft, 500);
  CHECK(pa == pb);
  CHECK(pa != SampleRandom(42, 3, 18).Phases(SampleRandom::kPhaseLeft, 500));
  CHECK(pa != SampleRandom(42, 4, 17).Phases(SampleRandom::kPhaseLeft, 500));
  CHECK(pa != SampleRandom(43, 3, 17).Phases(SampleRandom::kPhaseLeft, 500));
  CHECK(pa != a.Phases(SampleRandom::kPhaseRight, 500));
  // Uniform on [0, 2 pi): chi-square over 20 bins of 100000 draws (19 dof, 99.9 % point 43.8).
  std::vector<int> bins(20, 0);
  const SampleRandom u(7, 0, 0);
  for (std::uint32_t i = 0; i < 100000; ++i) {
    const double x = u.Uniform(SampleRandom::kRoughness, i);
    REQUIRE(x >= 0.0);
    REQUIRE(x < 1.0);
    ++bins[static_cast<int>(x * 20)];
  }
  double chi2 = 0;
  for (int c : bins) chi2 += std::pow(c - 5000.0, 2) / 5000.0;
  CHECK(chi2 < 43.8);
  // Independent tracks draw a second stream; shared tracks none.
  RoadConfig rc;
  rc.tracks = RoadTracks::kIndependent;
  const RoadSample s = DrawRoadSample(rc, 100, 1e-5, u);
  CHECK(s.right.size() == 100);
  CHECK(s.left != s.right);
  rc.tracks = RoadTracks::kShared;
  CHECK(DrawRoadSample(rc, 100, 1e-5, u).right.empty());
}

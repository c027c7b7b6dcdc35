// The continuous-beam basis against closed forms: simply supported single span (beta L = n pi)
// and the 24 + 30 + 24 m continuous beam (values given in the issue, five significant digits).
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "deck/beam_basis.hpp"

using bridgemc::internal::BeamBasis;
using bridgemc::internal::HermiteShape;

TEST_CASE("single-span beam modes converge to beta L = n pi at the Hermite rate",
          "[unit][physics]") {
  // Cubic Hermite elements overestimate beta^4 by about (k h)^4 / 720, so with 40 elements over
  // 10 m mode n is within (n pi / 40)^4 / 720 of n pi in beta^4 (5e-5 in beta for n = 8), and
  // halving h cuts the error by 2^4 = 16.
  const BeamBasis coarse({10.0}, 40, 8), fine({10.0}, 80, 8);
  for (int n = 1; n <= 8; ++n) {
    const double exact = std::pow(n * std::numbers::pi / 10.0, 4);
    const double e40 = coarse.lambda()(n - 1) / exact - 1, e80 = fine.lambda()(n - 1) / exact - 1;
    INFO("mode " << n << ": relative error " << e40 << " (40 elements), " << e80 << " (80)");
    CHECK(e40 > 0);  // a Rayleigh-Ritz bound
    CHECK(e40 < 1.5 * std::pow(n * std::numbers::pi / 40, 4) / 720);
    if (n >= 3) CHECK(e40 / e80 == Approx(16.0).epsilon(0.1));
  }
}

TEST_CASE("three-span continuous beam matches its frequency equation", "[unit][physics]") {
  // beta * 30 m for the first five modes; the given values carry 5 digits, hence 2e-5.
  const double expected[] = {3.5343, 4.3659, 4.8442, 6.9131, 8.2081};
  const BeamBasis b({24.0, 30.0, 24.0}, 40, 5);
  for (int n = 0; n < 5; ++n) {
    const double beta30 = 30.0 * std::pow(b.lambda()(n), 0.25);
    CHECK(beta30 == Approx(expected[n]).epsilon(2e-5));
  }
}

TEST_CASE("beam modes vanish at every support and carry the mesh", "[unit]") {
  const BeamBasis b({24.0, 30.0, 24.0}, 40, 10);
  const auto& N = b.nodal();
  // Supports at x = 0, 24, 54, 78 m are nodes 0, 40, 80, 120 (40 elements per span).
  const int supports[] = {0, 40, 80, 120};
  const double support_x[] = {0.0, 24.0, 54.0, 78.0};
  for (int k = 0; k < 4; ++k) {
    CHECK(b.node_x()[supports[k]] == Approx(support_x[k]).margin(1e-12));
    for (int i = 0; i < 10; ++i) CHECK(N(2 * supports[k], i) == 0.0);
  }
  // Locate puts a point inside its element, with s in [0, 1].
  int e;
  double s;
  b.Locate(24.0 + 7.5, &e, &s);
  CHECK(b.node_x()[e] <= 31.5);
  CHECK(b.node_x()[e + 1] >= 31.5);
  CHECK(s >= 0.0);
  CHECK(s <= 1.0);
}

TEST_CASE("Hermite shape functions interpolate values and slopes", "[unit]") {
  // A cubic is reproduced exactly: f = 1 + 2x - x^2 + 0.5x^3 on [0, h].
  const double h = 0.7;
  auto f = [](double x) { return 1 + 2 * x - x * x + 0.5 * x * x * x; };
  auto df = [](double x) { return 2 - 2 * x + 1.5 * x * x; };
  auto ddf = [](double x) { return -2 + 3 * x; };
  for (double s : {0.0, 0.3, 0.77, 1.0}) {
    const HermiteShape hs = HermiteShape::At(s, h);
    const double d[4] = {f(0), df(0), f(h), df(h)};
    double v = 0, dv = 0, ddv = 0;
    for (int a = 0; a < 4; ++a) v += hs.n[a] * d[a], dv += hs.dn[a] * d[a], ddv += hs.ddn[a] * d[a];
    CHECK(v == Approx(f(s * h)).margin(1e-12));
    CHECK(dv == Approx(df(s * h)).margin(1e-12));
    CHECK(ddv == Approx(ddf(s * h)).margin(1e-12));
  }
}

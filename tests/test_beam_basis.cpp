// The continuous-beam basis against closed forms: simply supported single span (beta L = n pi)
// and the 24 + 30 + 24 m continuous beam (values given in the issue, five significant digits).
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <vector>

#include "deck/beam_basis.hpp"
#include "deck/transverse_basis.hpp"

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

TEST_CASE("the static basis's elements across are exact for cubics, and their Gram matrices exact",
          "[unit]") {
  // transverse_basis.hpp: cubic Hermite elements across [0, b]. A cubic f is represented exactly
  // by its nodal values and slopes, so every value, derivative and integral of the expansion is
  // f's own (closed forms, to rounding); the constant 1 is the projection of the whole width's
  // indicator; the Legendre polynomials of degree <= 3 are represented exactly, degree 7 only
  // approximately (its interpolant's error is O(h^4), and not zero: the check can fail).
  using bridgemc::internal::TransverseBasis;
  const double b = 3.0;
  const TransverseBasis t = TransverseBasis::Elements(b, 6);
  REQUIRE(t.count() == 14);
  REQUIRE_FALSE(t.legendre());
  auto f = [](double y) { return y * y * y - 2 * y + 0.5; };
  auto df = [](double y) { return 3 * y * y - 2; };
  Eigen::VectorXd c(t.count());
  for (int j = 0; j <= 6; ++j) c(2 * j) = f(j * 0.5), c(2 * j + 1) = df(j * 0.5);
  std::vector<double> v(t.count()), d1(t.count()), d2(t.count());
  for (double y : {0.0, 0.2, 0.5, 1.37, 2.5, 2.99, 3.0}) {
    t.Evaluate(y, v.data(), d1.data(), d2.data());
    double sv = 0, s1 = 0, s2 = 0;
    for (int k = 0; k < t.count(); ++k) sv += c(k) * v[k], s1 += c(k) * d1[k], s2 += c(k) * d2[k];
    INFO("y = " << y);
    CHECK(sv == Approx(f(y)).epsilon(1e-12));
    CHECK(s1 == Approx(df(y)).epsilon(1e-12));
    CHECK(s2 == Approx(6 * y).margin(1e-12));
  }
  // Closed forms over [0, 3]: int f^2, int f''^2 = 12 b^3, int f' f' and int f'' f.
  auto F2 = [](double y) {  // antiderivative of f^2 = y^6 - 4 y^4 + y^3 + 4 y^2 - 2 y + 1/4
    return std::pow(y, 7) / 7 - 4 * std::pow(y, 5) / 5 + std::pow(y, 4) / 4 + 4 * y * y * y / 3 -
           y * y + y / 4;
  };
  auto D2 = [](double y) { return 9 * std::pow(y, 5) / 5 - 4 * y * y * y + 4 * y; };
  auto DF = [](double y) { return 6 * std::pow(y, 5) / 5 - 4 * y * y * y + 1.5 * y * y; };
  CHECK(c.dot(t.value_gram() * c) == Approx(F2(b) - F2(0)).epsilon(1e-12));
  CHECK(c.dot(t.curvature_gram() * c) == Approx(12 * b * b * b).epsilon(1e-12));
  CHECK(c.dot(t.slope_gram() * c) == Approx(D2(b) - D2(0)).epsilon(1e-12));
  CHECK(c.dot(t.curvature_value() * c) == Approx(DF(b) - DF(0)).epsilon(1e-12));
  // A strip's integral, its edges inside elements.
  auto Fi = [](double y) { return std::pow(y, 4) / 4 - y * y + y / 2; };
  CHECK(t.Integrals(0.7, 2.2).dot(c) == Approx(Fi(2.2) - Fi(0.7)).epsilon(1e-12));
  // The whole width's indicator projects onto the constant 1: values 1, slopes 0.
  const Eigen::VectorXd one = t.Project(t.Integrals(0, b));
  for (int j = 0; j <= 6; ++j) {
    CHECK(one(2 * j) == Approx(1.0).epsilon(1e-12));
    CHECK(one(2 * j + 1) == Approx(0.0).margin(1e-12));
  }
  // Legendre terms: degree <= 3 exact, degree 7 approximately (on 24 elements of 0.125 m: the
  // interpolant's O(h^4) error, measured 1.9e-3 of its largest value).
  const TransverseBasis legendre(b, 8), fine = TransverseBasis::Elements(b, 24);
  std::vector<double> lv(8), fv(fine.count());
  double worst_low = 0, worst_7 = 0, scale_7 = 0;
  for (const TransverseBasis* e : {&t, &fine}) {
    const Eigen::MatrixXd R = e->Represent(legendre);
    for (double y = 0; y <= b; y += 0.01) {
      e->Evaluate(y, fv.data(), nullptr, nullptr);
      legendre.Evaluate(y, lv.data(), nullptr, nullptr);
      for (int k = 0; k < 8; ++k) {
        double s = 0;
        for (int j = 0; j < e->count(); ++j) s += R(j, k) * fv[j];
        if (k <= 3) worst_low = std::max(worst_low, std::abs(s - lv[k]));
        if (k == 7 && e == &fine)
          worst_7 = std::max(worst_7, std::abs(s - lv[k])),
          scale_7 = std::max(scale_7, std::abs(lv[k]));
      }
    }
  }
  CHECK(worst_low < 1e-12);
  CHECK(worst_7 > 1e-6 * scale_7);
  CHECK(worst_7 < 0.01 * scale_7);
  // At an interior node the second derivative is the mean of its two elements' (invariant 3):
  // node 2's value function has y'' = -6 / h^2 at both sides, its slope function +4 / h at the
  // left element's end and -4 / h at the right's start (mean 0).
  t.Evaluate(1.0, v.data(), d1.data(), d2.data());
  const double h = 0.5;
  CHECK(d2[4] == Approx(-6 / (h * h)));
  CHECK(d2[5] == Approx(0.0).margin(1e-12));
  CHECK(d1[5] == Approx(1.0));
}

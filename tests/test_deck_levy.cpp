// The plate model against the exact Levy solution of a single span simply supported on two
// edges and free on two: isotropic (Leissa's table) and orthotropic (the paper's rigidities).
#include <catch2/catch.hpp>
#include <cmath>

#include "deck/ritz_plate.hpp"
#include "levy_reference.hpp"

using namespace bridgemc;
using namespace bridgemc::internal;

namespace {

DeckConfig SingleSpan(double a, double b, double Dx, double Dy, double Dxy, double nu,
                      double rho_h) {
  DeckConfig c;
  c.modes.count = 25;
  c.spans = {a};
  c.width = b;
  c.thickness = 1.0;
  c.density = rho_h;
  c.D_x = Dx;
  c.D_y = Dy;
  c.D_xy = Dxy;
  c.nu_xy = nu;
  c.modes.count = 8;
  return c;
}

}  // namespace

TEST_CASE("Levy reference reproduces Leissa's isotropic SS-F-SS-F square plate",
          "[unit][physics]") {
  // omega a^2 sqrt(rho h / D), nu = 0.3 (Leissa 1969); the table has five digits: 2e-5.
  const levy::Plate p{1.0, 1.0, 1.0, 1.0, 1.0, 0.35, 0.3};
  const std::vector<double> w = levy::Frequencies(p, 6, 80.0);
  const double leissa[] = {9.6314, 16.1348, 36.7256, 38.9450, 46.7381, 70.7401};
  REQUIRE(w.size() == 6);
  for (int i = 0; i < 6; ++i) CHECK(w[i] == Approx(leissa[i]).epsilon(2e-5));
}

TEST_CASE("isotropic square plate: Ritz within 0.1 % of Levy for eight modes", "[physics]") {
  const DeckConfig c = SingleSpan(1.0, 1.0, 1.0, 1.0, 0.35, 0.3, 1.0);
  const RitzPlate modes(c);
  const std::vector<double> exact =
      levy::Frequencies({1.0, 1.0, 1.0, 1.0, 1.0, 0.35, 0.3}, 8, 120.0);
  REQUIRE(exact.size() == 8);
  for (int i = 0; i < 8; ++i) CHECK(modes.omega()(i) == Approx(exact[i]).epsilon(1e-3));
}

TEST_CASE("orthotropic plate (paper rigidities, one 30 m span): Ritz within 0.1 % of Levy",
          "[physics]") {
  const double rho_h = 3265.0 * 0.212;
  const DeckConfig c = SingleSpan(30.0, 13.715, 2.41e9, 2.18e7, 1.14e8, 0.3, rho_h);
  const RitzPlate modes(c);
  const std::vector<double> exact = levy::Frequencies(
      {30.0, 13.715, rho_h, 2.41e9, 2.18e7, 1.14e8, 0.3}, 8, 2 * std::numbers::pi * 40);
  REQUIRE(exact.size() == 8);
  for (int i = 0; i < 8; ++i) {
    INFO("mode " << i + 1 << ": Ritz " << modes.omega()(i) << " rad/s, Levy " << exact[i]);
    CHECK(modes.omega()(i) == Approx(exact[i]).epsilon(1e-3));
  }
}

// The paper's deck: published frequencies, convergence of the Ritz basis, the width-uniform
// modes at nu_xy = 0 against the continuous beam, and the shapes themselves checked by
// quadrature (mass orthonormality, stiffness = omega^2) and on the support lines.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "deck/ritz_plate.hpp"
#include "deck/transverse_basis.hpp"

using namespace bridgemc;
using namespace bridgemc::internal;

namespace {

// Gauss points on every element of the longitudinal mesh (4 per element: exact for the
// degree-6 products of two cubics) and Gauss-Legendre across (exact for the polynomials).
struct Quadrature {
  std::vector<double> x, wx, y, wy;
  explicit Quadrature(const RitzPlate& m) {
    const double g[4] = {-0.8611363115940526, -0.3399810435848563, 0.3399810435848563,
                         0.8611363115940526};
    const double gw[4] = {0.3478548451374538, 0.6521451548625461, 0.6521451548625461,
                          0.3478548451374538};
    const auto& nodes = m.mesh_x();
    for (std::size_t e = 0; e + 1 < nodes.size(); ++e) {
      const double h = nodes[e + 1] - nodes[e];
      for (int q = 0; q < 4; ++q) {
        x.push_back(nodes[e] + 0.5 * h * (1 + g[q]));
        wx.push_back(0.5 * h * gw[q]);
      }
    }
    Eigen::VectorXd eta, w;
    GaussLegendre(m.config().basis.transverse_terms + 2, &eta, &w);
    for (int q = 0; q < eta.size(); ++q) {
      y.push_back(0.5 * m.width() * (1 + eta(q)));
      wy.push_back(0.5 * m.width() * w(q));
    }
  }
};

}  // namespace

// The paper's deck with its 25 modes (a deck alone has no speed or road to choose them from).
inline DeckConfig PaperDeck() {
  DeckConfig c;
  c.modes.count = 25;
  return c;
}

TEST_CASE("paper deck: first ten frequencies against the published list", "[physics]") {
  // Published (Rezaiguia & Laefer 2009), the sixth read as 8.77 Hz (docs/model.md). Modes 1-9 agree
  // within 1.5 %. Mode 10 (three longitudinal nodal lines) converges to 14.83 Hz, 1.58 % below
  // the published 15.07 Hz: the published list is a Ritz upper bound of a coarser transverse basis
  // (ours gives 15.36 Hz with 6 Legendre terms and 14.836 Hz with 8), so it is held to 1.6 %.
  const double published[] = {4.13, 5.45, 6.30, 7.59, 7.75, 8.77, 9.08, 11.26, 11.97, 15.07};
  const RitzPlate modes{PaperDeck()};
  const Eigen::VectorXd f = modes.frequencies_hz();
  for (int i = 0; i < 9; ++i) {
    INFO("mode " << i + 1 << ": " << f(i) << " Hz, published " << published[i]);
    CHECK(f(i) == Approx(published[i]).epsilon(0.015));
  }
  CHECK(f(9) == Approx(published[9]).epsilon(0.016));
  CHECK(f(9) == Approx(14.832).epsilon(2e-4));
}

TEST_CASE("paper deck: the default basis is converged to 0.05 %", "[physics]") {
  DeckConfig fine = PaperDeck();
  fine.basis.beam_modes = 60;
  fine.basis.transverse_terms = 16;
  fine.basis.elements_per_span = 80;
  const Eigen::VectorXd f = RitzPlate(PaperDeck()).frequencies_hz();
  const Eigen::VectorXd g = RitzPlate(fine).frequencies_hz();
  for (int i = 0; i < 10; ++i) {
    INFO("mode " << i + 1 << ": default " << f(i) << " Hz, refined " << g(i) << " Hz");
    CHECK(std::abs(f(i) - g(i)) / g(i) < 5e-4);
  }
}

TEST_CASE("paper deck with nu_xy = 0: width-uniform modes are the continuous beam's", "[physics]") {
  // With nu_xy = 0 the free edges carry no moment under a uniform curvature, so X(x) * 1 is an
  // exact plate mode: f = beta^2 sqrt(D_x / rho h) / (2 pi) with the 24 + 30 + 24 m beam's
  // beta * 30 m (5 digits given, so 1e-4 in f).
  DeckConfig c;
  c.nu_xy = 0.0;
  c.modes.count = 40;
  const RitzPlate modes(c);
  const Eigen::VectorXd f = modes.frequencies_hz();
  const double beta30[] = {3.5343, 4.3659, 4.8442, 6.9131, 8.2081};
  int found = 0;
  for (double b30 : beta30) {
    const double beta = b30 / 30.0;
    const double expected =
        beta * beta * std::sqrt(c.D_x / c.mass_per_area()) / (2 * std::numbers::pi);
    int best = 0;
    for (int i = 1; i < modes.count(); ++i) {
      if (std::abs(f(i) - expected) < std::abs(f(best) - expected)) best = i;
    }
    INFO("beam beta*30 = " << b30 << ": expected " << expected << " Hz, nearest mode " << best + 1
                           << " at " << f(best));
    CHECK(f(best) == Approx(expected).epsilon(1e-4));
    // ... and that mode is uniform across the width.
    double worst = 0, scale = 0;
    for (double x = 1.0; x < 78.0; x += 3.7) {
      const double w0 = modes.Value(best, x, 0.0);
      scale = std::max(scale, std::abs(w0));
      for (double y : {2.0, 6.8575, 11.0, 13.715})
        worst = std::max(worst, std::abs(modes.Value(best, x, y) - w0));
    }
    CHECK(worst < 1e-9 * scale);
    ++found;
  }
  CHECK(found == 5);
}

TEST_CASE("paper deck: shapes are mass-orthonormal and stiffness-orthogonal by quadrature",
          "[physics]") {
  // Integrals of the evaluated shapes, independent of the Ritz algebra that produced them:
  // rho h int phi_m phi_n = delta_mn and int (strain energy form) = omega_m^2 delta_mn. The second
  // catches shapes that disagree with their frequencies (a sign convention applied to the
  // nodal values but not to the Gram matrices, for instance).
  const RitzPlate modes{PaperDeck()};
  const Quadrature q(modes);
  const int n = modes.count();
  const DeckConfig& c = modes.config();
  Eigen::MatrixXd mass = Eigen::MatrixXd::Zero(n, n), stiff = Eigen::MatrixXd::Zero(n, n);
  std::vector<double> phi(n), dx(n), wxx(n), wyy(n), wxy(n);
  for (std::size_t i = 0; i < q.x.size(); ++i) {
    for (std::size_t j = 0; j < q.y.size(); ++j) {
      const double w = q.wx[i] * q.wy[j];
      modes.Evaluate(q.x[i], q.y[j], phi.data(), dx.data());
      for (int m = 0; m < n; ++m) modes.Curvatures(m, q.x[i], q.y[j], &wxx[m], &wyy[m], &wxy[m]);
      for (int a = 0; a < n; ++a) {
        for (int b = 0; b < n; ++b) {
          mass(a, b) += w * c.mass_per_area() * phi[a] * phi[b];
          stiff(a, b) +=
              w * (c.D_x * wxx[a] * wxx[b] + c.nu_xy * c.D_y * (wxx[a] * wyy[b] + wyy[a] * wxx[b]) +
                   c.D_y * wyy[a] * wyy[b] + 4 * c.D_xy * wxy[a] * wxy[b]);
        }
      }
    }
  }
  double off_mass = 0, off_stiff = 0, diag_mass = 0, diag_stiff = 0;
  for (int a = 0; a < n; ++a) {
    const double wa = modes.omega()(a);
    diag_mass = std::max(diag_mass, std::abs(mass(a, a) - 1));
    diag_stiff = std::max(diag_stiff, std::abs(stiff(a, a) / (wa * wa) - 1));
    for (int b = 0; b < n; ++b) {
      if (a == b) continue;
      off_mass = std::max(off_mass, std::abs(mass(a, b)));
      off_stiff = std::max(off_stiff, std::abs(stiff(a, b)) / (wa * modes.omega()(b)));
    }
  }
  INFO("mass: off " << off_mass << ", diag " << diag_mass << "; stiffness: off " << off_stiff
                    << ", diag " << diag_stiff);
  CHECK(off_mass < 1e-8);
  CHECK(diag_mass < 1e-8);
  // The beam modes are eigenvectors to ~1e-10, so the stiffness identity holds to ~1e-8.
  CHECK(off_stiff < 1e-7);
  CHECK(diag_stiff < 1e-7);
}

TEST_CASE("paper deck: every mode vanishes on every support line", "[physics]") {
  const RitzPlate modes{PaperDeck()};
  double scale = 0;
  for (int m = 0; m < modes.count(); ++m)
    for (double x = 0.5; x < 78; x += 1.0)
      scale = std::max(scale, std::abs(modes.Value(m, x, 6.0)));
  for (double xs : {0.0, 24.0, 54.0, 78.0}) {
    for (double y = 0.0; y <= 13.715; y += 13.715 / 20) {
      for (int m = 0; m < modes.count(); ++m)
        CHECK(std::abs(modes.Value(m, xs, y)) < 1e-12 * scale);
    }
  }
}

TEST_CASE("a wheel track gives the same values and slopes as the general evaluation", "[unit]") {
  const RitzPlate modes{PaperDeck()};
  const ModeTrack track = modes.Track(5.9575);
  const int n = modes.count();
  std::vector<double> a(n), ax(n), b(n), bx(n);
  for (double x : {0.013, 7.3, 24.0, 33.3333, 60.1, 77.99}) {
    track.Evaluate(x, a.data(), ax.data());
    modes.Evaluate(x, 5.9575, b.data(), bx.data());
    for (int m = 0; m < n; ++m) {
      CHECK(a[m] == Approx(b[m]).margin(1e-14));
      CHECK(ax[m] == Approx(bx[m]).margin(1e-14));
    }
  }
  // The slope is the derivative of the value: central difference, O(h^2) with h = 1e-4 m.
  for (double x : {3.1, 41.7}) {
    track.Evaluate(x + 1e-4, a.data(), ax.data());
    track.Evaluate(x - 1e-4, b.data(), bx.data());
    std::vector<double> c(n), cx(n);
    track.Evaluate(x, c.data(), cx.data());
    for (int m = 0; m < n; ++m) CHECK((a[m] - b[m]) / 2e-4 == Approx(cx[m]).margin(1e-9));
  }
}

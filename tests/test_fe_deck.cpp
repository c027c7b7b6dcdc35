// The finite-element deck (deck/fe/) against independent references: the exact Levy plate for a
// thin slab (Kirchhoff theory, which a thin Mindlin plate approaches), CalculiX's shells (three-
// dimensional elasticity) for the example slabs, rectangular and skewed, and its own mesh
// convergence; its modes' invariants; and the configuration a user writes.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "bridgemc/case_config.hpp"
#include "bridgemc/config_error.hpp"
#include "ccx_reference.hpp"
#include "deck/fe/fe_deck.hpp"
#include "levy_reference.hpp"
#include "test_util.hpp"

using namespace bridgemc;
using namespace bridgemc::internal;

namespace {

DeckConfig Slab(double span, double width, double h, double skew_deg, double element_size,
                int modes) {
  DeckConfig c;
  c.model = DeckModel::kFiniteElement;
  c.spans = {span};
  c.width = width;
  SlabSection slab;
  slab.thickness = h, slab.E = 30e9, slab.nu = 0.2, slab.density = 2500;
  c.fe.slabs = {slab};
  c.fe.skew_deg = skew_deg;
  c.fe.element_size = element_size;
  c.modes.count = modes;
  return c;
}

}  // namespace

TEST_CASE("finite-element deck: a thin slab's frequencies converge to the exact Levy plate's",
          "[physics]") {
  // 20 x 10 m, 0.05 m thick (span / thickness 400: Mindlin and Kirchhoff differ by ~1e-5).
  const double h = 0.05, D = 30e9 * h * h * h / (12 * (1 - 0.04));
  const std::vector<double> exact =
      levy::Frequencies({20.0, 10.0, 2500 * h, D, D, D * 0.4, 0.2}, 8, 2 * std::numbers::pi * 4);
  REQUIRE(exact.size() == 8);
  std::vector<double> worst;
  for (double size : {1.0, 0.5, 0.25, 0.0}) {
    const FeDeck deck(Slab(20, 10, h, 0, size, 8));
    double e = 0;
    for (int i = 0; i < 8; ++i) {
      const double levy_hz = exact[i] / (2 * std::numbers::pi);
      INFO("element " << size << " m, mode " << i + 1 << ": FE " << deck.frequencies_hz()(i)
                      << " Hz, Levy " << levy_hz);
      e = std::max(e, std::abs(deck.frequencies_hz()(i) / levy_hz - 1));
    }
    worst.push_back(e);
  }
  // Measured: 2.85 %, 0.69 %, 0.17 %; the default mesh (1/3 m here) 0.31 %.
  INFO("worst relative error (%) of 8 modes at 1, 0.5, 0.25 m and the default: "
       << 100 * worst[0] << ", " << 100 * worst[1] << ", " << 100 * worst[2] << ", "
       << 100 * worst[3]);
  // The default mesh within 0.5 %; each halving cuts the error by more than 2.5 (MITC4
  // converges as h^2 in frequencies).
  CHECK(worst[3] < 0.005);
  CHECK(worst[1] < worst[0] / 2.5);
  CHECK(worst[2] < worst[1] / 2.5);
}

TEST_CASE(
    "finite-element deck: the example slabs' six lowest vertical frequencies are those of "
    "CalculiX's shells, rectangular and skewed by 30 degrees",
    "[physics]") {
  // cmake/bootstrap.sh installs CalculiX: its absence is a failure, not a reason to skip.
  INFO("CalculiX (ccx) is not installed: run cmake/bootstrap.sh");
  REQUIRE(ccx::Available());
  // The examples' slab (examples/decks/rect_slab.json, skew_slab.json) at the default mesh,
  // against S8R shells at 40 x 20 (their vertical frequencies change by < 0.05 % from 40 x 20 to
  // 80 x 40, measured). The tolerance: 1 % for the first four, 2 % for the next two.
  // Measured at the default mesh: see the INFO lines (at 0.5 m elements, rectangular within
  // 0.55 %, skewed within 0.65 %; at 0.125 m the torsion mode's FE frequency is 0.26 % below
  // CalculiX's: Reissner-Mindlin against three-dimensional elasticity).
  for (double skew : {0.0, 30.0}) {
    testutil::TempDir dir;
    ccx::Slab s;
    s.skew_deg = skew;
    const std::vector<double> ref = ccx::VerticalFrequencies(s, 6, 12, dir.File(""));
    REQUIRE(ref.size() == 6);
    const FeDeck deck(Slab(20, 10, 0.6, skew, 0, 6));
    for (int i = 0; i < 6; ++i) {
      const double f = deck.frequencies_hz()(i);
      INFO("skew " << skew << ", mode " << i + 1 << ": FE " << f << " Hz, CalculiX " << ref[i]
                   << " Hz, " << 100 * (f / ref[i] - 1) << " %");
      CHECK(std::abs(f / ref[i] - 1) < (i < 4 ? 0.01 : 0.02));
    }
  }
}

TEST_CASE(
    "finite-element deck: a continuous slab whose spans differ in thickness has CalculiX's "
    "frequencies, and not those of a uniform one",
    "[physics]") {
  // Two spans of 20 m, 10 m wide, 0.6 and 0.9 m thick ("slab" as an array, one per span),
  // continuous over the middle support line, against S8R shells with a section per span (40 x 20
  // a span). Measured: see the INFO lines; tolerance 1 %. The uniform 0.6 m slab is > 5 % off in
  // its lowest mode, so the comparison tells the sections apart.
  testutil::TempDir dir;
  ccx::Slab s;
  s.spans = {20.0, 20.0}, s.h = {0.6, 0.9};
  const std::vector<double> ref = ccx::VerticalFrequencies(s, 6, 14, dir.File(""));
  REQUIRE(ref.size() == 6);
  nlohmann::json j = nlohmann::json::parse(
      std::ifstream(testutil::Source("examples/decks/rect_slab.json")))["deck"];
  j["spans"] = {20.0, 20.0};
  j["slab"] = nlohmann::json::array({j["slab"], j["slab"]});
  j["slab"][1]["thickness"] = 0.9;
  j["modes"] = {{"count", 6}};
  const FeDeck deck(ReadDeckConfig(j));
  CHECK(deck.section(1).mass == Approx(2500 * 0.9));
  for (int i = 0; i < 6; ++i) {
    const double f = deck.frequencies_hz()(i);
    INFO("mode " << i + 1 << ": FE " << f << " Hz, CalculiX " << ref[i] << " Hz, "
                 << 100 * (f / ref[i] - 1) << " %");
    CHECK(std::abs(f / ref[i] - 1) < 0.01);
  }
  j["slab"] = j["slab"][0];
  const FeDeck uniform(ReadDeckConfig(j));
  INFO("uniform 0.6 m slab, mode 1: " << uniform.frequencies_hz()(0) << " Hz");
  CHECK(std::abs(uniform.frequencies_hz()(0) / ref[0] - 1) > 0.05);
  // An array of the wrong length is refused by name.
  j["slab"] = nlohmann::json::array({j["slab"]});
  CHECK_THROWS_WITH(ReadDeckConfig(j), Catch::Contains("deck.slab") && Catch::Contains("2 spans"));
}

TEST_CASE(
    "finite-element deck: a point load's static deflections away from it are CalculiX's, "
    "on the square and the skewed slab",
    "[physics]") {
  // 100 kN down at the slab's centre; w at eight points 2.5 to 7.6 m from it, nodes of the S8R
  // mesh (40 x 20), where the FE deck (default mesh, 1/3 m) interpolates bilinearly. Right under
  // the load a Reissner-Mindlin plate's (and a 3-D solid's) deflection is singular, so the
  // comparison stays away from it. Measured: square within 0.06 %, skewed within 0.17 %
  // (two different elements, MITC4 and 3-D quadratic bricks, agreeing that closely are both
  // near their converged value); tolerance 0.5 %.
  for (double skew : {0.0, 30.0}) {
    testutil::TempDir dir;
    ccx::Slab s;
    s.skew_deg = skew;
    // Grid nodes (i, j), 0.25 m apart along (i = 0..80) and across (j = 0..40); the centre is
    // (40, 20).
    const std::vector<std::pair<int, int>> at = {{20, 20}, {60, 20}, {40, 0}, {40, 40},
                                                 {30, 10}, {50, 30}, {20, 4}, {70, 36}};
    const std::vector<double> ref = ccx::StaticDeflections(s, {40, 20}, 1e5, at, dir.File(""));
    REQUIRE(ref.size() == at.size());
    const FeDeck deck(Slab(20, 10, 0.6, skew, 0, 1));
    const double t = std::tan(skew * std::numbers::pi / 180);
    const Eigen::VectorXd f = deck.PointLoad(10 + 5 * t, 5.0, 1e5);
    const Eigen::VectorXd u = deck.Solve(f);
    double scale = 0;
    for (double r : ref) scale = std::max(scale, std::abs(r));
    for (std::size_t p = 0; p < at.size(); ++p) {
      const double y = 10.0 * at[p].second / 40, x = 20.0 * at[p].first / 80 + y * t;
      const double w = deck.DeflectionAt(u, x, y);
      INFO("skew " << skew << ", (" << x << ", " << y << "): FE " << w << " m, CalculiX " << ref[p]
                   << " m, " << 100 * (w / ref[p] - 1) << " %");
      CHECK(std::abs(w - ref[p]) < 0.005 * scale);
      CHECK(std::abs(w / ref[p] - 1) < 0.005);
    }
  }
}

TEST_CASE(
    "finite-element deck: a thick slab's shear deformation lowers its higher frequencies "
    "below the Kirchhoff plate's",
    "[physics]") {
  // The examples' slab (span / thickness 33): Reissner-Mindlin against the exact Kirchhoff (Levy)
  // plate. The first mode hardly feels transverse shear; the higher ones do, the torsion modes
  // most (the free edges' boundary layer of twist). Measured at 0.125 m elements (the mesh's own
  // error < 0.2 %): mode 1 -0.20 %, 2 (torsion) -3.6 %, 3 -0.65 %, 5 -1.3 %, 8 -4.5 %. CalculiX's
  // three-dimensional slab agrees with the Mindlin plate, not with Kirchhoff's: its torsion mode
  // is 3.4 % below Levy's (6.864 against 7.105 Hz).
  const double h = 0.6, D = 30e9 * h * h * h / (12 * (1 - 0.04));
  const std::vector<double> exact =
      levy::Frequencies({20.0, 10.0, 2500 * h, D, D, D * 0.4, 0.2}, 8, 2 * std::numbers::pi * 50);
  REQUIRE(exact.size() == 8);
  const FeDeck deck(Slab(20, 10, h, 0, 0.125, 8));
  std::vector<double> ratio;
  for (int i = 0; i < 8; ++i) {
    ratio.push_back(deck.omega()(i) / exact[i] - 1);
    INFO("mode " << i + 1 << ": FE / Levy - 1 = " << 100 * ratio.back() << " %");
    CHECK(ratio.back() < 0.0005);
  }
  CHECK(std::abs(ratio[0]) < 0.003);
  CHECK(ratio[7] < -0.01);
}

TEST_CASE(
    "finite-element deck: modes are mass-normalised, orthogonal, sorted, and signed by "
    "their largest deflection",
    "[unit]") {
  const FeDeck deck(Slab(20, 10, 0.6, 30, 1.0, 8));
  REQUIRE(deck.count() == 8);
  // Invariant 2 (deck.hpp 1): phi^T M phi = I over the free DOFs.
  const std::vector<int>& free = deck.free_index();
  Eigen::MatrixXd phi(deck.mass().rows(), deck.count());
  for (int d = 0; d < deck.dofs(); ++d)
    if (free[d] >= 0) phi.row(free[d]) = deck.modes().row(d);
  const Eigen::MatrixXd mm = phi.transpose() * (deck.mass() * phi);
  CHECK((mm - Eigen::MatrixXd::Identity(8, 8)).cwiseAbs().maxCoeff() < 1e-9);
  const Eigen::MatrixXd kk = phi.transpose() * (deck.stiffness() * phi);
  for (int m = 0; m < 8; ++m) {
    CHECK(kk(m, m) == Approx(deck.omega()(m) * deck.omega()(m)).epsilon(1e-9));
    if (m > 0) CHECK(deck.omega()(m) >= deck.omega()(m - 1));
    double best = 0, at = 0;
    for (int d = 0; d < deck.dofs(); d += 3)
      if (std::abs(deck.modes()(d, m)) > std::abs(best) + 1e-12) best = deck.modes()(d, m), at = d;
    INFO("mode " << m + 1 << ": largest nodal w " << best << " at DOF " << at);
    CHECK(best > 0);
  }
  // Invariant 1: w is zero on both (skewed) support lines, and Value interpolates the nodes.
  const PlateMesh& mesh = deck.mesh();
  for (int k : mesh.support_column)
    for (int j = 0; j < mesh.rows(); ++j) CHECK(deck.modes()(3 * mesh.Node(k, j), 0) == 0.0);
  const int i = 7, j = 3;
  CHECK(deck.Value(0, mesh.X(i, j), mesh.y[j]) ==
        Approx(deck.modes()(3 * mesh.Node(i, j), 0)).margin(1e-15));
  // The same deck twice: the same bits (Spectra starts from a fixed vector).
  const FeDeck again(Slab(20, 10, 0.6, 30, 1.0, 8));
  CHECK((again.modes() - deck.modes()).cwiseAbs().maxCoeff() == 0.0);
}

TEST_CASE(
    "finite-element deck: a point load's reactions balance it and its deflection is "
    "point-symmetric about a skewed slab's centre",
    "[unit]") {
  // Equilibrium: the forces the support lines' w-constraints carry (K_full u - f at their DOFs)
  // sum to the load, each line's share by the lever rule along the span for a load on the
  // centreline (the slab is a single span; its skew moves the shares between a line's ends, not
  // between the lines, for a load at the parallelogram's centre); a load at the centre deflects
  // the skewed slab point-symmetrically.
  const FeDeck deck(Slab(20, 10, 0.6, 30, 0.5, 1));
  const double xc = 10 + 5 * std::tan(std::numbers::pi / 6);
  const Eigen::VectorXd f = deck.PointLoad(xc, 5.0, 1e5);
  CHECK(-f.sum() == Approx(1e5).epsilon(1e-12));
  const Eigen::VectorXd u = deck.Solve(f);
  const std::vector<double> r = deck.SupportForces(u, f);
  REQUIRE(r.size() == 2);
  INFO("reactions " << r[0] << ", " << r[1] << " N");
  CHECK(r[0] + r[1] == Approx(1e5).epsilon(1e-9));
  CHECK(r[0] == Approx(5e4).epsilon(1e-9));
  // A load a quarter along the centreline: 3/4 of it on the nearer line.
  const Eigen::VectorXd f2 = deck.PointLoad(5 + 5 * std::tan(std::numbers::pi / 6), 5.0, 1e5);
  const std::vector<double> r2 = deck.SupportForces(deck.Solve(f2), f2);
  CHECK(r2[0] + r2[1] == Approx(1e5).epsilon(1e-9));
  CHECK(r2[0] == Approx(7.5e4).epsilon(1e-9));
  const double w1 = deck.DeflectionAt(u, xc - 4, 3.0), w2 = deck.DeflectionAt(u, xc + 4, 7.0);
  INFO("w at the centre " << deck.DeflectionAt(u, xc, 5.0) << ", at two point-symmetric points "
                          << w1 << ", " << w2);
  CHECK(w1 < 0);
  CHECK(w1 == Approx(w2).epsilon(1e-9));
}

TEST_CASE(
    "finite-element deck: bridgemc modes prints the example slabs' modes, simulate runs on one and "
    "refuses a negative skew, and a Ritz field is refused",
    "[cli]") {
  using testutil::Run;
  const std::string exe = BRIDGEMC_EXE;
  const auto r =
      Run(exe + " modes " + testutil::Source("examples/decks/skew_slab.json") + " --json");
  REQUIRE(r.exit_code == 0);
  const nlohmann::json j = nlohmann::json::parse(r.std_out);
  CHECK(j["model"] == "finite_element");
  CHECK(j["mesh"]["skew_deg"] == 30.0);
  REQUIRE(j["frequencies_hz"].size() >= 6);
  CHECK(j["frequencies_hz"][0].get<double>() == Approx(2.916).epsilon(2e-3));
  CHECK(j["modes"][0]["kind"] == "bending");
  CHECK(j["modes"][1]["kind"] == "torsion");

  testutil::TempDir dir;
  // A crossing on it: the quasi-static deflection at the centre under the 100 kN force (a
  // beam's P L^3 / 48 E I is 3.09 mm; the slab, stiffer by 1 / (1 - nu^2) across, 3.05 mm).
  const auto sim = Run(exe + " simulate " + testutil::Source("examples/decks/rect_slab.json") +
                       " --json --ar 0 --speed 5");
  REQUIRE(sim.exit_code == 0);
  const nlohmann::json s = nlohmann::json::parse(sim.std_out);
  CHECK(s["ok"] == true);
  CHECK(s["effects"][0]["sta_min"].get<double>() == Approx(-3.052e-3).epsilon(2e-3));
  nlohmann::json bad =
      nlohmann::json::parse(std::ifstream(testutil::Source("examples/decks/rect_slab.json")));
  bad["deck"]["skew_deg"] = -20;
  testutil::WriteJson(dir.File("n.json"), bad);
  const auto n = Run(exe + " simulate " + dir.File("n.json"));
  CHECK(n.exit_code == 2);
  CHECK(n.out.find("deck.skew_deg") != std::string::npos);
  bad["deck"]["skew_deg"] = 0;
  bad["deck"]["D_x"] = 1e9;
  testutil::WriteJson(dir.File("a.json"), bad);
  const auto a = Run(exe + " modes " + dir.File("a.json"));
  CHECK(a.exit_code == 2);
  CHECK(a.out.find("deck.D_x") != std::string::npos);
  bad["deck"].erase("D_x");
  bad["deck"]["skew_deg"] = 75;
  testutil::WriteJson(dir.File("b.json"), bad);
  const auto b = Run(exe + " modes " + dir.File("b.json"));
  CHECK(b.exit_code == 2);
  CHECK(b.out.find("deck.skew_deg") != std::string::npos);
  bad["deck"]["skew_deg"] = 0;
  // More modes than a coarse mesh has: refused, not answered with fewer.
  bad["deck"]["mesh"] = {{"element_size", 10.0}};
  bad["deck"]["modes"] = {{"count", 200}};
  testutil::WriteJson(dir.File("d.json"), bad);
  const auto d = Run(exe + " modes " + dir.File("d.json"));
  CHECK(d.exit_code == 2);
  CHECK(d.out.find("deck.modes.count") != std::string::npos);
  bad["deck"].erase("mesh");
  bad["deck"].erase("modes");
  bad["deck"]["slab"]["E"] = -1;
  testutil::WriteJson(dir.File("c.json"), bad);
  const auto e = Run(exe + " modes " + dir.File("c.json"));
  CHECK(e.exit_code == 2);
  CHECK(e.out.find("deck.slab.E") != std::string::npos);
}

TEST_CASE(
    "finite-element deck: the paper's orthotropic deck as finite elements has the Ritz "
    "plate's frequencies",
    "[physics]") {
  // Two independent discretisations of one Kirchhoff plate (three spans 24 + 30 + 24 m, the
  // paper's rigidities): the Ritz plate (beam modes x Legendre terms) and the MITC4 mesh with no
  // shear deformation (invariant 5). Measured at the default mesh (0.4 m): modes 1-9 within
  // 0.13 %, mode 10 (transverse bending, three nodal lines) +0.25 %; at 0.6 m mode 10 is +0.73 %,
  // at 0.3 m +0.10 %: the mesh converges onto the Ritz plate.
  nlohmann::json j = testutil::PaperJson();
  DeckConfig ritz = ReadDeckConfig(j["deck"]);
  ritz.modes.count = 12;
  j["deck"].erase("basis");
  j["deck"]["model"] = "finite_element";
  DeckConfig fe = ReadDeckConfig(j["deck"]);
  fe.modes.count = 12;
  const std::shared_ptr<const DeckModes> a = MakeDeckModes(ritz), b = MakeDeckModes(fe);
  for (int i = 0; i < 12; ++i) {
    const double r = a->frequencies_hz()(i), f = b->frequencies_hz()(i);
    INFO("mode " << i + 1 << ": Ritz " << r << " Hz, FE " << f << " Hz, " << 100 * (f / r - 1)
                 << " %, " << b->Describe(i).kind);
    CHECK(std::abs(f / r - 1) < 0.003);
    CHECK(a->Describe(i).kind == b->Describe(i).kind);
  }
}

TEST_CASE(
    "finite-element deck: the mesh it chooses keeps the paper deck's modes within 0.5 % of the "
    "converged Ritz plate, 70 of them in the long form",
    "[long]") {
  // Short form (CI): 30 modes; BRIDGEMC_LONG=1: 70 (about 45 s here).
  const char* long_form = std::getenv("BRIDGEMC_LONG");
  const int count = long_form && std::string(long_form) == "1" ? 70 : 30;
  // Invariant 4: no element_size given, the mesh follows the highest kept mode. The accurate
  // default keeps ~70-85 modes at 100 km/h; the starting mesh (0.4 m here) is 2.8 % off by mode
  // 70, 1.47 % at 0.3 m, 0.90 % at 0.25 m (measured, h^2). The reference: the Ritz plate at
  // 60 x 24 x 80 (30 x 14 x 40 is within 0.22 % of it up to mode 70). Measured with the chosen
  // mesh (0.171 m): modes 1-20 within 0.042 %, 21-40 0.064 %, 41-70 0.126 %.
  nlohmann::json j = testutil::PaperJson();
  DeckConfig ritz = ReadDeckConfig(j["deck"]);
  ritz.modes.count = count;
  ritz.basis.beam_modes = 60, ritz.basis.transverse_terms = 24, ritz.basis.elements_per_span = 80;
  j["deck"].erase("basis");
  j["deck"]["model"] = "finite_element";
  DeckConfig fe = ReadDeckConfig(j["deck"]);
  fe.modes.count = count;
  const std::shared_ptr<const DeckModes> a = MakeDeckModes(ritz), b = MakeDeckModes(fe);
  INFO("chosen element size " << b->config().fe.element_size << " m");
  CHECK(b->config().fe.element_size < StartingElementSize(fe));
  double worst = 0;
  for (int i = 0; i < count; ++i)
    worst = std::max(worst, std::abs(b->frequencies_hz()(i) / a->frequencies_hz()(i) - 1));
  INFO("worst of " << count << " modes: " << 100 * worst << " %");
  CHECK(worst < 0.005);
}

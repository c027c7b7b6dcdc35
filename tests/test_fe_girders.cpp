// The finite-element girder deck (deck/fe/girder_beam.hpp, membrane_q4.hpp, bearings in
// fe_deck.cpp, girder moments and bearing reactions in fe_effects.cpp) against what it must
// equal: the statics of a simply supported span at every position (the bearings' reactions sum
// to the load, the girders' moments to the beam's moment), the composite Timoshenko T-beam for a
// deck of one girder, the rigid settlement of elastic bearings, and CalculiX's solid deck
// (tests/ccx_girder_reference.hpp: three-dimensional elasticity) for the example deck.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "bridgemc/config_error.hpp"
#include "ccx_girder_reference.hpp"
#include "deck/fe/fe_deck.hpp"
#include "engine_cases.hpp"
#include "test_util.hpp"

using namespace bridgemc;
using namespace bridgemc::internal;
using testcase::Effect;

namespace {

// The example girder deck (examples/decks/girder_deck.json or girder_deck_bearings.json) at a
// mesh of `h` (0: the deck's own) with `modes` modes.
CaseConfig GirderExample(const char* file, double h, int modes) {
  std::string path = "examples/decks/";  // appended: GCC 12 warns falsely on "..." + std::string
  path += file;
  CaseConfig c = LoadCaseConfig(testutil::Source(path));
  c.deck.fe.element_size = h;
  c.deck.modes.count = modes, c.deck.modes.fmax_hz = 0;
  return c;
}

// One girder (a 0.4 x 1.2 m web under a 0.2 m slab 2 m wide, on the axis y = 1) over a 25 m span.
DeckConfig OneGirder(double h) {
  DeckConfig c;
  c.model = DeckModel::kFiniteElement;
  c.spans = {25.0};
  c.width = 2.0;
  SlabSection slab;
  slab.thickness = 0.2, slab.E = 30e9, slab.nu = 0.2, slab.density = 2500;
  c.fe.slabs = {slab};
  Girder g;
  g.y = 1.0, g.web_width = 0.4, g.web_depth = 1.2;
  c.fe.girders = {g};
  c.fe.element_size = h;
  c.modes.count = 4;
  return c;
}

}  // namespace

TEST_CASE(
    "girder deck: the bearings' reactions sum to the load and the girders' moments to the beam's "
    "moment at every position, with diaphragms too",
    "[physics]") {
  // A single span is statically determinate as a whole: whatever the deck, the reactions of a
  // static load P at x sum to P and the moments of a section at x_s over the whole width sum to
  // the beam's P x (L - x_s) / L (x < x_s); the girders' shares tile the width and share one
  // composite centroid (identical girders with equal shares), so their moments must sum to it
  // exactly, at a node column (12.5 m) and between two (12.6 m: the columns' moments
  // interpolated, linear as the beam's). Rounding only: 1e-9 of P L and of P.
  const double P = 1e5, L = 25;
  for (const char* file : {"girder_deck.json", "girder_deck_bearings.json", "diaphragms"}) {
    const bool diaphragms = std::string(file) == "diaphragms";
    CaseConfig c = GirderExample(diaphragms ? "girder_deck.json" : file, 0.5, 6);
    if (diaphragms) {
      // Both ends and mid-span: a diaphragm on the section itself (12.5 m) stands on the cut,
      // on neither side; on the support lines it rests on the bearings with the girders.
      Diaphragms& d = c.deck.fe.diaphragms;
      d.at_supports = d.at_midspans = true;
      d.section.web_width = 0.5, d.section.web_depth = 1.2;
    }
    std::vector<EffectConfig> effects;
    for (const EffectConfig& e : c.effects)
      if (e.kind == EffectKind::kBearingReaction || e.kind == EffectKind::kGirderMoment)
        effects.push_back(e);
    for (const double y : {1.0, 3.0, 5.0, 7.0, 9.0})
      effects.push_back(Effect(EffectKind::kGirderMoment, "M12.6@" + std::to_string(y), 12.6, y));
    c.effects = effects;
    c.ApplyDefaults();
    testcase::Runner run(c);
    std::vector<double> v(effects.size()), forces(1);
    double worst_r = 0, worst_m = 0, worst_m2 = 0;
    for (double a = 0.05; a < L; a += 0.37) {
      run.crossing->StaticEffects(a, v.data(), nullptr, forces.data());
      double r = 0, m = 0, m2 = 0;
      for (std::size_t e = 0; e < effects.size(); ++e) {
        if (effects[e].kind == EffectKind::kBearingReaction) r += v[e];
        if (effects[e].kind == EffectKind::kGirderMoment) (effects[e].x == 12.5 ? m : m2) += v[e];
      }
      const double beam = P * std::min(a, 12.5) * (L - std::max(a, 12.5)) / L;
      const double beam2 = P * std::min(a, 12.6) * (L - std::max(a, 12.6)) / L;
      worst_r = std::max(worst_r, std::abs(r - P) / P);
      worst_m = std::max(worst_m, std::abs(m - beam) / (P * L));
      // Between the columns the moment is the columns' interpolated: the beam's but while the
      // load stands in the element holding the section (12.5 to 13 m at 0.5 m elements), where
      // the beam's has its kink.
      if (!(a > 12.5 && a < 13.0)) worst_m2 = std::max(worst_m2, std::abs(m2 - beam2) / (P * L));
    }
    INFO(file << ": worst |sum R - P| / P " << worst_r << ", |sum M_G - M| / P L at 12.5 m "
              << worst_m << ", at 12.6 m " << worst_m2);
    CHECK(worst_r < 1e-9);
    CHECK(worst_m < 1e-9);
    CHECK(worst_m2 < 1e-9);
  }

  // Skewed 30 degrees (the girders along x, the bearings on the skewed support lines): the
  // reactions still sum to the load at every position.
  CaseConfig c = GirderExample("girder_deck.json", 0.5, 6);
  c.deck.fe.skew_deg = 30;
  std::vector<EffectConfig> reactions;
  for (const EffectConfig& e : c.effects)
    if (e.kind == EffectKind::kBearingReaction) reactions.push_back(e);
  c.effects = reactions;
  c.ApplyDefaults();
  testcase::Runner run(c);
  std::vector<double> v(reactions.size()), forces(1);
  const double start = c.deck.LineStart(3.0);
  double worst = 0;
  for (double a = start + 0.05; a < start + L; a += 0.37) {
    run.crossing->StaticEffects(a, v.data(), nullptr, forces.data());
    double r = 0;
    for (double x : v) r += x;
    worst = std::max(worst, std::abs(r - P) / P);
  }
  INFO("skewed girder deck: worst |sum R - P| / P = " << worst);
  CHECK(worst < 1e-9);
}

TEST_CASE(
    "girder deck: one girder is the composite Timoshenko T-beam, and elastic bearings settle it "
    "rigidly",
    "[physics]") {
  // The T of a 2 m slab (0.2 m) on a 0.4 x 1.2 m web: centroid 0.3818 m below the slab's
  // mid-plane, I = 0.16584 m^4, shear area 5/6 of the web's. Simply supported on its end lines,
  // a load P on the axis at mid-span: w = P L^3 / 48 E I + P L / 4 k G A_w (Timoshenko), and its
  // first frequency (Timoshenko's beam, shear and rotary inertia) f = pi / 2 L^2 sqrt(E I / m)
  // / sqrt(1 + (pi / L)^2 (E I / k G A_w + I / A)). The plate and membrane add what a beam has not
  // (the slab's local bending under the load, shear lag over a 2 m flange: both < 0.3 % here), so
  // the tolerance is 0.5 %; a girder without its offset (the slab and web bending apart: I 0.0589
  // m^4) would be 2.8 times as flexible.
  const double P = 1e5, L = 25, E = 30e9, G = E / 2.4;
  const double As = 0.4, Aw = 0.48, e = 0.7, zc = e * Aw / (As + Aw);
  const double I = 2 * 0.008 / 12 + As * zc * zc + 0.4 * 1.728 / 12 + Aw * (e - zc) * (e - zc);
  const double kGA = 5.0 / 6.0 * G * Aw, m = (As + Aw) * 2500;
  const double w_beam = P * L * L * L / (48 * E * I) + P * L / (4 * kGA);
  const double f_beam =
      std::numbers::pi / (2 * L * L) * std::sqrt(E * I / m) /
      std::sqrt(1 + std::pow(std::numbers::pi / L, 2) * (E * I / kGA + I / (As + Aw)));
  const FeDeck deck(OneGirder(0.25));
  const Eigen::VectorXd f = deck.PointLoad(12.5, 1.0, P);
  const Eigen::VectorXd u = deck.Solve(f);
  const double w = -deck.DeflectionAt(u, 12.5, 1.0);
  // Its first bending mode (the lowest is the girder twisting on its end lines).
  double hz = 0;
  for (int i = deck.count() - 1; i >= 0; --i)
    if (deck.Describe(i).kind == "bending") hz = deck.frequencies_hz()(i);
  INFO("w " << w * 1e3 << " mm against the T-beam's " << w_beam * 1e3 << " mm; f1 " << hz
            << " Hz against " << f_beam << " Hz");
  CHECK(w == Approx(w_beam).epsilon(5e-3));
  CHECK(hz == Approx(f_beam).epsilon(5e-3));

  // On four bearings (y = 0 and 2 at both ends), rigid and then elastic (k each): the load on
  // the axis at mid-span puts P / 4 on each bearing either way (symmetry), so the elastic deck is
  // the rigid one settled by P / 4 k: exactly, to rounding.
  const double k = 1e9;
  DeckConfig on = OneGirder(0.25);
  for (int s : {1, 2})
    for (double y : {0.0, 2.0}) on.fe.bearings.push_back({s, y, 0.0, 0.0, 0.0});
  DeckConfig soft = on;
  for (Bearing& b : soft.fe.bearings) b.stiffness = k;
  const FeDeck rigid(on), elastic(soft);
  const double w_rigid = -rigid.DeflectionAt(rigid.Solve(rigid.PointLoad(12.5, 1.0, P)), 12.5, 1.0);
  const double w_soft =
      -elastic.DeflectionAt(elastic.Solve(elastic.PointLoad(12.5, 1.0, P)), 12.5, 1.0);
  INFO("rigid bearings " << w_rigid * 1e3 << " mm, elastic " << w_soft * 1e3 << " mm");
  CHECK(w_soft - w_rigid == Approx(P / (4 * k)).epsilon(1e-6));
  // The reactions: each support line P / 2 (SupportForces sums its bearings, held or spring).
  const Eigen::VectorXd fs = elastic.PointLoad(12.5, 1.0, P);
  const std::vector<double> r = elastic.SupportForces(elastic.Solve(fs), fs);
  CHECK(r[0] == Approx(P / 2).epsilon(1e-9));
  CHECK(r[1] == Approx(P / 2).epsilon(1e-9));
}

TEST_CASE(
    "girder deck: the example's girder deflections, bearing reactions and frequencies against "
    "CalculiX's solid deck",
    "[physics]") {
  INFO("CalculiX (ccx) is not installed: run cmake/bootstrap.sh");
  REQUIRE(ccx::Available());
  testutil::TempDir dir;
  const ccx::GirderDeck solid;  // the example's deck, 0.5 m bricks along
  const ccx::GirderStatics ref = ccx::GirderDeckStatics(solid, 3.0, 1e5, dir.File(""));
  REQUIRE(ref.w.size() == 5);
  // bridgemc's example at the mesh it chooses for its modes (the CLI's quasi-static extremes
  // are these: each deflection's influence line peaks at mid-span).
  CaseConfig c = GirderExample("girder_deck.json", 0, 6);
  const FeDeck deck(c.deck);
  const Eigen::VectorXd f = deck.PointLoad(12.5, 3.0, 1e5);
  const Eigen::VectorXd u = deck.Solve(f);
  double largest = 0, worst = 0;
  for (double w : ref.w) largest = std::max(largest, std::abs(w));
  for (int g = 0; g < 5; ++g) {
    const double w = deck.DeflectionAt(u, 12.5, 1.0 + 2 * g);
    WARN("girder " << g + 1 << ": " << w * 1e3 << " mm, CalculiX " << ref.w[g] * 1e3 << " mm");
    worst = std::max(worst, std::abs(w - ref.w[g]) / largest);
    CHECK(std::abs(w - ref.w[g]) < 0.02 * largest);  // the issue's tolerance
  }
  INFO("worst deflection difference " << 100 * worst << " % of the largest");
  CHECK(worst < 0.02);

  // The bearings' reactions (the solid's over the web's width): the same statics, and the
  // share of each within 5 % of the load (the solid's bearings hold the web's width, which
  // restrains the girders' ends in torsion; bridgemc's are points on the axes).
  CaseConfig rc = GirderExample("girder_deck.json", 0, 6);
  std::vector<EffectConfig> reactions;
  for (const EffectConfig& e : rc.effects)
    if (e.kind == EffectKind::kBearingReaction && e.support == 1) reactions.push_back(e);
  rc.effects = reactions;
  rc.ApplyDefaults();
  testcase::Runner run(rc);
  std::vector<double> v(reactions.size()), forces(1);
  run.crossing->StaticEffects(12.5, v.data(), nullptr, forces.data());
  double sum = 0, ref_sum = 0;
  for (int g = 0; g < 5; ++g) {
    WARN("bearing A" << g + 1 << ": " << v[g] << " N, CalculiX " << ref.ra[g] << " N");
    CHECK(std::abs(v[g] - ref.ra[g]) < 0.05 * 1e5);
    sum += v[g], ref_sum += ref.ra[g];
  }
  CHECK(sum == Approx(5e4).epsilon(1e-9));
  CHECK(ref_sum == Approx(5e4).epsilon(1e-6));

  // Frequencies, on the solid's bearings (each across its web's width: bridgemc's three bearings
  // at the web's axis and faces, which the mesh has as node rows): the first two vertical modes
  // (the girders bending together, and twisting) within 2.5 %. The solid's webs also sway
  // across and distort, which plate and beam theory do not hold, and its higher modes move by
  // 1 to 8 % from 0.5 to 0.25 m bricks: reported, not checked (docs/fe_deck.md has the table).
  const std::vector<double> hz = ccx::GirderDeckFrequencies(solid, 6, 14, dir.File(""));
  REQUIRE(hz.size() >= 4);
  CaseConfig pads = GirderExample("girder_deck.json", 0, 8);
  pads.deck.fe.bearings.clear();
  for (int s : {1, 2})
    for (double y : {1.0, 3.0, 5.0, 7.0, 9.0})
      for (double dy : {-0.2, 0.0, 0.2})
        pads.deck.fe.bearings.push_back({s, y + dy, 0.0, 0.0, 0.0});
  const FeDeck modal(pads.deck);
  for (int i = 0; i < 4; ++i)
    WARN("vertical mode " << i + 1 << ": bridgemc " << modal.frequencies_hz()(i) << " Hz, CalculiX "
                          << hz[i] << " Hz");
  CHECK(modal.frequencies_hz()(0) == Approx(hz[0]).epsilon(0.025));
  CHECK(modal.frequencies_hz()(1) == Approx(hz[1]).epsilon(0.025));
}

TEST_CASE(
    "girder deck: bridgemc modes and simulate run on the examples, and girder and bearing effects "
    "are refused where the deck lacks them",
    "[cli]") {
  using testutil::Run;
  const std::string exe = BRIDGEMC_EXE;
  const auto r =
      Run(exe + " modes " + testutil::Source("examples/decks/girder_deck.json") + " --json");
  REQUIRE(r.exit_code == 0);
  const nlohmann::json j = nlohmann::json::parse(r.std_out);
  CHECK(j["mesh"]["girders"] == 5);
  CHECK(j["mesh"]["bearings"] == 10);
  CHECK(!j.contains("basis"));  // the Ritz plate's, not a finite-element deck's
  REQUIRE(j["girders"].size() == 5);
  CHECK(j["girders"][0]["spans"][0]["torsion_m4"].get<double>() == Approx(0.023422).epsilon(1e-4));
  CHECK(j["modes"][0]["kind"] == "bending");
  // The examples' quasi-static extremes, rigid and on elastic bearings of k = 1e9 N/m: the ten
  // bearings carry the load P, so they settle by P / 10 k on average, and the girders' mid-span
  // deflections (each at its peak, the load at mid-span) deepen by about that on average (the
  // springs also move the load between the girders a little: 20 % allowed).
  double deeper = 0;
  for (const char* file : {"girder_deck.json", "girder_deck_bearings.json"}) {
    const auto sim =
        Run(exe + " simulate " + testutil::Source("examples/decks/" + std::string(file)) +
            " --json --ar 0 --speed 5");
    REQUIRE(sim.exit_code == 0);
    const nlohmann::json s = nlohmann::json::parse(sim.std_out);
    CHECK(s["ok"] == true);
    for (const auto& e : s["effects"])
      if (e["kind"] == "deflection")
        deeper +=
            (std::string(file) == "girder_deck.json" ? 1 : -1) * e["sta_min"].get<double>() / 5;
  }
  INFO("mean deepening " << deeper << " m against P / 10 k = 1e-5 m");
  CHECK(deeper == Approx(1e-5).epsilon(0.2));

  testutil::TempDir dir;
  nlohmann::json bad =
      nlohmann::json::parse(std::ifstream(testutil::Source("examples/decks/girder_deck.json")));
  bad["effects"][5]["y"] = 2.0;  // M:G1 off every girder's axis
  testutil::WriteJson(dir.File("g.json"), bad);
  const auto off = Run(exe + " simulate " + dir.File("g.json") + " --json");
  CHECK(off.exit_code == 2);
  CHECK_THAT(off.out, Catch::Contains("effects[5].y") && Catch::Contains("girder's axis"));
  // Diaphragms: on a deck without girders, or at a place that is no support or mid-span, or
  // of a web of no depth, refused by field.
  nlohmann::json slab =
      nlohmann::json::parse(std::ifstream(testutil::Source("examples/decks/rect_slab.json")));
  slab["deck"]["diaphragms"] = {{"at", {"supports"}}, {"web_width", 0.3}, {"web_depth", 1.0}};
  testutil::WriteJson(dir.File("d1.json"), slab);
  const auto no_girders = Run(exe + " modes " + dir.File("d1.json"));
  CHECK(no_girders.exit_code == 2);
  CHECK_THAT(no_girders.out,
             Catch::Contains("deck.diaphragms") && Catch::Contains("without girders"));
  nlohmann::json dia = bad;
  dia["effects"][5]["y"] = 1.0;
  dia["deck"]["diaphragms"] = {{"at", {"quarter_spans"}}, {"web_width", 0.3}, {"web_depth", 1.0}};
  testutil::WriteJson(dir.File("d2.json"), dia);
  const auto where = Run(exe + " modes " + dir.File("d2.json"));
  CHECK(where.exit_code == 2);
  CHECK_THAT(where.out, Catch::Contains("deck.diaphragms.at[0]"));
  dia["deck"]["diaphragms"] = {{"at", {"midspans"}}, {"web_width", 0.3}, {"web_depth", 0.0}};
  testutil::WriteJson(dir.File("d3.json"), dia);
  const auto depth = Run(exe + " modes " + dir.File("d3.json"));
  CHECK(depth.exit_code == 2);
  CHECK_THAT(depth.out, Catch::Contains("deck.diaphragms.web_depth"));
  nlohmann::json plate = testutil::PaperJson();
  plate.erase("points");
  plate["effects"] = {{{"kind", "girder_moment"}, {"label", "M"}, {"x", 12.0}, {"y", 3.0}}};
  testutil::WriteJson(dir.File("p.json"), plate);
  const auto on_plate = Run(exe + " simulate " + dir.File("p.json") + " --json");
  CHECK(on_plate.exit_code == 2);
  CHECK_THAT(on_plate.out, Catch::Contains("girder_moment needs a finite-element deck"));
}

TEST_CASE(
    "girder deck with diaphragms: the reactions still balance the load, and the girders share "
    "it as CalculiX's solid deck with diaphragm walls does",
    "[physics]") {
  // Diaphragms at both supports and at mid-span, each a 0.5 x 1.2 m web across the deck; in the
  // solid, walls of the webs' depth one brick (0.5 m) thick, at 0-0.5, 12.5-13 and 24.5-25 m (a
  // quarter of a metre off bridgemc's lines: their effect on the sharing is what is checked).
  // The diaphragms spread the load: the farthest girder's deflection doubles (0.31 to 0.64 mm in
  // the solid), so a model without them, or with them wrong, is far outside the tolerance.
  CaseConfig c = GirderExample("girder_deck.json", 0, 8);
  Diaphragms& d = c.deck.fe.diaphragms;
  d.at_supports = d.at_midspans = true;
  d.section.web_width = 0.5, d.section.web_depth = 1.2;
  REQUIRE_NOTHROW(c.deck.IsValid(nullptr));
  const FeDeck deck(c.deck);
  const Eigen::VectorXd f = deck.PointLoad(12.5, 3.0, 1e5);
  const Eigen::VectorXd u = deck.Solve(f);
  const std::vector<double> r = deck.SupportForces(u, f);
  CHECK(r[0] + r[1] == Approx(1e5).epsilon(1e-9));

  INFO("CalculiX (ccx) is not installed: run cmake/bootstrap.sh");
  REQUIRE(ccx::Available());
  testutil::TempDir dir;
  ccx::GirderDeck solid;
  solid.diaphragms = true;
  const ccx::GirderStatics ref = ccx::GirderDeckStatics(solid, 3.0, 1e5, dir.File(""));
  REQUIRE(ref.w.size() == 5);
  double largest = 0, worst = 0;
  for (double w : ref.w) largest = std::max(largest, std::abs(w));
  for (int g = 0; g < 5; ++g) {
    const double w = deck.DeflectionAt(u, 12.5, 1.0 + 2 * g);
    WARN("with diaphragms, girder " << g + 1 << ": " << w * 1e3 << " mm, CalculiX "
                                    << ref.w[g] * 1e3 << " mm");
    worst = std::max(worst, std::abs(w - ref.w[g]) / largest);
  }
  // Measured: within 5.4 % of the largest (bridgemc's diaphragms, beams at the slab's nodes,
  // spread the load less than the solid's walls: the farthest girder 0.56 against 0.64 mm; a
  // deck without them is at 0.31). The tolerance, 6 %, holds that, not the 2 % of the girders
  // alone (docs/fe_deck.md).
  INFO("worst deflection difference " << 100 * worst << " % of the largest");
  CHECK(worst < 0.06);
  CHECK(deck.DeflectionAt(u, 12.5, 9.0) < 1.6 * -0.31e-3);
  // The first vertical mode (the girders bending together) within 2 %; the next ones are not
  // held: the solid's walls stiffen the twisting more, its third mode 8.9 Hz is bridgemc's 12.3
  // (docs/fe_deck.md).
  const std::vector<double> hz = ccx::GirderDeckFrequencies(solid, 6, 10, dir.File(""));
  REQUIRE(hz.size() >= 4);
  for (int i = 0; i < 4; ++i)
    WARN("with diaphragms, vertical mode " << i + 1 << ": bridgemc " << deck.frequencies_hz()(i)
                                           << " Hz, CalculiX " << hz[i] << " Hz");
  CHECK(deck.frequencies_hz()(0) == Approx(hz[0]).epsilon(0.02));
}

TEST_CASE(
    "girder deck: over a pier of a continuous girder deck the girders' moments sum to the "
    "section's moment, and the bearings' reactions to the load",
    "[physics]") {
  // Two 20 m spans on bearings under every girder at three support lines (statically
  // indeterminate): the section moment over the pier (the elements' rotations' forces, the mean
  // of both sides) and the girders' moments there (the left side's forces about each composite
  // centroid, the u-forces' share summing to zero as no in-plane force arises) are two
  // functionals of the same equilibrium: they must agree to rounding at every position, and the
  // pier's hogging moment must be negative while the load is on a span.
  CaseConfig c = GirderExample("girder_deck.json", 0.5, 6);
  c.deck.spans = {20.0, 20.0};
  c.deck.fe.slabs.resize(2, c.deck.fe.slabs.front());
  c.deck.fe.bearings.clear();
  for (int s = 1; s <= 3; ++s)
    for (double y : {1.0, 3.0, 5.0, 7.0, 9.0}) c.deck.fe.bearings.push_back({s, y, 0.0, 0.0, 0.0});
  std::vector<EffectConfig> effects = {Effect(EffectKind::kSectionMoment, "M:P2", 20.0)};
  for (int g = 0; g < 5; ++g)
    effects.push_back(
        Effect(EffectKind::kGirderMoment, "M:P2G" + std::to_string(g + 1), 20.0, 1.0 + 2 * g));
  for (int s = 1; s <= 3; ++s)
    effects.push_back(Effect(EffectKind::kReaction, "R:P" + std::to_string(s), 0, 0, s));
  c.effects = effects;
  c.ApplyDefaults();
  testcase::Runner run(c);
  std::vector<double> v(effects.size()), forces(1);
  const double P = 1e5, L = 40;
  double worst_m = 0, worst_r = 0, hogging = 0;
  for (double a = 0.05; a < L; a += 0.41) {
    run.crossing->StaticEffects(a, v.data(), nullptr, forces.data());
    double girders = 0;
    for (int g = 1; g <= 5; ++g) girders += v[g];
    worst_m = std::max(worst_m, std::abs(girders - v[0]) / (P * L));
    worst_r = std::max(worst_r, std::abs(v[6] + v[7] + v[8] - P) / P);
    hogging = std::max(hogging, v[0]);
  }
  INFO("worst |sum M_G - M:P2| / P L " << worst_m << ", |sum R - P| / P " << worst_r
                                       << ", largest M:P2 " << hogging << " N m");
  CHECK(worst_m < 1e-9);
  CHECK(worst_r < 1e-9);
  CHECK(hogging <= 1e-6 * P * L);
}

TEST_CASE(
    "girder deck: a girder whose section changes from span to span gives the continuous "
    "beam's pier moment (Clapeyron's three moments)",
    "[physics]") {
  // One girder under a 2 m slab over two 20 m spans on their three end lines: a 1.2 m web in span
  // 1, a 0.8 m web in span 2 ("sections", one per span). A load P at mid-span of span 1 puts over
  // the pier M_B = -P a (L1^2 - a^2) / (2 L1 I1 (L1 / I1 + L2 / I2)) (the theorem of three
  // moments for spans of their own E I; a measured from the far support): with I1 / I2 = 2.64
  // that is -103.0 kN m, against -187.5 for one section (3 P L / 32), so a deck that ignored
  // span 2's own section would be 82 % off. Shear deformation (Timoshenko) and the slab's share
  // move it by a little: the tolerance is 1.5 %.
  const double P = 1e5, L = 20, a = 10, E = 30e9;
  auto composite_I = [](double d) {
    const double As = 0.4, Aw = 0.4 * d, e = 0.1 + d / 2, zc = e * Aw / (As + Aw);
    return 2 * 0.008 / 12 + As * zc * zc + 0.4 * d * d * d / 12 + Aw * (e - zc) * (e - zc);
  };
  const double I1 = composite_I(1.2), I2 = composite_I(0.8);
  const double expected = -P * a * (L * L - a * a) / (2 * L * I1 * (L / I1 + L / I2));
  (void)E;
  DeckConfig c = OneGirder(0.25);
  c.spans = {L, L};
  c.fe.slabs.resize(2, c.fe.slabs.front());
  Girder deep = c.fe.girders.front(), shallow = deep;
  shallow.web_depth = 0.8;
  deep.y = shallow.y = 0;
  c.fe.girders.front().per_span = {deep, shallow};
  std::string error;
  REQUIRE(c.IsValid(&error));
  const FeDeck deck(c);
  const EffectFunctionals f = deck.CompileEffects({Effect(EffectKind::kSectionMoment, "M:P2", L)});
  const double M = f.G.col(0).dot(deck.Solve(deck.PointLoad(a, 1.0, P)));
  INFO("pier moment " << M << " N m against the three moments' " << expected << " N m");
  CHECK(M == Approx(expected).epsilon(0.015));
}

// A crossing on the finite-element deck (deck/fe/fe_tracks.cpp, fe_effects.cpp) against what
// it must equal: the statics of a simply supported span (section moment, reactions and shears of
// a slab are a beam's, exactly, by equilibrium over the width), the deck's own direct static
// solution whatever the modes kept (the mode-acceleration method, deck.hpp invariant 3), the same
// bits in every batch, and the Ritz plate on the paper's deck (an independent discretisation of
// the same orthotropic plate).
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <numbers>

#include "bridgemc/config_error.hpp"
#include "deck/fe/fe_deck.hpp"
#include "engine_cases.hpp"

using namespace bridgemc;
using namespace bridgemc::internal;
using testcase::Effect;

namespace {

// The example slab (examples/decks/rect_slab.json or skew_slab.json) with `effects`.
CaseConfig Slab(const char* file, std::vector<EffectConfig> effects) {
  std::string path = "examples/decks/";  // appended: GCC 12 warns falsely on "..." + std::string
  path += file;
  CaseConfig c = LoadCaseConfig(testutil::Source(path));
  c.effects = std::move(effects);
  c.effects_given = true;
  c.ApplyDefaults();
  return c;
}

// One load path (built field by field: GCC 12 warns falsely on a braced string literal here).
std::vector<LoadPath> Path(double y) {
  LoadPath p;
  p.name = "lane";
  p.y = y;
  return {p};
}

}  // namespace

TEST_CASE(
    "finite-element crossing: a simply supported slab's section moment, reactions and shears are "
    "the beam's statics at every position",
    "[physics]") {
  // The 20 m square slab under its 100 kN force on the centreline: the moment over the whole
  // width at mid-span, the reactions and the shears beside the supports are statically
  // determinate (the plate's equilibrium integrated across a width with free edges is the
  // beam's), so the FE deck's end forces must give them to rounding: 1e-9 of P L.
  const double P = 1e5, L = 20;
  CaseConfig c =
      Slab("rect_slab.json", {Effect(EffectKind::kSectionMoment, "M:S", 10),
                              Effect(EffectKind::kReaction, "R:A", 0, 0, 1),
                              Effect(EffectKind::kReaction, "R:B", 0, 0, 2),
                              Effect(EffectKind::kSectionShear, "V:A", 0, 0, 1, ShearSide::kRight),
                              Effect(EffectKind::kSectionShear, "V:B", 0, 0, 2, ShearSide::kLeft)});
  for (bool correction : {true, false}) {
    c.solver.static_correction = correction;
    testcase::Runner run(c);
    const Crossing& crossing = *run.crossing;
    std::vector<double> v(5), forces(1);
    double worst = 0;
    for (double a = 0.05; a < L; a += 0.45) {
      crossing.StaticEffects(a, v.data(), nullptr, forces.data());
      const double Pa = forces[0];
      REQUIRE(Pa == Approx(P).epsilon(1e-12));  // a moving force: the load itself
      const double beam[5] = {Pa * std::min(a, 10.0) * (L - std::max(a, 10.0)) / L,
                              Pa * (1 - a / L), Pa * a / L, Pa * (1 - a / L), -Pa * a / L};
      for (int e = 0; e < 5; ++e) {
        INFO("load at " << a << " m, effect " << c.effects[e].label << ": " << v[e] << " against "
                        << beam[e]);
        worst = std::max(worst, std::abs(v[e] - beam[e]) / (e == 0 ? P * L : P));
      }
    }
    INFO("static correction " << correction << ": worst error " << worst
                              << " of P L (moment) or P");
    // Without the static correction the kept modes alone miss the residual flexibility: the
    // check must see it (the 7 modes of the example miss a few % of a reaction).
    if (correction) {
      CHECK(worst < 1e-9);
    } else {
      CHECK(worst > 1e-3);
    }
  }

  // Skewed 30 degrees: the reactions of the two support lines sum to the load at every position
  // (and the acute corners lift: a strip reaction of support A goes negative somewhere).
  CaseConfig s = Slab("skew_slab.json", {Effect(EffectKind::kReaction, "R:A", 0, 0, 1),
                                         Effect(EffectKind::kReaction, "R:B", 0, 0, 2)});
  testcase::Runner run(s);
  std::vector<double> v(2), forces(1);
  const double start = s.deck.LineStart(5.0);
  double worst = 0;
  for (double a = start + 0.05; a < start + L; a += 0.45) {
    run.crossing->StaticEffects(a, v.data(), nullptr, forces.data());
    worst = std::max(worst, std::abs(v[0] + v[1] - forces[0]) / P);
  }
  INFO("skewed slab: worst |R_A + R_B - P| / P = " << worst);
  CHECK(worst < 1e-9);
}

TEST_CASE(
    "finite-element crossing: the static reference is the deck's own static solution, whatever "
    "the modes kept",
    "[physics]") {
  // The paper's truck on the square and the skewed slab (four wheel lines, each entering the
  // skewed deck at its own x): the crossing's quasi-static deflections and moments (kept modes
  // plus the residual tracks and the residual pairs between wheels) against the FE deck's direct
  // solve under the same wheel forces. Both are exact forms of one linear system: 1e-8 of the
  // largest value; with the static correction off, the kept modes alone are measurably off.
  const CaseConfig paper = testcase::Paper();
  for (const char* file : {"rect_slab.json", "skew_slab.json"}) {
    for (int modes : {7, 20}) {
      for (bool correction : {true, false}) {
        CaseConfig c = Slab(file, {});
        const double t = c.deck.LineStart(1.0);
        c.effects = {Effect(EffectKind::kDeflection, "w1", 10 + 5 * t, 5),
                     Effect(EffectKind::kDeflection, "w2", 6 + 2 * t, 2),
                     Effect(EffectKind::kDeflection, "w3", 15 + 8.5 * t, 8.5),
                     Effect(EffectKind::kMomentX, "mx", 10 + 4 * t, 4),
                     Effect(EffectKind::kMomentY, "my", 12 + 6 * t, 6),
                     Effect(EffectKind::kSectionMoment, "ms", 10 + 5 * t),
                     Effect(EffectKind::kStripMoment, "strip", 7 + 5 * t)};
        c.effects.back().y0 = 2.5, c.effects.back().y1 = 6.2;
        c.vehicle = paper.vehicle;
        c.load_paths = Path(5.0);
        c.deck.modes.count = modes;
        c.deck.fe.element_size =
            0.5;  // exactness does not depend on the mesh; a coarse one is quick
        c.solver.static_correction = correction;
        testcase::Runner run(c);
        const Crossing& crossing = *run.crossing;
        const auto& deck = dynamic_cast<const FeDeck&>(crossing.deck());
        const EffectFunctionals g = deck.CompileEffects(c.effects);
        const VehicleModel& vehicle = crossing.vehicle();
        const int nc = vehicle.contact_count(), ne = static_cast<int>(c.effects.size());
        std::vector<double> v(ne), forces(nc), worst(ne, 0.0), scale(ne, 0.0);
        for (double front = 2; front < c.deck.extent() + vehicle.length(); front += 1.7) {
          crossing.StaticEffects(front, v.data(), nullptr, forces.data());
          Eigen::VectorXd f = Eigen::VectorXd::Zero(deck.dofs());
          for (int k = 0; k < nc; ++k) {
            const double x = front - vehicle.contacts[k].behind_front;
            const double y = 5.0 + vehicle.contacts[k].y_offset;
            const double along = x - deck.LineStart(y);
            if (along > 0 && along < c.deck.length()) f += deck.PointLoad(x, y, forces[k]);
          }
          const Eigen::VectorXd u = deck.Solve(f);
          for (int e = 0; e < ne; ++e) {
            const double direct = g.G.col(e).dot(u);
            worst[e] = std::max(worst[e], std::abs(v[e] - direct));
            scale[e] = std::max(scale[e], std::abs(direct));
          }
        }
        double rel = 0;
        for (int e = 0; e < ne; ++e) {
          INFO(file << ", " << modes << " modes, correction " << correction << ": "
                    << c.effects[e].label << " off by " << worst[e] / scale[e]);
          rel = std::max(rel, worst[e] / scale[e]);
          CHECK(scale[e] > 0);
        }
        INFO(file << ", " << modes << " modes, correction " << correction << ": worst " << rel);
        if (correction) {
          CHECK(rel < 1e-8);
        } else {
          CHECK(rel > 1e-3);
        }
      }
    }
  }
}

TEST_CASE(
    "finite-element crossing: a run's numbers are the same bits whatever batch it runs in (a "
    "truck on the skewed slab)",
    "[unit]") {
  CaseConfig c = Slab("skew_slab.json", {});
  c.vehicle = testcase::Paper().vehicle;
  c.load_paths = Path(4.0);
  c.effects = {Effect(EffectKind::kDeflection, "w:C", 10 + 5 * c.deck.LineStart(1.0), 5),
               Effect(EffectKind::kReaction, "R:A", 0, 0, 1)};
  c.road.iso_class.assign(1, 'C');  // (a literal here trips GCC 12's -Wrestrict)
  c.contact.model = ContactModel::kUnilateral;
  testcase::Runner run(c);
  const int n = 6;
  std::vector<RoadSample> roads;
  for (int i = 0; i < n; ++i)
    roads.push_back(DrawRoadSample(c.road, run.runner.terms(), c.road.EffectiveAr(),
                                   SampleRandom(5, 2, static_cast<std::uint32_t>(i))));
  std::vector<RunSummary> alone(n);
  for (int i = 0; i < n; ++i) {
    alone[i] = run.Run(80, roads[i]);
    REQUIRE(alone[i].ok);
  }
  std::vector<RunSummary> out(n);
  RunWorkspace ws;
  std::vector<RoadSample> shuffled = {roads[3], roads[0], roads[5], roads[1], roads[4], roads[2]};
  const int order[] = {3, 0, 5, 1, 4, 2};
  run.runner.RunBatch(*run.crossing, 80, shuffled, &ws, out);
  for (int l = 0; l < n; ++l) {
    std::string what;
    const bool same = testcase::Identical(alone[order[l]], out[l], &what);
    INFO("sample " << order[l] << " at lane " << l << ": " << what);
    CHECK(same);
  }
}

TEST_CASE(
    "finite-element crossing: the paper's deck as finite elements gives the Ritz plate's DAFs",
    "[physics]") {
  // The paper's case (class C road, 100 km/h, load case 3, 25 modes, dt 1 ms) on its orthotropic
  // deck written as a finite-element Kirchhoff plate (deck.model, no basis), against the Ritz
  // plate on the same road: the deflections, section moments, reactions and shears within 0.5 %
  // in static peak and in DAF (the figure). Measured: DAFs within 0.19 %, static peaks
  // within 0.30 % (deflections) and 0.003 % (the rest). The moments per width and the strip
  // moments are reported, not held: the Ritz plate's static basis does not resolve a moment
  // beside a wheel (issue 24: 12.6 % off with 20 Legendre terms), and the elements' moment under
  // a wheel converges with the mesh, not with the modes.
  CaseConfig ritz = testcase::Paper();
  CaseConfig fe = ritz;
  fe.deck.model = DeckModel::kFiniteElement;
  fe.deck.basis = RitzBasis{};
  fe.deck.fe.from_material = false;  // the plate by its rigidities
  const RunSummary a = testcase::Runner(ritz).Run(100), b = testcase::Runner(fe).Run(100);
  REQUIRE(a.ok);
  REQUIRE(b.ok);
  REQUIRE(a.effects.size() == b.effects.size());
  double held = 0, reported = 0;
  for (std::size_t e = 0; e < a.effects.size(); ++e) {
    const EffectResult &r = a.effects[e], &f = b.effects[e];
    const double sr = std::max(std::abs(r.sta_max), std::abs(r.sta_min));
    const double sf = std::max(std::abs(f.sta_max), std::abs(f.sta_min));
    const double d = std::max(std::abs(f.daf / r.daf - 1), std::abs(sf / sr - 1));
    INFO(r.label << ": DAF " << f.daf << " (FE) against " << r.daf << " (Ritz), static " << sf
                 << " against " << sr);
    const bool plate_moment = r.kind == EffectKind::kMomentX || r.kind == EffectKind::kStripMoment;
    if (plate_moment) {
      reported = std::max(reported, d);
    } else {
      held = std::max(held, d);
      CHECK(d < 0.005);
    }
  }
  WARN("paper deck, FE against Ritz: deflections, sections, reactions, shears within "
       << 100 * held << " %; moments per width and strip moments within " << 100 * reported
       << " %");
}

TEST_CASE(
    "finite-element crossing: the deflection right under the examples' point load converges "
    "with the mesh as the Reissner-Mindlin plate's logarithm says",
    "[physics]") {
  // The examples' quasi-static deflection at the centre with the 100 kN force there: at the
  // mesh the deck chooses and at 0.1 m elements. A Reissner-Mindlin plate's deflection under a
  // point force is singular, w ~ P ln(1 / r) / (2 pi kappa G h): refining from h1 to h2 adds about
  // P ln(h1 / h2) / (2 pi kappa G h) (2.4e-6 m here) to what the bending part converges to.
  // Measured: square 3.0523 -> 3.0554 mm (+0.10 %), skewed 2.0365 -> 2.0410 mm (+0.22 %): the
  // deflection under the load is the mesh's to within 0.5 % (the 3 %).
  const double P = 1e5, G = 30e9 / 2.4, h = 0.6, kappa = 5.0 / 6;
  for (const char* file : {"rect_slab.json", "skew_slab.json"}) {
    double w[2] = {0, 0}, size[2] = {0, 0};
    for (int fine = 0; fine < 2; ++fine) {
      CaseConfig c = Slab(file, {});
      const double xc = 10 + c.deck.LineStart(5.0);
      c.effects = {Effect(EffectKind::kDeflection, "w:C", xc, 5)};
      if (fine) c.deck.fe.element_size = 0.1;
      testcase::Runner run(c);
      std::vector<double> v(1), forces(1);
      run.crossing->StaticEffects(xc, v.data(), nullptr, forces.data());
      w[fine] = v[0];
      size[fine] = run.crossing->deck().config().fe.element_size;
    }
    const double singular =
        P * std::log(size[0] / size[1]) / (2 * std::numbers::pi * kappa * G * h);
    INFO(file << ": w under the load " << w[0] << " m at " << size[0] << " m elements, " << w[1]
              << " m at " << size[1] << " m; the singular part's share of the change " << singular
              << " m");
    CHECK(w[1] < w[0]);  // downward, and more so on the finer mesh
    CHECK(std::abs(w[1] / w[0] - 1) < 0.005);
    CHECK(std::abs(w[0] - w[1]) > 0.5 * singular);
  }
}

TEST_CASE(
    "finite-element crossing: bridgemc converge refines a finite-element deck's mesh instead of a "
    "static basis",
    "[cli]") {
  // The skewed example slab with the paper's truck on a class C road: the third refinement is
  // elements 1 / sqrt(2) the chosen size (the Ritz plate's is ten more static terms, which a
  // finite-element deck has not). Measured: every DAF moves by < 0.12 % under each refinement.
  testutil::TempDir dir;
  nlohmann::json j =
      nlohmann::json::parse(std::ifstream(testutil::Source("examples/decks/skew_slab.json")));
  j["vehicle"] = testutil::PaperJson()["vehicle"];
  j["load_paths"] = {{{"name", "lane"}, {"y", 3.0}}};
  j["road"] = {{"class", "C"}, {"seed", 1}};
  j.erase("effects");
  testutil::WriteJson(dir.File("skew_truck.json"), j);
  const auto r =
      testutil::Run(std::string(BRIDGEMC_EXE) + " converge " + dir.File("skew_truck.json") +
                    " --roads 3 --effects S1G3,M:S1,R:P1,V:P2 --json");
  REQUIRE(r.exit_code == 0);
  const nlohmann::json c = nlohmann::json::parse(r.std_out);
  REQUIRE(c["refinements"].size() == 3);
  CHECK(c["refinements"][2]["name"] == "mesh");
  CHECK(c["within_tolerance"] == true);
  for (const nlohmann::json& e : c["effects"])
    for (const char* name : {"modes", "dt", "mesh"}) {
      INFO(e["effect"] << " " << name << ": " << e[name].dump());
      CHECK(std::abs(e[name]["mean_change"].get<double>()) < 0.005);
    }
}

// Accurate by default (accuracy.hpp): a case that states no modes and no time step has them
// chosen from its DAF tolerance, and every effect's DAF is then within the tolerance of a
// converged computation.
//
// The reference is the same model converged in its discretisation: 200 modes (to 265 Hz, against
// road content to 79 Hz at 100 km/h) and dt = 0.125 ms. That it is converged is checked here as
// well: 150 modes with dt = 0.25 ms move no DAF by more than 0.25 % from it (measured: 0.24 % for
// the end support's reaction R:P1, whose DAF is below 1; <= 0.06 % for the effects of
// docs/accuracy.md's table), a quarter of the tolerance it judges. (At equal modes and step the
// model matched an independent plate finite-element code within 0.004 %, so the discretisation is
// the error left.) The last test holds the chosen settings to an independent reference: the
// finite-element deck.
#include <algorithm>
#include <catch2/catch.hpp>

#include "engine_cases.hpp"

namespace {

using namespace bridgemc;

// The paper's case at `speed_kmh` on `road` ("smooth", "B", "C"), with the modes and the step
// left to the tolerance, or set to `modes` and `dt`.
CaseConfig PaperAt(const std::string& road, double speed_kmh, int modes = 0, double dt = 0) {
  CaseConfig c = testcase::Paper();
  c.deck.modes.count = modes;
  c.deck.modes.fmax_hz = 0;
  c.deck.basis.static_transverse_terms = 0;  // paper.json pins 0.9's Legendre basis
  c.solver.dt = dt;
  c.run.speed_kmh = speed_kmh;
  c.road.iso_class = road == "smooth" ? "" : road;
  c.road.A_r = 0;
  return c;
}

std::vector<double> Dafs(const CaseConfig& c, std::uint64_t seed,
                         std::vector<std::string>* labels) {
  testcase::Runner r(c);
  const RunSummary run = r.Run(c.run.speed_kmh, seed);
  REQUIRE(run.ok);
  std::vector<double> dafs;
  if (labels) labels->clear();
  for (const EffectResult& e : run.effects) {
    dafs.push_back(e.daf);
    if (labels) labels->push_back(e.label);
  }
  return dafs;
}

// The largest |DAF / reference - 1| over the effects whose label starts with `prefix` ("" for
// the deflections: labels without a colon).
double WorstOf(const std::vector<std::string>& labels, const std::vector<double>& a,
               const std::vector<double>& ref, const std::string& prefix) {
  double worst = 0;
  for (std::size_t i = 0; i < labels.size(); ++i) {
    const bool deflection = labels[i].find(':') == std::string::npos;
    if (prefix.empty() ? !deflection : labels[i].rfind(prefix, 0) != 0) continue;
    worst = std::max(worst, std::abs(a[i] / ref[i] - 1));
  }
  return worst;
}

}  // namespace

TEST_CASE("the reference of the accuracy test is converged in modes and time step",
          "[physics][accuracy]") {
  std::vector<std::string> labels;
  const auto ref = Dafs(PaperAt("C", 100, 200, 1.25e-4), 1, &labels);
  const auto coarser = Dafs(PaperAt("C", 100, 150, 2.5e-4), 1, nullptr);
  for (std::size_t i = 0; i < ref.size(); ++i) {
    INFO(labels[i] << ": " << coarser[i] << " against " << ref[i]);
    CHECK(std::abs(coarser[i] / ref[i] - 1) <= 2.5e-3);
  }
}

TEST_CASE(
    "with no modes and no time step stated, every effect's DAF is within 1 % of converged "
    "(moments per width 1.5 %) on smooth, class B and class C roads at 60 and 100 km/h",
    "[physics][accuracy]") {
  // The stated defaults of 0.6 (25 modes, 1 ms) were up to 11.6 % off here (V:P2, class C,
  // 100 km/h; docs/accuracy.md); the chosen settings measured <= 0.36 % over three roads each.
  for (const char* road : {"smooth", "B", "C"}) {
    for (double speed : {60.0, 100.0}) {
      std::vector<std::string> labels;
      const CaseConfig chosen = PaperAt(road, speed);
      const auto dafs = Dafs(chosen, 2, &labels);
      const auto ref = Dafs(PaperAt(road, speed, 200, 1.25e-4), 2, nullptr);
      INFO(road << " at " << speed << " km/h");
      REQUIRE(dafs.size() == ref.size());
      CHECK(WorstOf(labels, dafs, ref, "") <= 0.01);      // deflections
      CHECK(WorstOf(labels, dafs, ref, "M:") <= 0.01);    // section and pier moments
      CHECK(WorstOf(labels, dafs, ref, "R:") <= 0.01);    // reactions
      CHECK(WorstOf(labels, dafs, ref, "V:") <= 0.01);    // shears
      CHECK(WorstOf(labels, dafs, ref, "Mx:") <= 0.015);  // moments per width
      // Every kind is there to be judged.
      for (const char* kind : {"M:S2", "M:P2", "R:P2", "V:P2", "Mx:S2G3", "S2G3"})
        CHECK(std::find(labels.begin(), labels.end(), kind) != labels.end());
    }
  }
}

TEST_CASE("the stated defaults of 0.6 are coarser than a 1 % tolerance, and are warned about",
          "[physics][accuracy]") {
  // The test above would pass with any fine setting; this one shows the rule is needed: 25
  // modes and 1 ms miss the pier's reaction by more than the tolerance, and say so.
  std::vector<std::string> labels;
  const CaseConfig stated = PaperAt("C", 100, 25, 1e-3);
  const auto dafs = Dafs(stated, 2, &labels);
  const auto ref = Dafs(PaperAt("C", 100, 200, 1.25e-4), 2, nullptr);
  CHECK(WorstOf(labels, dafs, ref, "R:") > 0.02);
  const CaseRunner runner(stated);
  int warned = 0;
  for (const std::string& w : runner.warnings()) {
    warned += w.rfind("deck.modes: the kept modes reach", 0) == 0;
    warned += w.rfind("solver.dt: 0.001 s is coarser", 0) == 0;
  }
  CHECK(warned == 2);
  // The chosen ones are not warned about, and say what they are.
  const CaseRunner chosen(PaperAt("C", 100));
  for (const std::string& w : chosen.warnings()) {
    CHECK(w.find("deck.modes:") == std::string::npos);
    CHECK(w.find("solver.dt:") == std::string::npos);
  }
  CHECK(chosen.accuracy().modes_chosen);
  CHECK(chosen.accuracy().dt_chosen);
  CHECK(chosen.config().deck.modes.fmax_hz == Approx(1.25 * 100 / 3.6 * 2.83));
  CHECK(chosen.config().solver.dt == 0.00044);  // 0.452 ms, to two digits
}

TEST_CASE(
    "with no modes and no time step stated, the paper case's DAFs against an independent "
    "reference: its deck as finite elements, converged",
    "[long]") {
  // The reference above is the Ritz plate itself, converged in modes and step: it shares the
  // plate's static basis. This one is another discretisation of the same Kirchhoff plate: the
  // finite-element deck (MITC4, the paper's rigidities, no shear deformation; docs/fe_deck.md)
  // at 0.2 m elements, 110 modes (to 125 Hz: road content reaches 79 Hz at 100 km/h) and dt =
  // 0.25 ms. Its own convergence (measured, class C at 100 km/h): 0.3 -> 0.2 m moves the DAFs of
  // S2G3, M:S2, M:P2, R:P2, V:P2 by <= 0.11 % and Mx:S2G3's by 0.63 %; the static Mx:S2G3 is
  // within 0.1 % from 0.3 to 0.17 m, where the Ritz plate's moves 4 % from 20 to 40 static
  // terms. Long form (BRIDGEMC_LONG=1): smooth, B and C at 60 and 100 km/h, 0.2 m; short form
  // (CI): class C at 100 km/h on 0.3 m elements.
  //
  // Held: every default effect within 1 % (the issue: S2G3, M:S2, M:P2, R:P2, V:P2 within 1 %,
  // Mx:S2G3 within 1.5 %). Measured, long form, smooth / B / C at 60 / 100 km/h: deflections,
  // section moments, reactions and shears within 0.06, 0.13, 0.30, 0.17, 0.34, 0.26 %; moments
  // per width 0.02, 0.03, 0.17, 0.24, 0.32, 0.16 % (Mx:S2G3 on class C at 60 km/h 1.0272 against
  // 1.0305); strip moments 0.01, 0.13, 0.20, 0.18, 0.35, 0.22 %. With bridgemc 0.9's static basis
  // (20 Legendre terms across) the moments per width were 5.3 % off there (0.976) and the strips
  // 1.3 %: the static basis's elements across (static_basis.hpp) are what closed it.
  const char* long_form = std::getenv("BRIDGEMC_LONG");
  const bool full = long_form && std::string(long_form) == "1";
  const std::vector<std::string> roads =
      full ? std::vector<std::string>{"smooth", "B", "C"} : std::vector<std::string>{"C"};
  const std::vector<double> speeds = full ? std::vector<double>{60, 100} : std::vector<double>{100};
  for (const std::string& road : roads) {
    for (double speed : speeds) {
      std::vector<std::string> labels;
      const auto dafs = Dafs(PaperAt(road, speed), 2, &labels);
      CaseConfig fe = PaperAt(road, speed, 110, 2.5e-4);
      fe.deck.model = DeckModel::kFiniteElement;
      fe.deck.basis = RitzBasis{};
      fe.deck.fe.from_material = false;  // the plate by its rigidities
      fe.deck.fe.element_size = full ? 0.2 : 0.3;
      std::vector<std::string> fe_labels;
      const auto ref = Dafs(fe, 2, &fe_labels);
      REQUIRE(fe_labels == labels);
      double held = 0, mx = 0, strips = 0, mx_chosen = 0, mx_ref = 0;
      for (std::size_t i = 0; i < labels.size(); ++i) {
        const std::string& l = labels[i];
        const double d = std::abs(dafs[i] / ref[i] - 1);
        INFO(road << " at " << speed << " km/h, " << l << ": " << dafs[i] << " against " << ref[i]);
        if (l == "Mx:S2G3") mx_chosen = dafs[i], mx_ref = ref[i];
        if (l.rfind("Mx:", 0) == 0) {
          mx = std::max(mx, d);
        } else if (l.rfind("M:", 0) == 0 && l.find('G') != std::string::npos) {
          strips = std::max(strips, d);
        } else {
          held = std::max(held, d);
        }
        // The short form's 0.3 m reference is itself 0.63 % off in Mx:S2G3's DAF (above): its
        // moments per width are held to the 1.5 % (measured 0.87 %).
        const bool per_width = l.rfind("Mx:", 0) == 0 || l.rfind("My:", 0) == 0;
        CHECK(d <= (per_width && !full ? 0.015 : 0.01));
      }
      WARN(road << " at " << speed << " km/h against the finite-element reference: deflections, "
                << "sections, reactions, shears within " << 100 * held << " %; moments per width "
                << 100 * mx << " % (Mx:S2G3 " << mx_chosen << " against " << mx_ref
                << "), strip moments " << 100 * strips << " %");
    }
  }
}

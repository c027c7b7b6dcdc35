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
// the error left; a finite-element deck, issue 25, will give an independent reference in the test.)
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

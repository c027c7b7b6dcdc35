// The paper's case: convergence in time and modes, the quasi-static limit, symmetry, the two
// couplings, unilateral contact, and failures reported as failures.
#include <catch2/catch.hpp>
#include <cmath>

#include "engine_cases.hpp"

using namespace bridgemc;
using testcase::MaxRelativeDafChange;

TEST_CASE("paper case, smooth road: halving dt or adding modes above 30 Hz moves no DAF 0.3 %",
          "[physics]") {
  // Measured: <= 0.04 % for both. The static correction makes the truncated modes' quasi-static
  // part exact, so 25 modes (all those below 30 Hz) suffice.
  CaseConfig c = testcase::Paper();
  c.road = RoadConfig{};
  for (int lc : {1, 3}) {
    c.run.load_case = lc;
    testcase::Runner base(c);
    CaseConfig half = c;
    half.solver.dt = 0.5e-3;
    testcase::Runner fine_dt(half);
    CaseConfig more = c;
    more.deck.modes = {0, 60.0};
    testcase::Runner more_modes(more);
    for (double v : {100.0, 133.0}) {
      const RunSummary a = base.Run(v), b = fine_dt.Run(v), m = more_modes.Run(v);
      INFO("load case " << lc << ", " << v << " km/h: dt/2 " << MaxRelativeDafChange(a, b)
                        << ", modes to 60 Hz " << MaxRelativeDafChange(a, m));
      CHECK(MaxRelativeDafChange(a, b) < 3e-3);
      CHECK(MaxRelativeDafChange(a, m) < 3e-3);
    }
  }
}

TEST_CASE("paper case, class C road: the convergence a rough road allows", "[physics]") {
  // A point contact passes road content up to 2.83 cycles/m (79 Hz at 100 km/h) into the deck,
  // so modes above 30 Hz respond dynamically: 25 modes stay within 1.5 % of 120 Hz at dt/2, and
  // 60 Hz within 0.7 % (measured 1.3 % and 0.6 % at worst); dt/2 moves them by < 0.4 %.
  CaseConfig c = testcase::Paper();
  c.run.load_case = 1;
  CaseConfig ref = c;
  ref.deck.modes = {0, 120.0};
  ref.solver.dt = 0.5e-3;
  CaseConfig m60 = c;
  m60.deck.modes = {0, 60.0};
  CaseConfig half = c;
  half.solver.dt = 0.5e-3;
  testcase::Runner a(c), r(ref), b(m60), h(half);
  for (std::uint64_t seed : {1, 7}) {
    const RunSummary s25 = a.Run(133.0, seed), s60 = b.Run(133.0, seed), sref = r.Run(133.0, seed),
                     sh = h.Run(133.0, seed);
    INFO("seed " << seed << ": 25 modes " << MaxRelativeDafChange(sref, s25) << ", 60 Hz "
                 << MaxRelativeDafChange(sref, s60) << ", dt/2 " << MaxRelativeDafChange(s25, sh));
    CHECK(MaxRelativeDafChange(sref, s25) < 0.015);
    CHECK(MaxRelativeDafChange(sref, s60) < 0.007);
    CHECK(MaxRelativeDafChange(s25, sh) < 0.004);
  }
}

TEST_CASE("the quasi-static reference equals a crawl, and DAF -> 1 as speed -> 0", "[physics]") {
  // Crawling at 0.5 m/s on a smooth road the truck is in static equilibrium at every instant up
  // to transients of relative size ~(v / (f L))^2: DAF within 0.5 % of 1 (measured 2e-5), and
  // within 1e-4 at 0.1 m/s.
  CaseConfig c = testcase::Paper();
  c.road = RoadConfig{};
  for (int lc : {1, 3}) {
    c.run.load_case = lc;
    testcase::Runner run(c);
    const RunSummary crawl = run.Run(0.5 * 3.6);
    REQUIRE(crawl.ok);
    for (const auto& p : crawl.points) {
      INFO(p.label << ": " << p.daf);
      CHECK(p.daf == Approx(1.0).epsilon(5e-3));
      CHECK(p.daf == Approx(1.0).epsilon(1e-4));
    }
  }
  c.run.load_case = 3;
  testcase::Runner slow(c);
  for (const auto& p : slow.Run(0.1 * 3.6).points) CHECK(p.daf == Approx(1.0).epsilon(1e-4));
}

TEST_CASE("a symmetric load path gives DAFs symmetric about the centreline", "[physics]") {
  // Load case 3 runs on the centreline; the truck is symmetric and both tracks share the road.
  CaseConfig c = testcase::Paper();
  c.run.load_case = 3;
  testcase::Runner run(c);
  for (std::uint64_t seed : {1, 2}) {
    const auto d = testcase::Dafs(run.Run(100.0, seed));
    for (int s = 1; s <= 3; ++s) {
      for (int g = 1; g <= 2; ++g) {
        std::string a = "S", b = "S";  // appended: GCC 12 warns falsely on "S" + std::string&&
        a += std::to_string(s) + "G" + std::to_string(g);
        b += std::to_string(s) + "G" + std::to_string(6 - g);
        CHECK(std::abs(d.at(a) - d.at(b)) < 1e-6);
      }
    }
  }
}

TEST_CASE("iterative and direct coupling agree to 1e-6 on every DAF", "[physics]") {
  for (ContactModel contact : {ContactModel::kLinear, ContactModel::kUnilateral}) {
    CaseConfig c = testcase::Paper();
    c.run.load_case = 1;
    c.contact.model = contact;
    CaseConfig it = c;
    it.solver.coupling = Coupling::kIterative;
    testcase::Runner direct(c), iterative(it);
    const RunSummary a = direct.Run(100.0, 3), b = iterative.Run(100.0, 3);
    REQUIRE(a.ok);
    REQUIRE(b.ok);
    CHECK(a.lift_off_steps > 0);  // a rough road that makes wheels lift: the hard case
    CHECK(a.lift_off_steps == b.lift_off_steps);
    CHECK(b.mean_iterations > 2.0);
    for (std::size_t i = 0; i < a.points.size(); ++i)
      CHECK(std::abs(a.points[i].daf - b.points[i].daf) < 1e-6);
    for (std::size_t k = 0; k < a.wheels.size(); ++k)
      CHECK(a.wheels[k].max_N == Approx(b.wheels[k].max_N).epsilon(1e-8));
  }
}

TEST_CASE("linear contact reports lift-off, unilateral contact never pulls", "[physics]") {
  // docs/model.md: on class C at 100 km/h the tandem wheels lose contact in nearly every run.
  CaseConfig c = testcase::Paper();
  testcase::Runner linear(c);
  c.contact.model = ContactModel::kUnilateral;
  testcase::Runner unilateral(c);
  const RunSummary a = linear.Run(100.0, 5), b = unilateral.Run(100.0, 5);
  REQUIRE(a.ok);
  REQUIRE(b.ok);
  double min_linear = 1e30, min_unilateral = 1e30;
  for (const auto& w : a.wheels) min_linear = std::min(min_linear, w.min_N);
  for (const auto& w : b.wheels) min_unilateral = std::min(min_unilateral, w.min_N);
  CHECK(min_linear < 0);
  CHECK(min_unilateral == 0.0);
  CHECK(a.lift_off_steps > 0);
  CHECK(b.lift_off_steps > 0);
  // Wheels 2, 3, 5, 6 (the tandem) lift; every wheel's DLC is positive and finite.
  CHECK(a.wheels[1].lift_off_steps > 0);
  for (const auto& w : a.wheels) CHECK((w.dlc > 0 && std::isfinite(w.dlc)));
}

TEST_CASE("a smooth road, point contact: the truck's own statics hold under way", "[physics]") {
  // Mean contact force over a crossing equals the static load within the DLC's sampling noise.
  CaseConfig c = testcase::Paper();
  c.road = RoadConfig{};
  testcase::Runner run(c);
  const RunSummary s = run.Run(80.0);
  REQUIRE(s.ok);
  CHECK(s.lift_off_steps == 0);
  for (const auto& w : s.wheels) {
    CHECK(w.min_N > 0.5 * w.static_N);
    CHECK(w.max_N < 1.5 * w.static_N);
  }
}

TEST_CASE("no speed makes a wheel fall between the grid's seams", "[physics]") {
  // Regression: at 10, 12, 20 and 93 km/h (dt = 1 ms) the tandem wheel reaches x = 0 within
  // rounding of a step; every rough-road run at those speeds diverged. All of them must run.
  CaseConfig c = testcase::Paper();
  c.road.iso_class = "A";
  testcase::Runner run(c);
  for (double v : {10.0, 12.0, 20.0, 93.0, 100.0}) {
    const RunSummary s = run.Run(v, 4);
    INFO(v << " km/h: " << s.error);
    CHECK(s.ok);
  }
}

TEST_CASE("a run that blows up is a failure with its reason, never a number", "[unit]") {
  // Validation refuses such a road (road.A_r <= limits::kMaxAr); the engine's guard stays, and is
  // tested here by handing the engine a road sample directly.
  CaseConfig c = testcase::Paper();
  testcase::Runner run(c);
  RoadSample road = DrawRoadSample(c.road, run.runner.terms(), 1e250, SampleRandom(1, 0, 0));
  const RunSummary s = run.Run(100.0, road);
  CHECK_FALSE(s.ok);
  CHECK_THAT(s.error, Catch::Contains("non-finite") || Catch::Contains("diverged"));
  for (const auto& p : s.points) CHECK(p.daf == 0.0);
  CaseConfig refused = testcase::Paper();
  refused.road.iso_class.clear();
  refused.road.A_r = 1e250;
  std::string why;
  CHECK_FALSE(refused.IsValid(&why));
  CHECK_THAT(why, Catch::Contains("road.A_r: must be <= 0.2"));
  CHECK(s.ToJson()["points"][0]["daf"].is_null());

  CaseConfig it = testcase::Paper();
  it.solver.coupling = Coupling::kIterative;
  it.solver.max_iterations = 1;
  testcase::Runner strict(it);
  const RunSummary f = strict.Run(100.0);
  CHECK_FALSE(f.ok);
  CHECK_THAT(f.error, Catch::Contains("did not converge in 1 iterations"));
}

TEST_CASE("the run-up: the truck reaches the deck in its stationary response", "[physics]") {
  // Class C, 100 km/h, load case 3, the road's period pinned at 600 m so that every run below
  // drives the same profile. With the run-up (solver.approach "auto": the speed times
  // ln(1000) / sigma of the truck's slowest excited mode) the start transient has decayed to 0.1 %
  // when the front axle reaches the deck: a run-up half as long again changes a DAF by little,
  // while the paper's start (at rest, front axle at x = 0) changes it by far more. Measured over 4
  // roads: the run-ups agree within 0.03 % (tolerance 0.2 %), the paper's start differs from
  // them by 3-13 % (asked: at least ten times the run-ups' difference).
  CaseConfig c = testcase::Paper();
  c.road.period = 600.0;
  c.solver.approach_auto = true;
  CaseConfig longer = c;
  const double t_run = VehicleRunUpTime(BuildVehicle(c.vehicle), true);
  longer.solver.approach_auto = false;
  longer.solver.approach = 1.5 * t_run * 100 / 3.6;
  CaseConfig paper = c;
  paper.solver.approach_auto = false;
  paper.solver.approach = 0;
  testcase::Runner a(c), b(longer), p(paper);
  CHECK(a.crossing->Approach(100 / 3.6) == Approx(t_run * 100 / 3.6));
  CHECK(t_run > 3);  // the body's bounce and pitch, ~1.5 Hz with ~8 % damping
  double worst_run_up = 0, least_paper = 1e9;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const RunSummary ra = a.Run(100, seed), rb = b.Run(100, seed), rp = p.Run(100, seed);
    REQUIRE(ra.ok);
    REQUIRE(rb.ok);
    REQUIRE(rp.ok);
    double run_up = 0, start = 0;
    for (std::size_t e = 0; e < ra.effects.size(); ++e) {
      if (ra.effects[e].kind != EffectKind::kDeflection) continue;
      run_up = std::max(run_up, std::abs(rb.effects[e].daf / ra.effects[e].daf - 1));
      start = std::max(start, std::abs(rp.effects[e].daf / ra.effects[e].daf - 1));
    }
    INFO("seed " << seed << ": run-up x1.5 changes a DAF by " << run_up << ", the paper's start by "
                 << start);
    CHECK(run_up < 0.002);
    worst_run_up = std::max(worst_run_up, run_up);
    least_paper = std::min(least_paper, start);
  }
  CHECK(least_paper > 10 * worst_run_up);
}

TEST_CASE("the run-up: every output within 0.2 % of a run-up three times as long", "[physics]") {
  // The rule (VehicleRunUpTime): every mode the start excites decays to 0.1 %, ln(1000) / sigma.
  // The paper's deck, class B at 80 km/h on a 2 km road (road.period pinned, so every run drives
  // one profile where they overlap; long waves, so the road under the wheels at the start is
  // centimetres high), 4 roads: every effect's DAF and every wheel's DLC and largest force with
  // the run-up against a run-up three times as long. The approaches differ by whole steps
  // (v dt), so every run samples the deck at the same positions: extremes sampled a fraction of a
  // step apart differ by up to (2 pi f dt)^2 / 8 for content at f, ~0.8 % for a wheel force's
  // 40 Hz at 1 ms, which would swamp what is measured here. Measured: the paper's truck 0.018 %
  // (206 m), the H20-44 0.068 % (562 m), the HS20-44 0.13 % (453 m: its bounce's 20.4 s; the
  // trailer's roll, not excited on one profile, is left out). bridgemc 0.9's rule (1 %,
  // ln(100) / sigma of the slowest mode) moved them by more: 0.41 % (137 m) and 1.16 % (375 m);
  // the HS20-44's 1280 m (its roll's) 4e-9. Asked > 0.2 % for one of them, so the test can tell
  // the rules apart.
  double worst_old_any = 0;
  for (const char* name : {"paper_truck", "h20_44", "hs20_44"}) {
    INFO(name);
    CaseConfig c = testcase::Paper();
    c.vehicle = ReadVehicleConfig(nlohmann::json(name));
    c.road.iso_class = "B";
    c.road.A_r = 0;
    c.road.period = 2000.0;
    c.solver.approach_auto = true;
    const VehicleModel truck = BuildVehicle(c.vehicle);
    const double v = 80 / 3.6, step = v * c.solver.dt;
    const double run_up = VehicleRunUpTime(truck, true) * v;  // m
    // bridgemc 0.9's rule as solver.run_up states it ({0.01, every mode}): ln(100) / sigma of
    // the slowest mode.
    const double old_run_up = VehicleRunUpTime(truck, true, RunUpRule{0.01, false}) * v;
    double sigma = 1e300;
    for (const VehicleMode& m : VehicleModes(truck)) sigma = std::min(sigma, m.decay_rate);
    CHECK(old_run_up == Approx(std::log(100.0) / sigma * v).epsilon(1e-14));
    auto pinned = [&](double length) {
      CaseConfig p = c;
      p.solver.approach_auto = false;
      p.solver.approach = run_up + std::round((length - run_up) / step) * step;
      return p;
    };
    testcase::Runner a(c), ref(pinned(3 * run_up)), old(pinned(old_run_up));
    CHECK(a.crossing->Approach(v) == Approx(run_up));
    double worst = 0, worst_old = 0;
    auto change = [](const RunSummary& x, const RunSummary& r) {
      double w = 0;
      for (std::size_t e = 0; e < x.effects.size(); ++e)
        w = std::max(w, std::abs(x.effects[e].daf / r.effects[e].daf - 1));
      for (std::size_t k = 0; k < x.wheels.size(); ++k) {
        w = std::max(w, std::abs(x.wheels[k].dlc / r.wheels[k].dlc - 1));
        w = std::max(w, std::abs(x.wheels[k].max_N / r.wheels[k].max_N - 1));
      }
      return w;
    };
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
      const RunSummary ra = a.Run(80, seed), rr = ref.Run(80, seed), ro = old.Run(80, seed);
      REQUIRE((ra.ok && rr.ok && ro.ok));
      worst = std::max(worst, change(ra, rr));
      worst_old = std::max(worst_old, change(ro, rr));
    }
    WARN(name << ": the run-up of " << run_up << " m changes an output by " << worst
              << " against three times as long; 0.9's " << old_run_up << " m by " << worst_old);
    CHECK(worst < 0.002);
    CHECK(worst > 0);  // the runs differ
    worst_old_any = std::max(worst_old_any, worst_old);
  }
  CHECK(worst_old_any > 0.002);
}

// Rayleigh damping (deck.rayleigh_damping): its two coefficients from the two frequencies and
// ratios given, and the free vibration of a crossing's deck after the load has left, each mode
// decaying at its own ratio alpha / (2 omega) + beta omega / 2 (measured from the modal
// coordinates' logarithmic decrement: an independent check of the whole chain, configuration,
// tables and time loop).
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "bridgemc/config_error.hpp"
#include "engine_cases.hpp"
#include "test_util.hpp"

using namespace bridgemc;
using namespace bridgemc::internal;

namespace {

struct ModalRecorder : StepObserver {
  std::vector<double> t, front;
  std::vector<std::vector<double>> q;  // per step, every mode
  int modes = 0;
  void Begin(long steps, int, int) override { t.reserve(steps); }
  void Modes(const double* qq, const double*, const double*) override {
    q.emplace_back(qq, qq + modes);
  }
  void Step(double time, double x, const double*, const double*) override {
    t.push_back(time), front.push_back(x);
  }
};

// The damping ratio of a decaying oscillation from its successive positive peaks (parabolic
// peak positions and values), over the samples from `from` on.
double LogDecrementRatio(const std::vector<double>& t, const std::vector<double>& y,
                         std::size_t from) {
  std::vector<double> tp, yp;
  for (std::size_t i = from + 1; i + 1 < y.size(); ++i) {
    if (!(y[i] > y[i - 1] && y[i] >= y[i + 1] && y[i] > 0)) continue;
    const double a = y[i - 1], b = y[i], c = y[i + 1], den = a - 2 * b + c;
    const double s = den != 0 ? 0.5 * (a - c) / den : 0.0;  // offset of the vertex, in steps
    tp.push_back(t[i] + s * (t[i + 1] - t[i]));
    yp.push_back(b - 0.25 * (a - c) * s);
  }
  REQUIRE(tp.size() >= 4);
  const std::size_t n = tp.size() - 1;
  const double delta = std::log(yp[0] / yp[n]) / static_cast<double>(n);  // per period
  return delta / std::sqrt(4 * std::numbers::pi * std::numbers::pi + delta * delta);
}

}  // namespace

TEST_CASE(
    "Rayleigh damping: alpha and beta give the two ratios at their frequencies, and a "
    "setting that would make a ratio negative is refused",
    "[unit]") {
  RayleighDamping r;
  r.given = true;
  r.f1_hz = 2, r.zeta1 = 0.02, r.f2_hz = 20, r.zeta2 = 0.03;
  const double w1 = 2 * std::numbers::pi * 2, w2 = 2 * std::numbers::pi * 20;
  CHECK(r.RatioAt(w1) == Approx(0.02).epsilon(1e-12));
  CHECK(r.RatioAt(w2) == Approx(0.03).epsilon(1e-12));
  CHECK(r.Alpha() > 0);
  CHECK(r.Beta() > 0);
  std::string error;
  CHECK(r.IsValid(&error));
  r.zeta2 = 0.3;  // > zeta1 f2 / f1 = 0.2: alpha < 0
  CHECK_FALSE(r.IsValid(&error));
  CHECK(error.find("deck.rayleigh_damping.zeta2") != std::string::npos);
  r.zeta2 = 0.001;  // < zeta1 f1 / f2 = 0.002: beta < 0
  CHECK_FALSE(r.IsValid(&error));
  r.zeta2 = 0.03, r.f2_hz = 1;
  CHECK_FALSE(r.IsValid(&error));
  CHECK(error.find("deck.rayleigh_damping.f2_hz") != std::string::npos);

  // JSON: both damping forms at once are refused; so is --damping beside Rayleigh damping.
  nlohmann::json j = testutil::PaperJson();
  j["deck"]["rayleigh_damping"] = {{"f1_hz", 4}, {"zeta1", 0.02}, {"f2_hz", 40}, {"zeta2", 0.02}};
  CHECK_THROWS_WITH(ReadDeckConfig(j["deck"]),
                    Catch::Contains("deck.rayleigh_damping") && Catch::Contains("not both"));
  j["deck"].erase("damping_ratio");
  const DeckConfig d = ReadDeckConfig(j["deck"]);
  CHECK(d.rayleigh.given);
  CHECK(d.DampingRatio(2 * std::numbers::pi * 4) == Approx(0.02).epsilon(1e-12));
  testutil::TempDir dir;
  testutil::WriteJson(dir.File("r.json"), j);
  const auto run = testutil::Run(std::string(BRIDGEMC_EXE) + " simulate " + dir.File("r.json") +
                                 " --damping 0.03");
  CHECK(run.exit_code == 2);
  CHECK(run.out.find("--damping") != std::string::npos);
}

TEST_CASE(
    "Rayleigh damping: each mode of a deck left to vibrate freely decays at alpha / (2 "
    "omega) + beta omega / 2",
    "[physics]") {
  // A 20 m beam (EI 4e9 N m^2, 2000 kg/m: 5.55, 22.2, 50.0 Hz) crossed by a force at 20 m/s,
  // then 3 s of free vibration. Rayleigh damping through (5.55 Hz, 1 %) and (50.0 Hz, 4 %):
  // mode 2 gets a ratio of its own between them (1.89 %).
  CaseConfig cfg = testcase::Beam(20.0, 4e9, 2000.0, 3);
  cfg.solver.static_correction = false;
  cfg.solver.dt = 2e-4;
  cfg.solver.tail = 3.0;
  cfg.vehicle.type = VehicleType::kMovingForce;
  cfg.vehicle.loads = {{0.0, 0.0, 1e5}};
  testcase::Runner probe(cfg);
  const Eigen::VectorXd w = probe.runner.modes()->omega();
  cfg.deck.rayleigh.given = true;
  cfg.deck.rayleigh.f1_hz = w(0) / (2 * std::numbers::pi), cfg.deck.rayleigh.zeta1 = 0.01;
  cfg.deck.rayleigh.f2_hz = w(2) / (2 * std::numbers::pi), cfg.deck.rayleigh.zeta2 = 0.04;
  testcase::Runner run(cfg);
  ModalRecorder rec;
  rec.modes = 3;
  RoadSample smooth;
  const RunSummary s = run.runner.Run(*run.crossing, 20 * 3.6, smooth, &run.ws, &rec);
  REQUIRE(s.ok);
  REQUIRE(rec.q.size() == rec.t.size());
  std::size_t left = 0;  // the first step after the force has left the span
  while (left < rec.front.size() && rec.front[left] <= 20.0) ++left;
  REQUIRE(left + 1000 < rec.t.size());
  for (int n = 0; n < 3; ++n) {
    std::vector<double> qn;
    for (const auto& q : rec.q) qn.push_back(q[static_cast<std::size_t>(n)]);
    const double measured = LogDecrementRatio(rec.t, qn, left);
    const double expected = cfg.deck.rayleigh.RatioAt(w(n));
    INFO("mode " << n + 1 << " (" << w(n) / (2 * std::numbers::pi) << " Hz): measured " << measured
                 << ", Rayleigh " << expected);
    // Newmark's average acceleration has no numerical damping; the peaks' parabolic fit at
    // 0.2 ms (>= 100 steps a period) errs little. Measured: within 1.3e-4 of the ratio for all
    // three modes. Tolerance 0.2 %.
    CHECK(measured == Approx(expected).epsilon(0.002));
  }
  // The modal ratio alone would give mode 2 a different decay: the check can tell them apart.
  CHECK(std::abs(cfg.deck.rayleigh.RatioAt(w(1)) - 0.01) > 0.005);
}

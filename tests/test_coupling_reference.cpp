// The whole coupled step against an independent integration of the same equations: a sprung
// mass with a dashpot crossing a two-mode simply supported beam over a three-term rough road,
// with modal damping, written out here from docs/model.md and integrated by classical Runge-Kutta
// at a ten times finer step. It checks every term of the contact law (both velocity terms
// included), the signs of the deck and vehicle forces, and the Newmark integration.
#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "engine_cases.hpp"
#include "road/road_profile.hpp"

using namespace bridgemc;
using namespace bridgemc::internal;

namespace {

struct Recorder : StepObserver {
  std::vector<double> t, w, P;
  void Begin(long steps, int, int) override {
    t.reserve(steps), w.reserve(steps), P.reserve(steps);
  }
  void Step(double time, double, const double* wp, const double* f) override {
    t.push_back(time), w.push_back(wp[0]), P.push_back(f[0]);
  }
};

// The run at a constant acceleration `accel` (m/s^2) from v = 30 m/s; the reference moves the
// contact by x = v t + a t^2 / 2 and takes the road's rate at the speed v + a t.
void CompareWithRungeKutta(double accel) {
  const double L = 20.0, EI = 4e9, m = 2000.0, M = 8000.0, k = 1.2e6, c = 2.5e4, xi = 0.02,
               g = 9.81;
  const double v0 = 30.0, ar = 4e-5, Lc = 40.0, xp = L / 3;
  const std::vector<double> phases = {0.3, 2.1, 4.4};
  CaseConfig cfg = testcase::Beam(L, EI, m, 2);
  cfg.deck.basis.beam_modes = 2;
  cfg.solver.static_correction = false;  // the reference is the two modes alone
  cfg.deck.basis.elements_per_span = 200;
  cfg.deck.damping_ratio = xi;
  cfg.points = {{"P", xp, 0.5}};
  cfg.vehicle.type = VehicleType::kSprungMass;
  cfg.vehicle.sprung = {M, k, c, 0.0};
  cfg.vehicle.acceleration = accel;
  cfg.road.A_r = ar;
  cfg.road.period = Lc;
  cfg.road.phases = phases;
  cfg.solver.dt = 2e-4;
  testcase::Runner run(cfg);
  Recorder rec;
  RoadSample road;
  road.A_r = ar;
  road.left = phases;
  const RunSummary s = run.runner.Run(*run.crossing, v0 * 3.6, road, &run.ws, &rec);
  REQUIRE(s.ok);
  // The run lasts until the vehicle has left: t with v0 t + a t^2 / 2 = L, to a step.
  const double t_end = accel == 0 ? L / v0 : (std::sqrt(v0 * v0 + 2 * accel * L) - v0) / accel;
  CHECK(std::abs(rec.t.back() - t_end) <= cfg.solver.dt);

  // Reference: y = (q1, q2, q1', q2', z, z'), phi_n = sqrt(2 / (m L)) sin(n pi x / L).
  const double pi = std::numbers::pi, W = M * g;
  auto rhs = [&](double t, const std::array<double, 6>& y) {
    const double x = v0 * t + 0.5 * accel * t * t, v = v0 + accel * t;
    double w = 0, wt = 0, wx = 0;
    std::array<double, 2> phi{0, 0};
    if (x > 0 && x < L) {
      for (int n = 0; n < 2; ++n) {
        const double kn = (n + 1) * pi / L, a = std::sqrt(2 / (m * L));
        phi[n] = a * std::sin(kn * x);
        w += phi[n] * y[n];
        wt += phi[n] * y[2 + n];
        wx += a * kn * std::cos(kn * x) * y[n];
      }
    }
    double r, dr;
    RoadProfile::DirectSum(ar, Lc, 0.0, phases.data(), 3, x, &r, &dr);
    const double P = W + k * (w + r - y[4]) + c * (wt + v * wx + v * dr - y[5]);
    std::array<double, 6> d{};
    for (int n = 0; n < 2; ++n) {
      const double om = std::pow((n + 1) * pi / L, 2) * std::sqrt(EI / m);
      d[n] = y[2 + n];
      d[2 + n] = -2 * xi * om * y[2 + n] - om * om * y[n] - phi[n] * P;
    }
    d[4] = y[5];
    d[5] = (P - W) / M;
    return std::make_pair(d, P);
  };
  std::array<double, 6> y{};
  double worst_w = 0, worst_P = 0, scale_w = 0, scale_P = 0;
  const int sub = 10;
  const double h = cfg.solver.dt / sub;
  double t = 0;
  for (std::size_t i = 0; i < rec.t.size(); ++i) {
    while (t < rec.t[i] - 1e-12) {
      auto k1 = rhs(t, y).first;
      std::array<double, 6> tmp;
      for (int j = 0; j < 6; ++j) tmp[j] = y[j] + 0.5 * h * k1[j];
      auto k2 = rhs(t + h / 2, tmp).first;
      for (int j = 0; j < 6; ++j) tmp[j] = y[j] + 0.5 * h * k2[j];
      auto k3 = rhs(t + h / 2, tmp).first;
      for (int j = 0; j < 6; ++j) tmp[j] = y[j] + h * k3[j];
      auto k4 = rhs(t + h, tmp).first;
      for (int j = 0; j < 6; ++j) y[j] += h / 6 * (k1[j] + 2 * k2[j] + 2 * k3[j] + k4[j]);
      t += h;
    }
    const double P = rhs(t, y).second;
    const double w =
        std::sqrt(2 / (m * L)) * (std::sin(pi * xp / L) * y[0] + std::sin(2 * pi * xp / L) * y[1]);
    worst_w = std::max(worst_w, std::abs(w - rec.w[i]));
    worst_P = std::max(worst_P, std::abs(P - rec.P[i]));
    scale_w = std::max(scale_w, std::abs(w));
    scale_P = std::max(scale_P, std::abs(P - W));
  }
  INFO("max |w - w_ref| = " << worst_w / scale_w << " of max |w|, max |P - P_ref| = "
                            << worst_P / scale_P << " of max |P - W|");
  // Newmark's step error at dt = 0.2 ms against these 2-8 Hz motions and a 2.25 Hz road: ~2e-5.
  CHECK(worst_w < 2e-4 * scale_w);
  CHECK(worst_P < 2e-4 * scale_P);
}

}  // namespace

TEST_CASE("coupled crossing equals an independent Runge-Kutta integration", "[physics]") {
  CompareWithRungeKutta(0.0);
}

TEST_CASE(
    "a braking and an accelerating vehicle equal the Runge-Kutta integration of the same "
    "motion",
    "[physics]") {
  // Braking at 4 m/s^2 (0.4 g) from 30 m/s leaves the 20 m span at 27.2 m/s; accelerating at
  // 2 m/s^2 at 31.3 m/s: the position, the road's rate (r' v) and the run's length all follow.
  for (const double a : {-4.0, 2.0}) {
    INFO("acceleration " << a << " m/s^2");
    CompareWithRungeKutta(a);
  }
}

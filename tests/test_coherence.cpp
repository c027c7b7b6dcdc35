// Coherent wheel tracks: the generated profiles hold the model's PSD in every sample and the given
// coherence over the ensemble, measured from the profiles themselves (a direct DFT of the grid the
// engine drives on, not from the phases); gamma^2 = 1 is the shared road, bit for bit.
#include <catch2/catch.hpp>

#include <complex>
#include <numbers>

#include "bridgemc/case_runner.hpp"
#include "bridgemc/road_sample.hpp"
#include "engine_cases.hpp"
#include "road/road_batch.hpp"
#include "test_util.hpp"

using namespace bridgemc;
using bridgemc::internal::RoadBatch;

namespace {

// X_i = (2 / G) sum_j r(x_j) exp(-2 pi i i j / G) over the G grid nodes of one period: the
// complex amplitude of term i of a profile sampled where the engine stores it.
std::vector<std::complex<double>> Amplitudes(const RoadBatch& b, int lane, int terms) {
  const int G = b.grid_points();
  std::vector<double> r(G);
  for (int j = 0; j < G; ++j) {
    double v, d;
    b.EvaluateLane(j * b.period() / G, lane, &v, &d);
    r[j] = v;
  }
  std::vector<std::complex<double>> X(terms);
  for (int i = 1; i <= terms; ++i) {
    std::complex<double> s = 0;
    const std::complex<double> step = std::polar(1.0, -2 * std::numbers::pi * i / G);
    std::complex<double> e = 1;
    for (int j = 0; j < G; ++j, e *= step) s += r[j] * e;
    X[i - 1] = 2.0 / G * s;
  }
  return X;
}

}  // namespace

TEST_CASE("the phase half-width solves sin(w) / w = gamma", "[unit]") {
  CHECK(PhaseHalfWidth(1.0) == 0.0);
  CHECK(PhaseHalfWidth(0.0) == std::numbers::pi);
  for (double g : {1e-6, 0.1, 0.3, 0.5, 0.7, 0.9, 0.999999}) {
    const double w = PhaseHalfWidth(g);
    CHECK(std::sin(w) / w == Approx(g).margin(1e-14));
  }
}

TEST_CASE("coherent tracks: the PSD in every sample and the coherence over the ensemble",
          "[physics]") {
  // 64 terms of a 32 m period: n = 1/32 .. 2 cycles/m; gamma^2 falls from 0.95 to 0 over it.
  RoadConfig rc;
  rc.tracks = RoadTracks::kCoherent;
  rc.coherence = {{0.05, 0.95}, {0.2, 0.7}, {0.6, 0.25}, {1.5, 0.0}};
  const int terms = 64;
  const double period = 32, A_r = 2e-5;
  const TrackCoherence tc = TrackCoherence::For(rc, terms, period);
  RoadBatch left(terms, period, 0, 1), right(terms, period, 0, 1);
  const int M = 1000;
  std::vector<std::complex<double>> cross(terms, 0.0);
  double worst_psd = 0;
  for (int k = 0; k < M; ++k) {
    const RoadSample s = DrawRoadSample(rc, terms, A_r, SampleRandom(9, 0, k), 1, &tc);
    left.Build(0, A_r, s.left.data());
    right.Build(0, A_r, s.right.data());
    const auto XL = Amplitudes(left, 0, terms), XR = Amplitudes(right, 0, terms);
    for (int i = 1; i <= terms; ++i) {
      // eq. 5's amplitude, written out: a_i = sqrt(4 A_r (n_i / n_0)^-2 dn), n_0 = 1 / (2 pi).
      const double dn = 1.0 / period, n = i * dn;
      const double a = std::sqrt(4 * A_r * std::pow(n * 2 * std::numbers::pi, -2.0) * dn);
      worst_psd = std::max({worst_psd, std::abs(std::abs(XL[i - 1]) / a - 1),
                            std::abs(std::abs(XR[i - 1]) / a - 1)});
      cross[i - 1] += XL[i - 1] * std::conj(XR[i - 1]) / (a * a);
    }
  }
  // Each track's amplitude is the model's in every sample: the PSD holds exactly (the DFT of the
  // grid recovers a_i to rounding).
  CHECK(worst_psd < 1e-9);
  // gamma_i = E[X_L conj X_R] / a_i^2 = sqrt(gamma^2(n_i)). Each sample's term is a unit phasor,
  // so the mean of M has sd <= sqrt(0.5 / M) = 0.022 per part; over bands of 8 terms 0.0079, and
  // the bound 0.035 is 4.4 sd (64 / 8 = 8 bands, two parts: a false alarm has p < 2e-4).
  for (int b = 0; b < terms / 8; ++b) {
    std::complex<double> est = 0;
    double model = 0;
    for (int i = 8 * b + 1; i <= 8 * b + 8; ++i) {
      est += cross[i - 1] / double(M) / 8.0;
      model += std::sqrt(rc.CoherenceAt(i / period)) / 8.0;
    }
    INFO("band " << b << ": n " << (8 * b + 1) / period << " .. " << (8 * b + 8) / period);
    CHECK(est.real() == Approx(model).margin(0.035));
    CHECK(est.imag() == Approx(0.0).margin(0.035));
  }
}

TEST_CASE("coherent tracks of gamma^2 = 1 are the shared road, bit for bit", "[physics]") {
  CaseConfig c = testcase::Paper();
  c.run.load_case = 1;  // off the centreline: roll and torsion see both tracks
  testcase::Runner shared(c);
  c.road.tracks = RoadTracks::kCoherent;
  c.road.coherence = {{0.1, 1.0}};
  testcase::Runner coherent(c);
  const RoadSample s = coherent.runner.DrawRoad(c.road.EffectiveAr(), SampleRandom(3, 0, 0));
  CHECK(s.right == s.left);
  const RunSummary a = shared.Run(100, 3), b = coherent.Run(100, 3);
  REQUIRE(a.ok);
  REQUIRE(b.ok);
  for (std::size_t p = 0; p < a.points.size(); ++p) {
    CHECK(a.points[p].w_dyn_max_abs == b.points[p].w_dyn_max_abs);
    CHECK(a.points[p].daf == b.points[p].daf);
  }
  // gamma^2 = 0.3 makes another road under the right wheels and other extremes.
  c.road.coherence = {{0.1, 0.3}};
  testcase::Runner partial(c);
  const RunSummary p = partial.Run(100, 3);
  REQUIRE(p.ok);
  CHECK(p.points[0].w_dyn_max_abs != a.points[0].w_dyn_max_abs);
}

TEST_CASE("bad coherence input is refused with its field", "[unit]") {
  auto refused = [](const nlohmann::json& road) {
    nlohmann::json j = testutil::PaperJson();
    for (auto it = road.begin(); it != road.end(); ++it) j["road"][it.key()] = it.value();
    try {
      const CaseConfig c = ReadCaseConfig(j);
      std::string error;
      return c.IsValid(&error) ? std::string("accepted") : error;
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
  };
  using nlohmann::json;
  CHECK_THAT(refused({{"tracks", "coherent"}}),
             Catch::Contains("road.coherence: coherent tracks need a coherence function"));
  CHECK_THAT(refused({{"coherence", json::parse("[[0.1, 0.5]]")}}),
             Catch::Contains("road.coherence: given with tracks \"shared\", where it would be "
                             "ignored"));
  CHECK_THAT(
      refused({{"tracks", "coherent"}, {"coherence", json::parse("[[0.2, 0.5], [0.1, 0.4]]")}}),
      Catch::Contains("road.coherence[1]: wavenumbers must increase"));
  CHECK_THAT(refused({{"tracks", "coherent"}, {"coherence", json::parse("[[0.1, 1.5]]")}}),
             Catch::Contains("road.coherence[0]: gamma^2 must be in [0, 1]"));
  CHECK_THAT(refused({{"tracks", "coherent"}, {"coherence", json::parse("[[0.1]]")}}),
             Catch::Contains("road.coherence[0]: must be a pair"));
  CHECK_THAT(refused({{"tracks", "twin"}}),
             Catch::Contains("road.tracks: must be \"shared\", \"independent\" or \"coherent\""));
  CHECK(refused({{"tracks", "coherent"}, {"coherence", json::parse("[[0.1, 0.5], [1, 0.1]]")}}) ==
        "accepted");
}

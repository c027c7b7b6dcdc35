// Measured road profiles: the roughness read from a profile against the class it was made with,
// a run on a profile against the run on the same road as a random series (converging as the
// stations close up), the tracks, the coverage rule, and the CSV's and the fields' refusals.
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <numbers>
#include <random>

#include "bridgemc/case_runner.hpp"
#include "bridgemc/measured_profile.hpp"
#include "engine_cases.hpp"
#include "study_config.hpp"
#include "study_store.hpp"
#include "test_util.hpp"

using namespace bridgemc;

namespace {

// A profile written out in the test: eq. 5's series for A_r over a period P (N = 2.83 P terms,
// phases from std::mt19937 or given), summed at stations x0, x0 + s, ... <= x1; a grade added.
struct Series {
  double A_r, period;
  std::vector<double> phases;
  double waviness = 2;  // S(n) ~ n^-w
  double At(double x) const {
    double r = 0;
    const double dn = 1 / period, n0 = 1 / (2 * std::numbers::pi);
    for (std::size_t i = 0; i < phases.size(); ++i) {
      const double n = (i + 1) * dn;
      r += std::sqrt(4 * A_r * std::pow(n / n0, -waviness) * dn) *
           std::cos(2 * std::numbers::pi * n * x + phases[i]);
    }
    return r;
  }
};

Series RandomSeries(double A_r, double period, unsigned seed, double waviness = 2) {
  std::mt19937_64 g(seed);
  std::uniform_real_distribution<double> u(0, 2 * std::numbers::pi);
  Series s{A_r, period, {}, waviness};
  const int N = static_cast<int>(std::ceil(2.83 * period));
  for (int i = 0; i < N; ++i) s.phases.push_back(u(g));
  return s;
}

MeasuredProfile Sampled(const Series& s, double x0, double x1, double step, double grade = 0,
                        double level = 1.5) {
  MeasuredProfile p;
  for (int j = 0; x0 + j * step <= x1 + 1e-9; ++j) {
    const double x = x0 + j * step;
    p.x.push_back(x);
    p.left.push_back(s.At(x) + grade * x + level);
  }
  return p;
}

}  // namespace

TEST_CASE("the roughness of a measured profile is the class it was made with", "[physics]") {
  // 400 m at 5 cm, classes A, C, E, three roads each (phases from mt19937, not the engine's).
  // G_d(0.1) within 15 %: measured spread over these nine roads -8 % .. +3 %, the fit's band
  // scatter on one 400 m road; a class spans a factor 2 either side, so the class is exact.
  for (char cls : {'A', 'C', 'E'}) {
    const IsoClass* c = IsoClassByName(std::string(1, cls));
    for (unsigned seed = 1; seed <= 3; ++seed) {
      const Series s = RandomSeries(ArFromGd(c->gd_0_1), 400, seed + 10 * cls);
      const MeasuredProfile p = Sampled(s, -200, 200, 0.05, 0.02);
      const ProfileRoughness r = EstimateRoughness(p.x, p.left, 2.83);
      INFO("class " << cls << " seed " << seed << ": G_d(0.1) " << r.gd_0_1 << " against "
                    << c->gd_0_1 << ", w " << r.waviness);
      CHECK(r.gd_0_1 / c->gd_0_1 == Approx(1).margin(0.15));
      CHECK(r.iso_class == std::string(1, cls));
      CHECK(r.waviness == Approx(2).margin(0.15));
      CHECK(r.bands >= 6);
    }
  }
  // A steeper spectrum (w = 3) is seen as one: the free fit's waviness follows it.
  const Series steep = RandomSeries(ArFromGd(256e-6), 400, 7, 3.0);
  const ProfileRoughness r = EstimateRoughness(Sampled(steep, -200, 200, 0.05).x,
                                               Sampled(steep, -200, 200, 0.05).left, 2.83);
  CHECK(r.waviness == Approx(3).margin(0.15));
}

TEST_CASE(
    "a run on a measured profile is the run on that road as a series, converging in the "
    "station spacing",
    "[physics]") {
  // The engine's own random road of the paper case (class C, period 250 m) written out at
  // stations 4 cm and 2 cm apart from x = -60 to 170 m and driven as a measured profile as it
  // is (detrend false: the series' own least-squares line over the window, a slope ~1e-4 and a
  // level of mm, would make another road, and the start's tyre jump another transient): the same
  // road up to the linear interpolation between stations, which attenuates a wave by
  // sinc^2(pi n s), 2 % of the shortest waves' amplitude at 4 cm and 0.5 % at 2 cm. Measured:
  // worst DAF difference over the 20 effects 2.4e-3 at 4 cm, 4.9e-4 at 2 cm (the s^2 law's 4x).
  CaseConfig c = testcase::Paper();
  c.road.period = 250;
  c.solver.approach_auto = false;
  c.solver.approach = 20;
  testcase::Runner series(c);
  const RoadSample road = series.runner.DrawRoad(c.road.EffectiveAr(), SampleRandom(4, 0, 0));
  Series s{c.road.EffectiveAr(), 250, road.left};
  const RunSummary ref = series.Run(100, road);
  REQUIRE(ref.ok);
  std::vector<double> worst;
  for (double step : {0.04, 0.02}) {
    CaseConfig m = c;
    m.road = RoadConfig();
    m.road.profile = Sampled(s, -60, 170, step, 0.0, 0.0);
    m.road.profile.detrend = false;
    testcase::Runner measured(m);
    const RunSummary run = measured.Run(100, measured.runner.DrawRoad(0, SampleRandom(1, 0, 0)));
    REQUIRE(run.ok);
    double w = 0;
    for (std::size_t e = 0; e < ref.effects.size(); ++e)
      w = std::max(w, std::abs(run.effects[e].daf - ref.effects[e].daf));
    worst.push_back(w);
    INFO("spacing " << step << ": worst DAF difference " << w);
    CHECK(w < 0.01);
  }
  // Halving the spacing cuts the difference (interpolation error ~ s^2: by 4 in theory).
  CHECK(worst[1] < 0.5 * worst[0]);
  CHECK(worst[1] < 1.5e-3);
}

TEST_CASE("a measured profile's right track is its own, and equal columns are one profile",
          "[physics]") {
  CaseConfig c = testcase::Paper();
  c.run.load_case = 1;
  c.solver.approach_auto = false;
  c.solver.approach = 20;
  const Series s = RandomSeries(ArFromGd(64e-6), 300, 3);
  c.road = RoadConfig();
  c.road.profile = Sampled(s, -50, 140, 0.05);
  testcase::Runner one(c);
  const RunSummary a = one.Run(100, one.runner.DrawRoad(0, SampleRandom(1, 0, 0)));
  c.road.profile.right = c.road.profile.left;
  c.road.tracks = RoadTracks::kIndependent;
  testcase::Runner same(c);
  const RunSummary b = same.Run(100, same.runner.DrawRoad(0, SampleRandom(1, 0, 0)));
  REQUIRE(a.ok);
  REQUIRE(b.ok);
  for (std::size_t e = 0; e < a.effects.size(); ++e) CHECK(a.effects[e].daf == b.effects[e].daf);
  const Series other = RandomSeries(ArFromGd(64e-6), 300, 4);
  for (std::size_t j = 0; j < c.road.profile.x.size(); ++j)
    c.road.profile.right[j] = other.At(c.road.profile.x[j]);
  testcase::Runner two(c);
  const RunSummary d = two.Run(100, two.runner.DrawRoad(0, SampleRandom(1, 0, 0)));
  REQUIRE(d.ok);
  CHECK(d.effects[0].daf != a.effects[0].daf);
}

TEST_CASE("bad measured profiles are refused with their field", "[unit]") {
  const testutil::TempDir tmp;
  const std::string dir = tmp.File("");
  auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir + "/" + name) << text;
    return dir + "/" + name;
  };
  auto refused = [&](const nlohmann::json& road) {
    nlohmann::json j = testutil::PaperJson();
    j["road"] = road;
    try {
      const CaseConfig c = ReadCaseConfig(ResolveCaseJson(j, dir));
      CaseRunner runner(c);
      (void)runner.CheckSpeed(c.run.speed_kmh, false, "run.speed_kmh");
      return std::string("accepted");
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
  };
  // A profile from -60 to 170 m at 10 cm covers the paper case's run (approach 0: the rear axle
  // starts 8.5 m behind x = 0) at 100 km/h.
  std::string good = "# a profile\nx, left\n";
  for (int j = 0; j <= 2300; ++j) good += std::to_string(-60 + 0.1 * j) + ",0.001\n";
  write("good.csv", good);
  CHECK(refused({{"profile", "good.csv"}}) == "accepted");
  CHECK_THAT(refused({{"profile", "good.csv"}, {"class", "C"}}),
             Catch::Contains("road.class: does not apply to a measured profile"));
  CHECK_THAT(refused({{"profile", "good.csv"}, {"tracks", "shared"}}),
             Catch::Contains("road.tracks: does not apply to a measured profile"));
  write("short.csv", "x,left\n-20,0\n-19.9,0.001\n50,0\n");
  CHECK_THAT(refused({{"profile", "short.csv"}}),
             Catch::Contains("road.profile.x[2]: a gap of 69.9 m"));
  std::string part = "x,left\n";
  for (int j = 0; j <= 800; ++j) part += std::to_string(-20 + 0.1 * j) + ",0\n";
  write("part.csv", part);
  CHECK_THAT(
      refused({{"profile", "part.csv"}}),
      Catch::Contains("road.profile: at 100 km/h (run.speed_kmh) the wheels drive from x ="));
  write("header.csv", "x,height\n0,0\n");
  CHECK_THAT(refused({{"profile", "header.csv"}}), Catch::Contains("unknown column \"height\""));
  write("nan.csv", "x,left\n0,0\n0.1,abc\n");
  CHECK_THAT(refused({{"profile", "nan.csv"}}),
             Catch::Contains("line 3): \"abc\" is not a finite"));
  write("fields.csv", "x,left,right\n0,0\n");
  CHECK_THAT(refused({{"profile", "fields.csv"}}), Catch::Contains("2 fields, the header has 3"));
  write("order.csv", "x,left\n0,0\n0.1,0\n0.05,0\n");
  CHECK_THAT(refused({{"profile", "order.csv"}}),
             Catch::Contains("road.profile.x[2]: stations must increase"));
  CHECK_THAT(refused({{"profile", "missing.csv"}}), Catch::Contains("cannot read"));
  {
    nlohmann::json j = testutil::PaperJson();
    j["road"] = {{"profile", "good.csv"}};
    j["traffic"] = {{{"lane", 1}}, {{"lane", 3}}};
    CHECK_THROWS_WITH(ReadCaseConfig(ResolveCaseJson(j, dir)),
                      Catch::Contains("road.profile: a measured profile is one lane's road"));
  }
  // In a study: a grid of roads beside it, and identical samples, are refused.
  nlohmann::json study = {{"name", "measured"},
                          {"base", testutil::PaperJson()},
                          {"grid", {{"speeds_kmh", {80, 100}}, {"load_cases", {3}}}},
                          {"samples_per_cell", 1}};
  study["base"]["road"] = {{"profile", dir + "/good.csv"}};
  auto study_error = [&](const nlohmann::json& s) {
    try {
      const study::StudyConfig c = study::ParseStudyConfig(study::ResolveStudyJson(s, dir));
      std::string e;
      return c.IsValid(&e) ? std::string("accepted") : e;
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
  };
  CHECK(study_error(study) == "accepted");
  nlohmann::json with_classes = study;
  with_classes["grid"]["road_classes"] = {"A"};
  CHECK_THAT(study_error(with_classes),
             Catch::Contains("grid.road_classes: the base road is a measured profile"));
  nlohmann::json many = study;
  many["samples_per_cell"] = 10;
  CHECK_THAT(study_error(many), Catch::Contains("samples_per_cell: a measured road is one road"));
}

TEST_CASE("simulate on a measured profile reports its class", "[cli]") {
  const testutil::TempDir tmp;
  const std::string dir = tmp.File("");
  const Series s = RandomSeries(ArFromGd(256e-6), 400, 21);
  const MeasuredProfile p = Sampled(s, -100, 200, 0.05, 0.015);
  {
    std::ofstream csv(dir + "/road.csv");
    csv << "x,left\n";
    csv.precision(17);
    for (std::size_t j = 0; j < p.x.size(); ++j) csv << p.x[j] << "," << p.left[j] << "\n";
  }
  nlohmann::json j = testutil::PaperJson();
  j["road"] = {{"profile", "road.csv"}};
  std::ofstream(dir + "/case.json") << j.dump();
  const auto r =
      testutil::Run(std::string(BRIDGEMC_EXE) + " simulate " + dir + "/case.json --json");
  REQUIRE(r.exit_code == 0);
  const auto out = nlohmann::json::parse(r.out.substr(r.out.find('{')));
  const auto& t = out["settings"]["road_profile"]["tracks"][0];
  CHECK(t["iso_class"] == "C");
  // The grade added, and the series' own least-squares slope over 300 m (~1e-4).
  CHECK(t["grade_removed"].get<double>() == Approx(0.015).margin(1e-3));
  CHECK(out["settings"]["road_profile"]["stations"] == p.x.size());
  CHECK(out["A_r"].get<double>() == Approx(t["A_r"].get<double>()));
}

TEST_CASE("a study on a measured road holds its road: resumed and replayed without the CSV",
          "[study][cli]") {
  // The record is read into the stored configuration: with the CSV gone, a stored sample replays
  // to the file's bits and verify recomputes the statistics.
  const testutil::TempDir tmp;
  const std::string dir = tmp.File("");
  std::filesystem::copy_file(testutil::Source("examples/measured_road/profile.csv"),
                             dir + "/profile.csv");
  nlohmann::json study;
  {
    std::ifstream in(testutil::Source("examples/measured_road/study.json"));
    study = nlohmann::json::parse(in);
  }
  study["base"] = testutil::Source("examples/paper.json");
  study["grid"]["speeds_kmh"] = {60, 120};
  std::ofstream(dir + "/study.json") << study.dump();
  const std::string db = dir + "/m.sqlite", exe = BRIDGEMC_EXE;
  REQUIRE(testutil::Run(exe + " study run " + dir + "/study.json --db " + db).exit_code == 0);
  std::filesystem::remove(dir + "/profile.csv");
  for (int cell = 0; cell < 4; ++cell) {
    const auto r = testutil::Run(exe + " study replay --db " + db + " --cell " +
                                 std::to_string(cell) + " --sample 0");
    CHECK(r.exit_code == 0);
    CHECK_THAT(r.out, Catch::Contains("bit for bit"));
  }
  CHECK(testutil::Run(exe + " study verify --db " + db).exit_code == 0);
  auto store = bridgemc::storage::StudyStore::Open(db, true);
  CHECK(store->reader().Cells()[0].road_class == "measured");
}

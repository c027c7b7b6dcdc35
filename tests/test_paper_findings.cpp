// The paper's qualitative findings, held on reduced studies run through the study service:
// load case 1 gives lower DAFs under the truck than on the far girders; the DAF against speed
// has a local peak between 110 and 160 km/h; a rougher road raises the mean DAF.
#include <catch2/catch.hpp>

#include "study_helpers.hpp"

using namespace bridgemc;
using studytest::json;

namespace {

json Reduced(const json& grid, int samples) {
  json s = studytest::Study(samples);
  s["grid"] = grid;
  return s;
}

double Mean(storage::StudyStore& store, const std::string& road, double speed,
            const std::string& path, const std::string& point) {
  auto q = store.Query(
      "SELECT mean FROM daf_stats WHERE road_class = ? AND speed_kmh = ? AND load_path = ? AND "
      "point = ?");
  q.Bind(1, road).Bind(2, speed).Bind(3, path).Bind(4, point);
  REQUIRE(q.Step());
  return q.Double(0);
}

}  // namespace

TEST_CASE(
    "paper finding: under load case 1 the DAF is lower under the truck than on the far girders",
    "[physics][study]") {
  testutil::TempDir dir;
  const json s = Reduced(
      {{"A_r", {0}}, {"road_classes", {"A"}}, {"speeds_kmh", {100}}, {"load_cases", {1}}}, 24);
  REQUIRE(studytest::RunInProcess(dir.File("f.sqlite"), s, 2).outcome == study::Outcome::kComplete);
  auto store = storage::StudyStore::Open(dir.File("f.sqlite"), true);
  for (const std::string road : {"smooth", "A"}) {
    for (int span = 1; span <= 3; ++span) {
      std::string S = "S";  // appended: GCC 12 warns falsely (-Wrestrict) on "S" + std::string&&
      S += std::to_string(span);
      INFO(road << ", span " << span);
      CHECK(Mean(*store, road, 100, "case 1", S + "G1") <
            Mean(*store, road, 100, "case 1", S + "G5"));
      CHECK(Mean(*store, road, 100, "case 1", S + "G2") <
            Mean(*store, road, 100, "case 1", S + "G4"));
    }
  }
}

TEST_CASE("paper finding: the DAF against speed has a local peak between 110 and 160 km/h",
          "[physics][study]") {
  // A smooth road (one sample per cell: it is deterministic) on a 1 km/h grid from 100 to 170 km/h;
  // a peak is the largest value within +-10 km/h. (bridgemc: 133-135 km/h; paper: 133.2 km/h.)
  testutil::TempDir dir;
  std::vector<double> speeds;
  for (int v = 100; v <= 170; ++v) speeds.push_back(v);
  const json s = Reduced({{"A_r", {0}}, {"speeds_kmh", speeds}, {"load_cases", {1, 3}}}, 50);
  REQUIRE(studytest::RunInProcess(dir.File("p.sqlite"), s, 2).outcome == study::Outcome::kComplete);
  auto store = storage::StudyStore::Open(dir.File("p.sqlite"), true);
  CHECK(store->reader().SamplesDone() ==
        2 * 71);  // the smooth road ran once per cell, not 50 times
  for (const std::string path : {"case 1", "case 3"}) {
    std::vector<double> daf;
    for (double v : speeds) daf.push_back(Mean(*store, "smooth", v, path, "S2G3"));
    int peaks = 0;
    double where = 0;
    for (std::size_t i = 10; i + 10 < speeds.size(); ++i) {
      if (!(speeds[i] > 110 && speeds[i] < 160)) continue;
      const double top = *std::max_element(daf.begin() + (i - 10), daf.begin() + (i + 11));
      if (daf[i] == top) ++peaks, where = speeds[i];
    }
    INFO(path << ": peak at " << where << " km/h");
    CHECK(peaks >= 1);
    CHECK(where == Approx(133.2).margin(5.0));
  }
}

TEST_CASE("paper finding: a rougher road raises the mean DAF", "[physics][study]") {
  testutil::TempDir dir;
  const json s = Reduced({{"A_r", {0, 150e-6}},
                          {"road_classes", {"A", "B", "C"}},
                          {"speeds_kmh", {100}},
                          {"load_cases", {3}}},
                         30);
  REQUIRE(studytest::RunInProcess(dir.File("r.sqlite"), s, 2).outcome == study::Outcome::kComplete);
  auto store = storage::StudyStore::Open(dir.File("r.sqlite"), true);
  for (const std::string point : {"S1G3", "S2G3", "S3G3", "S2G1"}) {
    const double smooth = Mean(*store, "smooth", 100, "case 3", point),
                 a = Mean(*store, "A", 100, "case 3", point),
                 b = Mean(*store, "B", 100, "case 3", point),
                 c = Mean(*store, "C", 100, "case 3", point),
                 bad = Mean(*store, "A_r=0.00015", 100, "case 3", point);
    INFO(point << ": smooth " << smooth << " A " << a << " B " << b << " C " << c << " A_r=150e-6 "
               << bad);
    CHECK(smooth < a);
    CHECK(a < b);
    CHECK(b < c);
    CHECK(c < bad);  // the paper's bad road (class D) is rougher than class C
  }
}

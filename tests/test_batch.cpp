// Samples in lockstep (issue 9): a run's numbers are the same bits whatever batch it ran in: its
// batch's size, its batch mates, its place in the batch, linear or unilateral contact, direct or
// iterative coupling.
#include <catch2/catch.hpp>
#include <cstring>
#include <random>

#include "coupling/lane_ops.hpp"
#include "coupling/small_solve.hpp"
#include "deck/fixed_blocking.hpp"
#include "engine_cases.hpp"
#include "fault_vfs.hpp"
#include "road/road_batch.hpp"
#include "study_helpers.hpp"
#include "study_verify.hpp"

using namespace bridgemc;
using namespace bridgemc::internal;
using nlohmann::json;
using testcase::Same;

TEST_CASE("a run's numbers are the same bits whatever batch it runs in", "[unit][physics]") {
  struct Variant {
    ContactModel contact;
    Coupling coupling;
    const char* road;
  } variants[] = {{ContactModel::kLinear, Coupling::kDirect, "B"},
                  {ContactModel::kUnilateral, Coupling::kDirect, "B"},
                  {ContactModel::kUnilateral, Coupling::kIterative, "B"},
                  {ContactModel::kLinear, Coupling::kIterative, "B"}};
  // Class B at 80 km/h: the wheels leave the road in about a third of the runs (README).
  const double speed = 80.0;
  for (const Variant& v : variants) {
    CaseConfig c = testcase::Paper();
    c.contact.model = v.contact;
    c.solver.coupling = v.coupling;
    c.road.iso_class = v.road;
    testcase::Runner run(c);
    const int n = 16;
    std::vector<RoadSample> roads;
    for (int i = 0; i < n; ++i)
      roads.push_back(DrawRoadSample(c.road, run.runner.terms(), c.road.EffectiveAr(),
                                     SampleRandom(5, 2, static_cast<std::uint32_t>(i))));
    std::vector<RunSummary> alone(n);
    for (int i = 0; i < n; ++i) alone[i] = run.Run(speed, roads[i]);
    // Lanes whose wheels leave the road and lanes whose wheels stay on it share batches.
    int lifted = 0;
    for (const auto& s : alone) lifted += s.lift_off_steps > 0;
    INFO("variant " << ContactModelName(v.contact) << " / " << CouplingName(v.coupling));
    CHECK(lifted > 0);
    CHECK(lifted < n);
    // Batches of 3 (width 4), 8 and 16, and a shuffled batch of 7 (width 8).
    const std::vector<std::vector<int>> batches = {
        {0, 1, 2},
        {3, 4, 5, 6, 7, 8, 9, 10},
        {11, 12, 13, 14, 15},
        {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15},
        {9, 2, 15, 4, 0, 7, 11}};
    RunWorkspace ws;
    for (const auto& batch : batches) {
      std::vector<RoadSample> in;
      for (int i : batch) in.push_back(roads[i]);
      std::vector<RunSummary> out(batch.size());
      run.runner.RunBatch(*run.crossing, speed, in, &ws, out);
      for (std::size_t l = 0; l < batch.size(); ++l) {
        std::string what;
        INFO("sample " << batch[l] << " in a batch of " << batch.size() << " at lane " << l);
        CHECK(testcase::Identical(alone[batch[l]], out[l], &what));
        INFO(what);
      }
    }
  }
}

TEST_CASE("a failed lane fails alone, its batch mates run on", "[unit]") {
  CaseConfig c = testcase::Paper();
  c.road.iso_class.assign(1, 'C');  // (not = "C": GCC 12 warns falsely, -Wrestrict)
  testcase::Runner run(c);
  std::vector<RoadSample> roads;
  for (int i = 0; i < 4; ++i)
    roads.push_back(DrawRoadSample(c.road, run.runner.terms(), c.road.EffectiveAr(),
                                   SampleRandom(5, 3, static_cast<std::uint32_t>(i))));
  const RunSummary good = run.Run(100.0, roads[2]);
  // A road no configuration may ask for (validation bounds A_r), handed to the engine: it
  // diverges, and only its lane says so.
  roads[1].A_r = 1e250;
  std::vector<RunSummary> out(4);
  run.runner.RunBatch(*run.crossing, 100.0, roads, &run.ws, out);
  CHECK_FALSE(out[1].ok);
  CHECK_THAT(out[1].error, Catch::Contains("non-finite") || Catch::Contains("diverged"));
  CHECK(out[0].ok);
  CHECK(out[2].ok);
  CHECK(out[3].ok);
  std::string what;
  CHECK(testcase::Identical(good, out[2], &what));
}

TEST_CASE("a study's samples are the same bits at batch 1, 3, 8 and 16, on 1 or 2 threads, resumed",
          "[study]") {
  testutil::TempDir dir;
  // 13 samples a cell: batches of 3 and 8 end short; four cells interleave.
  json s = studytest::Study(13, {"B", "C"}, {80.0, 100.0});
  REQUIRE(studytest::RunInProcess(dir.File("b1.sqlite"), s, 1, nullptr, true, {}, {}, 1).outcome ==
          study::Outcome::kComplete);
  const auto reference = studytest::SamplePoints(dir.File("b1.sqlite"));
  REQUIRE(reference.size() == 4 * 13 * 15);
  const struct { int batch, threads; } runs[] = {{3, 2}, {8, 1}, {8, 2}, {16, 2}};
  for (const auto& r : runs) {
    INFO("batch " << r.batch << ", " << r.threads << " threads");
    const std::string db =
        dir.File("b" + std::to_string(r.batch) + "t" + std::to_string(r.threads));
    REQUIRE(studytest::RunInProcess(db, s, r.threads, nullptr, true, {}, {}, r.batch).outcome ==
            study::Outcome::kComplete);
    CHECK(studytest::Identical(studytest::SamplePoints(db), reference));
  }
  // Interrupted (a write fails part-way), then resumed at another batch and thread count.
  const std::string db = dir.File("resumed.sqlite");
  const auto config = study::ParseStudyConfig(s);
  storage::StudyStore::Create(db, study::DescribeNewStudy(config, s.dump()));
  const auto broken = studytest::RunInProcess(
      db, s, 2, faultvfs::Name(), false, [] { faultvfs::FailAfter(12, SQLITE_FULL); }, {}, 8);
  faultvfs::Disarm();
  REQUIRE(broken.outcome == study::Outcome::kFileError);
  CHECK(studytest::SamplePoints(db).size() < reference.size());
  REQUIRE(studytest::RunInProcess(db, s, 1, nullptr, false, {}, {}, 3).outcome ==
          study::Outcome::kComplete);
  CHECK(studytest::Identical(studytest::SamplePoints(db), reference));
}

TEST_CASE("simulate --phases of a study sample's phases prints that sample's numbers", "[cli]") {
  testutil::TempDir dir;
  json s = studytest::Study(5, {"C"}, {100.0});
  const std::string db = dir.File("s.sqlite");
  REQUIRE(studytest::RunInProcess(db, s, 2, nullptr, true, {}, {}, 8).outcome ==
          study::Outcome::kComplete);
  const auto stored = studytest::SamplePoints(db);
  const auto config = study::ParseStudyConfig(s);
  const int terms = config.base.road.EffectiveTerms(config.base.deck.length());
  const int sample = 3;
  const std::vector<double> phases =
      SampleRandom(config.master_seed, 0, sample).Phases(SampleRandom::kPhaseLeft, terms);
  testutil::WriteJson(dir.File("phases.json"), phases);
  testutil::WriteJson(dir.File("case.json"), s["base"]);
  const auto r = testutil::Run(testutil::Exe() + " simulate " + dir.File("case.json") +
                               " --road-class C --speed 100 --load-case 3 --json --phases " +
                               dir.File("phases.json"));
  REQUIRE(r.exit_code == 0);
  const json j = json::parse(r.std_out);
  int matched = 0;
  for (const auto& row : stored) {
    if (row[0] != 0 || row[1] != sample) continue;
    const json& p = j["points"][static_cast<std::size_t>(row[2])];
    CHECK(Same(p["daf"].get<double>(), row[3]));
    CHECK(Same(p["w_dyn_max_abs"].get<double>(), row[4]));
    CHECK(Same(p["w_sta_max_abs"].get<double>(), row[5]));
    ++matched;
  }
  CHECK(matched == 15);
}

// The stages' kernels on their own: each lane's arithmetic is that of a lane alone.
TEST_CASE("lane kernels: products, LU solves and road reads are per lane, whatever the width",
          "[unit]") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  // A product of an m x n matrix with 16 lanes, against a plain loop per lane in the same order.
  const int n = 25, m = 15, W = 16;
  std::vector<double> AT(n * m), x(n * W), y(m * W), ref(m * W);
  for (auto& v : AT) v = u(rng);
  for (auto& v : x) v = u(rng);
  for (int i = 0; i < m; ++i) {
    for (int l = 0; l < W; ++l) {
      double s = 0;
      for (int k = 0; k < n; ++k) s = std::fma(AT[k * m + i], x[k * W + l], s);
      ref[i * W + l] = s;
    }
  }
  ProductLanes<W>(AT.data(), m, x.data(), n, m, y.data());
  CHECK(std::memcmp(y.data(), ref.data(), y.size() * sizeof(double)) == 0);
  // One lane alone (width 1) gives the same bits.
  for (int l = 0; l < W; l += 5) {
    std::vector<double> xl(n), yl(m);
    for (int k = 0; k < n; ++k) xl[k] = x[k * W + l];
    ProductLanes<1>(AT.data(), m, xl.data(), n, m, yl.data());
    for (int i = 0; i < m; ++i) CHECK(Same(yl[i], y[i * W + l]));
  }
  // LU factors shared by 8 right-hand sides: each solves its system (to rounding, against
  // Gaussian elimination) and is the same bits as solved alone.
  const int nc = 6;
  std::vector<double> A(nc * nc), lu, b(nc * 8);
  for (int i = 0; i < nc; ++i)
    for (int j = 0; j < nc; ++j) A[i * nc + j] = u(rng) + (i == j ? 3.0 : 0.0);
  for (auto& v : b) v = u(rng);
  lu = A;
  std::vector<int> piv(nc);
  REQUIRE(FactorLU(nc, lu.data(), piv.data()));
  std::vector<double> x8 = b;
  SolveLU<8>(nc, lu.data(), piv.data(), x8.data(), 8);
  for (int l = 0; l < 8; ++l) {
    std::vector<double> a = A, bl(nc), alone(nc);
    for (int i = 0; i < nc; ++i) bl[i] = b[i * 8 + l];
    alone = bl;
    SolveLU<1>(nc, lu.data(), piv.data(), alone.data(), 1);
    REQUIRE(SolveSmall(nc, a.data(), bl.data()));
    for (int i = 0; i < nc; ++i) {
      CHECK(Same(alone[i], x8[i * 8 + l]));
      CHECK(x8[i * 8 + l] == Approx(bl[i]).epsilon(1e-12));
    }
  }
  // Road lanes: a lane of a batch of 8 reads what a batch of one with its phases reads.
  RoadBatch batch(120, 156.0, 0.0, 8), one(120, 156.0, 0.0, 1);
  std::vector<std::vector<double>> phases(8, std::vector<double>(120));
  for (int l = 0; l < 8; ++l) {
    for (auto& p : phases[l]) p = 3.14159 * (1 + u(rng));
    batch.Build(l, 5e-5 * (1 + l), phases[l].data());
  }
  for (int l = 0; l < 8; ++l) {
    one.Build(0, 5e-5 * (1 + l), phases[l].data());
    for (double xq : {-12.3, 0.0, 7.77, 155.9}) {
      double r8[8], d8[8], r1, d1;
      batch.Evaluate<8>(xq, r8, d8);
      one.Evaluate<1>(xq, &r1, &d1);
      CHECK(Same(r8[l], r1));
      CHECK(Same(d8[l], d1));
    }
  }
}

TEST_CASE("a sample's bits do not depend on the CPU's cache sizes", "[unit]") {
  // Eigen blocks its products by the cache sizes it reads from the CPU (fixed_blocking.hpp).
  // tests/data/study_v4.db was computed on a CPU with a 48 KiB L1; here Eigen is told first of a
  // 32 KiB L1 (this test runs as its own process, so nothing has pinned the sizes yet) and of
  // other sizes after, and a stored sample replays to its stored bits each time. Without the pin
  // the 32 KiB case differs by up to 3.5e-9 (measured).
  testutil::TempDir dir;  // a copy: a reader in WAL mode makes a -shm beside the file
  std::filesystem::copy_file(testutil::Source("tests/data/study_v4.db"), dir.File("v4.db"));
  auto store = storage::StudyStore::Open(dir.File("v4.db"), true);
  const study::StudyConfig config = study::StoredStudyConfig(*store);
  const std::optional<storage::SampleRecord> stored = store->reader().LoadSample(0, 0);
  REQUIRE(stored);
  for (long l1 : {32 * 1024L, 64 * 1024L, 16 * 1024L}) {
    Eigen::setCpuCacheSizes(l1, 8 * l1, 512 * l1);
    const study::StudyPlan plan(config);  // the modes and static basis made again
    const study::ReplayedSample r = study::ReplaySample(config, plan, plan.cells()[0], 0);
    REQUIRE(r.record.ok);
    REQUIRE(r.record.daf.size() == stored->daf.size());
    for (std::size_t e = 0; e < stored->daf.size(); ++e) {
      INFO("L1 " << l1 << ", effect " << e);
      CHECK(Same(r.record.daf[e], stored->daf[e]));
      CHECK(Same(r.record.dyn_max[e], stored->dyn_max[e]));
      CHECK(Same(r.record.sta_min[e], stored->sta_min[e]));
    }
    CHECK(Eigen::l1CacheSize() == kEigenL1Bytes);
  }
}

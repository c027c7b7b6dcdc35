// The study file: statistics against an independent computation, failed samples, the stopping
// rule, refusing foreign files, and storage failures injected after N writes.
#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <cstring>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "fault_vfs.hpp"
#include "schema.hpp"
#include "sqlite_db.hpp"
#include "study_helpers.hpp"

using namespace bridgemc;
using studytest::json;

namespace {

// Checks the file's invariants: every ok sample has all its effects (and, through the view of
// schema 1, its 15 deflection points), no failed one has any, the commit log agrees with the
// samples, and no (cell, sample) is there twice.
void CheckInvariants(const std::string& db, long effects = 58) {
  auto store = storage::StudyStore::Open(db, true);
  auto& sql = *store;
  CHECK(sql.QueryInt("SELECT COUNT(*) FROM samples s WHERE s.status = 'ok' AND (SELECT COUNT(*) "
                     "FROM sample_effects "
                     "p WHERE p.sample_id = s.id) != " +
                     std::to_string(effects))
            .value() == 0);
  CHECK(sql.QueryInt("SELECT COUNT(*) FROM samples s WHERE s.status = 'ok' AND (SELECT COUNT(*) "
                     "FROM sample_points p WHERE p.sample_id = s.id) != 15")
            .value() == 0);
  CHECK(sql.QueryInt("SELECT COUNT(*) FROM sample_effects p JOIN samples s ON s.id = p.sample_id "
                     "WHERE s.status = 'failed'")
            .value() == 0);
  CHECK(
      sql.QueryInt("SELECT COUNT(*) FROM (SELECT cell_id, sample_index FROM samples GROUP BY 1, 2 "
                   "HAVING COUNT(*) > 1)")
          .value() == 0);
  const long done = store->reader().SamplesDone();
  const auto logged = sql.QueryInt("SELECT samples_done FROM commits ORDER BY rowid DESC LIMIT 1");
  CHECK(done == logged.value_or(0));
}

}  // namespace

TEST_CASE("daf_stats agrees with an independent computation from sample_effects", "[study]") {
  testutil::TempDir dir;
  const std::string db = dir.File("s.sqlite");
  const auto r = studytest::RunInProcess(db, studytest::Study(41, {"B", "C"}, {80.0, 120.0}), 2);
  REQUIRE(r.outcome == study::Outcome::kComplete);
  auto store = storage::StudyStore::Open(db, true);
  auto& sql = *store;
  // Independently: gather per (cell, point) with SQL, then nth_element quantiles, Welford std.
  auto q = sql.Query(
      "SELECT c.cell_index, e.label, se.daf FROM sample_effects se JOIN samples s ON s.id = "
      "se.sample_id "
      "JOIN cells c ON c.id = s.cell_id JOIN effects e ON e.id = se.effect_id ORDER BY "
      "s.sample_index DESC");
  std::map<std::pair<int, std::string>, std::vector<double>> values;
  while (q.Step()) values[{static_cast<int>(q.Int(0)), q.Text(1)}].push_back(q.Double(2));
  auto stats = sql.Query(
      "SELECT c.cell_index, d.effect, d.n, d.mean, d.std, d.ci95_low, d.p50, d.p90, d.p95, d.p99, "
      "d.max FROM daf_stats d "
      "JOIN cells c ON c.road_class = d.road_class AND c.speed_kmh = d.speed_kmh");
  int rows = 0;
  auto quantile = [](std::vector<double> v, double p) {  // type 7 by selection
    const double h = (v.size() - 1) * p;
    const std::size_t j = static_cast<std::size_t>(h);
    std::nth_element(v.begin(), v.begin() + j, v.end());
    const double lo = v[j];
    if (j + 1 >= v.size()) return lo;
    const double hi = *std::min_element(v.begin() + j + 1, v.end());
    return lo + (h - j) * (hi - lo);
  };
  while (stats.Step()) {
    const auto& v = values.at({static_cast<int>(stats.Int(0)), stats.Text(1)});
    double mean = 0, m2 = 0;
    long k = 0;
    for (double x : v) {  // Welford
      ++k;
      const double d = x - mean;
      mean += d / k;
      m2 += d * (x - mean);
    }
    const double sd = std::sqrt(m2 / (k - 1));
    CHECK(stats.Int(2) == static_cast<long>(v.size()));
    CHECK(stats.Double(3) == Approx(mean).epsilon(1e-12));
    CHECK(stats.Double(4) == Approx(sd).epsilon(1e-9));
    CHECK(stats.Double(5) ==
          Approx(mean - 2.02108 * sd / std::sqrt(41.0)).epsilon(1e-6));  // t(0.975, 40)
    CHECK(stats.Double(6) == Approx(quantile(v, 0.50)).epsilon(1e-14));
    CHECK(stats.Double(7) == Approx(quantile(v, 0.90)).epsilon(1e-14));
    CHECK(stats.Double(8) == Approx(quantile(v, 0.95)).epsilon(1e-14));
    CHECK(stats.Double(9) == Approx(quantile(v, 0.99)).epsilon(1e-14));
    CHECK(stats.Double(10) == *std::max_element(v.begin(), v.end()));
    ++rows;
  }
  CHECK(rows == 4 * 58);
  // The envelope takes the larger of the two speeds for every effect, and names it.
  CHECK(sql.QueryInt("SELECT COUNT(*) FROM daf_envelope").value() == 2 * 58);
  CHECK(sql.QueryInt("SELECT COUNT(*) FROM daf_envelope e WHERE e.max_p95 < (SELECT MAX(p95) FROM "
                     "daf_stats d WHERE "
                     "d.road_class = e.road_class AND d.effect = e.effect)")
            .value() == 0);
  // Schema 1's names still answer, for the deflections: the points' view and its statistics.
  CHECK(sql.QueryInt("SELECT COUNT(*) FROM daf_stats WHERE point IS NOT NULL").value() == 4 * 15);
  CHECK(sql.QueryInt("SELECT COUNT(*) FROM daf_stats WHERE point IS NOT NULL AND (point <> effect "
                     "OR kind <> 'deflection')")
            .value() == 0);
  CHECK(sql.QueryInt("SELECT COUNT(*) FROM cell_point_stats").value() == 4 * 15);
  CHECK(sql.QueryInt("SELECT MIN(point_index) FROM points").value() == 0);
  CHECK(sql.QueryInt("SELECT MAX(point_index) FROM points").value() == 14);
  CheckInvariants(db);
}

TEST_CASE("one thread and two give bit-identical statistics", "[study]") {
  testutil::TempDir dir;
  const json s = studytest::Study(24, {"A", "C"}, {90.0});
  CHECK(studytest::SameOnOneAndTwoThreads(dir, s));
}

TEST_CASE("a run that fails is stored as failed with its reason, and the study goes on",
          "[study]") {
  testutil::TempDir dir;
  json s = studytest::Study(6);
  s["grid"].erase("road_classes");
  // Validation refuses every input that could make a run diverge (limits.hpp); the engine's own
  // guard is tested on its own ("a run that blows up ..."). Here the second cell's runs are made
  // to fail by fault injection, with the reason the guard would give.
  s["grid"]["A_r"] = {5e-5, 2e-4};
  const auto fail_second = [](const study::Cell& cell, int, RunSummary* run) {
    if (cell.A_r_nominal != 2e-4) return;
    run->ok = false;
    run->error = "diverged at t = 0.5 s (injected)";
  };
  const auto r =
      studytest::RunInProcess(dir.File("f.sqlite"), s, 2, nullptr, true, {}, fail_second);
  REQUIRE(r.outcome == study::Outcome::kComplete);
  auto store = storage::StudyStore::Open(dir.File("f.sqlite"), true);
  auto& sql = *store;
  CHECK(
      sql.QueryInt(
             "SELECT COUNT(*) FROM samples WHERE status = 'failed' AND (error LIKE '%diverged%' OR "
             "error LIKE '%non-finite%')")
          .value() == 6);
  CHECK(sql.QueryInt("SELECT COUNT(*) FROM samples WHERE status = 'ok'").value() == 6);
  CHECK(sql.QueryInt("SELECT MIN(n) FROM daf_stats WHERE road_class = 'A_r=0.0002'").value() == 0);
  CHECK(
      sql.QueryInt(
             "SELECT COUNT(*) FROM daf_stats WHERE road_class = 'A_r=0.0002' AND mean IS NOT NULL")
          .value() == 0);
  CheckInvariants(dir.File("f.sqlite"));
}

TEST_CASE("the stopping rule stops cells at the same sample whatever the threads", "[study]") {
  testutil::TempDir dir;
  json s = studytest::Study(96, {"A", "B"}, {100.0});
  s["stopping"] = {{"ci95_half_width", 0.02}, {"min_samples", 16}, {"check_every", 8}};
  CHECK(studytest::SameOnOneAndTwoThreads(dir, s));
  auto store = storage::StudyStore::Open(dir.File("two.sqlite"), true);
  int stopped = 0;
  for (const auto& c : store->reader().Cells()) {
    if (c.n_used < 0) continue;
    ++stopped;
    CHECK((c.n_used - 16) % 8 == 0);
    auto& sql = *store;
    CHECK(sql.QueryInt("SELECT COUNT(*) FROM samples WHERE cell_id = " + std::to_string(c.id))
              .value() == c.n_used);
    CHECK(sql.QueryInt("SELECT MAX(sample_index) FROM samples WHERE cell_id = " +
                       std::to_string(c.id))
              .value() == c.n_used - 1);
    // At the stop, every point's 95 % half-width is within the target.
    CHECK(sql.QueryInt("SELECT COUNT(*) FROM daf_stats WHERE road_class = '" + c.road_class +
                       "' AND ci95_high - mean > 0.02")
              .value() == 0);
  }
  CHECK(stopped >= 1);  // class A converges within the budget
  // The commit log's count, kept from the rows inserted and deleted (the stopped cells' samples
  // beyond n_used), is the file's at the last commit.
  CHECK(store->QueryInt("SELECT samples_done FROM commits ORDER BY rowid DESC LIMIT 1") ==
        store->QueryInt("SELECT COUNT(*) FROM samples"));
}

TEST_CASE("with roads seeded by sample, a part of a grid is that part of the whole study",
          "[study]") {
  // What running parts of a grid on different machines rests on ("Studies on a cluster"): the
  // class-B, 100 km/h cell of a 2 x 2 grid holds the numbers of a study of that cell alone.
  testutil::TempDir dir;
  json part = studytest::Study(6, {"B"}, {100.0}),
       whole = studytest::Study(6, {"A", "B"}, {80.0, 100.0});
  part["road_seeding"] = whole["road_seeding"] = "by_sample";
  REQUIRE(studytest::RunInProcess(dir.File("part.sqlite"), part, 1).outcome ==
          study::Outcome::kComplete);
  REQUIRE(studytest::RunInProcess(dir.File("whole.sqlite"), whole, 2).outcome ==
          study::Outcome::kComplete);
  // The one cell of each file, without its cell_index (its place in the grid differs).
  auto cell = [](const std::string& file) {
    auto rows = studytest::SampleEffects(file, "c.road_class = 'B' AND c.speed_kmh = 100");
    for (auto& r : rows) r.erase(r.begin());
    return rows;
  };
  const auto a = cell(dir.File("part.sqlite"));
  CHECK(a.size() == 6 * 58);
  CHECK(a == cell(dir.File("whole.sqlite")));
}

TEST_CASE("log-uniform roughness stays within its ISO class", "[study]") {
  testutil::TempDir dir;
  json s = studytest::Study(30, {"C"}, {100.0});
  s["roughness"] = "log_uniform";
  REQUIRE(studytest::RunInProcess(dir.File("l.sqlite"), s, 2).outcome == study::Outcome::kComplete);
  auto store = storage::StudyStore::Open(dir.File("l.sqlite"), true);
  auto q = store->Query("SELECT MIN(A_r), MAX(A_r), COUNT(DISTINCT A_r) FROM samples");
  q.Step();
  const double gm = ArFromGd(256e-6);
  CHECK(q.Double(0) >= gm / 2);
  CHECK(q.Double(1) <= gm * 2);
  CHECK(q.Int(2) == 30);
  CHECK(q.Double(1) / q.Double(0) > 2.0);  // 30 draws spread over the factor-4 range
}

TEST_CASE("files that are not bridgemc studies of this schema are refused", "[study]") {
  testutil::TempDir dir;
  {
    storage::Database other(dir.File("other.sqlite"), storage::Database::Mode::kReadWriteCreate);
    other.Exec("CREATE TABLE t (x); INSERT INTO t VALUES (1)");
  }
  CHECK_THROWS_WITH(storage::StudyStore::Open(dir.File("other.sqlite"), false),
                    Catch::Contains("not a bridgemc study file"));
  std::ofstream(dir.File("text.sqlite"))
      << "this is not a database at all, just text that is long enough";
  CHECK_THROWS_WITH(storage::StudyStore::Open(dir.File("text.sqlite"), false),
                    Catch::Contains("not a bridgemc study file"));
  REQUIRE(studytest::RunInProcess(dir.File("v.sqlite"), studytest::Study(2), 1).outcome ==
          study::Outcome::kComplete);
  {
    storage::Database db(dir.File("v.sqlite"), storage::Database::Mode::kReadWrite);
    db.Exec("PRAGMA user_version = 8");
  }
  CHECK_THROWS_WITH(storage::StudyStore::Open(dir.File("v.sqlite"), false),
                    Catch::Contains("schema version 8"));
}

TEST_CASE("a full disk or a read-only file stops the study, and nothing committed is lost",
          "[study]") {
  // fmt-style fault injection: the k-th write and every one after it fail. For several k the
  // study must stop with a storage error, leave a consistent file, and complete on resume with
  // exactly the statistics of an undisturbed run.
  testutil::TempDir dir;
  json s = studytest::Study(40, {"C"}, {100.0});
  // Commits by count (every 4 samples), not by time.
  s["writer"] = {{"batch_samples", 4}, {"batch_seconds", 3600}};
  REQUIRE(studytest::RunInProcess(dir.File("base.sqlite"), s, 2).outcome ==
          study::Outcome::kComplete);
  const auto baseline = studytest::DafStats(dir.File("base.sqlite"));
  const char* vfs = faultvfs::Name();
  // How many writes an undisturbed run makes through the VFS: the faults fall at fractions of
  // it (a faster engine commits fewer times; fixed counts would fall after the end).
  long writes = 0;
  {
    const auto config = study::ParseStudyConfig(s);
    storage::StudyStore::Create(dir.File("count.sqlite"),
                                study::DescribeNewStudy(config, s.dump()));
    REQUIRE(studytest::RunInProcess(dir.File("count.sqlite"), s, 2, vfs, false, [] {
              faultvfs::FailAfter(1L << 40, SQLITE_FULL);
            }).outcome == study::Outcome::kComplete);
    writes = faultvfs::Writes();
    faultvfs::Disarm();
  }
  REQUIRE(writes > 20);
  for (int code : {SQLITE_FULL, SQLITE_READONLY, SQLITE_IOERR_WRITE}) {
    // The writer commits what has queued when it wakes, so the count varies from run to run:
    // under a loaded machine it fell below half of the undisturbed count (a fault after
    // writes / 2 then came after the end, 2026-12-17), so the faults stay within the first third.
    for (long after : {3L, writes / 8, writes / 5, writes / 3}) {
      INFO("code " << code << ", failing after " << after << " writes");
      std::string name = "f";  // appended: GCC 12 warns falsely (-Wrestrict) on "f" + std::string&&
      name += std::to_string(code) + "_" + std::to_string(after) + ".sqlite";
      const std::string db = dir.File(name);
      // Create the file cleanly, then let writes fail while the study runs.
      const auto config = study::ParseStudyConfig(s);
      storage::StudyStore::Create(db, study::DescribeNewStudy(config, s.dump()));
      const auto r =
          studytest::RunInProcess(db, s, 2, vfs, false, [&] { faultvfs::FailAfter(after, code); });
      faultvfs::Disarm();
      CHECK(r.outcome == study::Outcome::kFileError);
      CHECK(r.storage_condition);
      CHECK_THAT(r.message, Catch::Contains("cannot be written") &&
                                Catch::Contains("no committed sample is lost"));
      CheckInvariants(db);
      const auto resumed = studytest::RunInProcess(db, s, 2, nullptr, false);
      CHECK(resumed.outcome == study::Outcome::kComplete);
      CheckInvariants(db);
      CHECK(studytest::Identical(studytest::DafStats(db), baseline));
    }
  }
}

TEST_CASE("a study file is created whole or not at all", "[study]") {
  testutil::TempDir dir;
  const json s = studytest::Study(4);
  const auto config = study::ParseStudyConfig(s);
  for (long after : {0L, 1L, 5L}) {
    faultvfs::FailAfter(after, SQLITE_FULL);
    CHECK_THROWS_AS(
        storage::StudyStore::Create(dir.File("c.sqlite"), study::DescribeNewStudy(config, s.dump()),
                                    faultvfs::Name()),
        storage::SqliteError);
    faultvfs::Disarm();
    CHECK_FALSE(std::filesystem::exists(dir.File("c.sqlite")));
  }
}

TEST_CASE("base_overrides patch the base case, and the file keeps the patched whole", "[study]") {
  json s = studytest::Study(3);
  s["base_overrides"] = {{"contact", {{"model", "unilateral"}, {"patch_length", 0.2}}},
                         {"solver", {{"approach", 50.0}}}};
  const json resolved = study::ResolveStudyJson(s, ".");
  CHECK_FALSE(resolved.contains("base_overrides"));
  CHECK(resolved["base"]["contact"]["model"] == "unilateral");
  CHECK(resolved["base"]["deck"]["spans"] == s["base"]["deck"]["spans"]);  // the rest untouched
  const auto config = study::ParseStudyConfig(resolved);
  CHECK(config.base.contact.model == ContactModel::kUnilateral);
  CHECK(config.base.contact.patch_length == 0.2);
  CHECK(config.base.solver.approach == 50.0);
  s["base_overrides"] = {{"contact", {{"model", "sticky"}}}};
  CHECK_THROWS_WITH(study::ParseStudyConfig(study::ResolveStudyJson(s, ".")),
                    Catch::Contains("base.contact.model: must be \"linear\" or \"unilateral\""));
  s["base_overrides"] = "unilateral";
  CHECK_THROWS_WITH(study::ResolveStudyJson(s, "."),
                    Catch::Contains("base_overrides: must be an object"));
}

TEST_CASE("a smooth road is deterministic: its cells run one sample", "[study]") {
  testutil::TempDir dir;
  json s = studytest::Study(7);
  s["grid"] = {{"A_r", {0, 2e-5}}, {"speeds_kmh", {90, 110}}, {"load_cases", {3}}};
  const auto config = study::ParseStudyConfig(s);
  CHECK(config.samples_budget() == 2 * 1 + 2 * 7);
  REQUIRE(studytest::RunInProcess(dir.File("d.sqlite"), s, 2).outcome == study::Outcome::kComplete);
  auto store = storage::StudyStore::Open(dir.File("d.sqlite"), true);
  CHECK(store->reader().SamplesDone() == 16);
  for (const auto& c : store->reader().Cells())
    CHECK(c.samples_budget == (c.road_class == "smooth" ? 1 : 7));
  CHECK(store->QueryInt("SELECT COUNT(*) FROM daf_stats WHERE road_class = 'smooth' AND n = 1")
            .value() == 2 * static_cast<long>(store->reader().Effects().size()));
}

TEST_CASE("a process killed while it creates a study file leaves no file or a whole one",
          "[study]") {
  // A child creates the file through a VFS that SIGKILLs it at its n-th write, for every n up to
  // a complete creation: after each death the file is either absent or a study file that opens.
  testutil::TempDir dir;
  const json s = studytest::Study(2);
  const auto config = study::ParseStudyConfig(s);
  const auto description = study::DescribeNewStudy(config, s.dump());
  const std::string db = dir.File("k.sqlite");
  const char* vfs = faultvfs::Name();
  bool completed = false;
  for (long n = 0; n < 200 && !completed; ++n) {
    const pid_t pid = fork();
    if (pid == 0) {
      faultvfs::KillAfter(n);
      try {
        storage::StudyStore::Create(db, description, vfs);
      } catch (...) {
        _exit(3);
      }
      _exit(0);
    }
    const int code = testutil::Wait(pid);
    INFO("killed at write " << n << ", exit " << code);
    if (std::filesystem::exists(db)) {
      CHECK_NOTHROW(storage::StudyStore::Open(db, true));
      completed = code == 0;
      CHECK(code == 0);  // a file exists only once the creation finished
    } else {
      CHECK(code == 128 + SIGKILL);
    }
  }
  CHECK(completed);
}

TEST_CASE("a study of more effects than a results row holds stores each sample in parts",
          "[study][unit]") {
  // 450 effects: rows of kEffectsPerRow = 200, so parts of 200, 200 and 50 effects, the last
  // part's columns past effect 449 NULL. Every number written comes back through the store, the
  // view sample_effects and the statistics' reader, bit for bit; verify finds a missing effect
  // and a number past the last one; a stopped cell's samples take their rows with them.
  constexpr int kEffects = 450;
  REQUIRE(storage::ResultColumns(kEffects) == storage::kEffectsPerRow);
  REQUIRE(storage::ResultParts(kEffects) == 3);
  CHECK(storage::ResultParts(2000) == 10);
  CHECK(storage::ResultColumns(15) == 15);
  CHECK(storage::ResultParts(15) == 1);
  testutil::TempDir dir;
  const std::string db = dir.File("parts.sqlite");
  storage::NewStudy study;
  study.name = "parts";
  study.config_json = "{}";
  study.program_version = "test";
  storage::CellRow cell;
  cell.road_class = "C";
  cell.load_path = "case 1";
  cell.samples_budget = 4;
  study.cells.push_back(cell);
  for (int e = 0; e < kEffects; ++e) {
    storage::EffectRow row;
    row.effect_index = e;
    row.label = std::to_string(e);
    row.label.insert(0, 1, 'E');  // (not "E" + ...: GCC 12 warns falsely of -Wrestrict there)
    row.kind = e % 2 == 0 ? EffectKind::kDeflection : EffectKind::kMomentX;
    row.x = 1.0 + 0.01 * e, row.y = 0.5;
    study.effects.push_back(row);
  }
  // Whole numbers would be stored by SQLite as integers: these are not.
  auto record = [&](int index, bool ok) {
    storage::SampleRecord r;
    r.sample_index = index;
    r.ok = ok;
    r.error = ok ? "" : "diverged";
    r.A_r = 1.1e-5;
    r.steps = 100;
    if (!ok) return r;
    for (int e = 0; e < kEffects; ++e) {
      const double dyn_max = 1.0 + 1e-3 * e + 1e-5 * index, dyn_min = -0.3 - 1e-4 * e;
      const double sta_max = 0.7 + 1e-4 * e, sta_min = -0.2 - 1e-6 * index;
      r.dyn_max.push_back(dyn_max), r.dyn_min.push_back(dyn_min);
      r.sta_max.push_back(sta_max), r.sta_min.push_back(sta_min);
      // The DAF rule: magnitudes for a deflection; the static extreme of larger magnitude
      // (sta_max here) against the dynamic extreme of its sign otherwise.
      r.daf.push_back(e % 2 == 0 ? std::max(std::abs(dyn_max), std::abs(dyn_min)) /
                                       std::max(std::abs(sta_max), std::abs(sta_min))
                                 : dyn_max / sta_max);
    }
    return r;
  };
  const std::vector<storage::SampleRecord> records = {record(0, true), record(1, false),
                                                      record(2, true), record(3, true)};
  {
    auto store = storage::StudyStore::Create(db, study);
    store->writer().CommitBatch(records, {});
  }
  auto store = storage::StudyStore::Open(db, false);
  CHECK(store->QueryInt("SELECT COUNT(*) FROM sample_results").value() == 3 * 3);
  CHECK(store->QueryInt("SELECT COUNT(*) FROM sample_effects").value() == 3 * kEffects);
  CHECK(store
            ->QueryInt("SELECT COUNT(*) FROM sample_results WHERE part = 2 AND daf_49 IS "
                       "NOT NULL AND daf_50 IS NULL AND sta_min_199 IS NULL")
            .value() == 3);
  for (const auto& r : records) {
    INFO("sample " << r.sample_index);
    const auto back = store->reader().LoadSample(0, r.sample_index);
    REQUIRE(back);
    CHECK(back->ok == r.ok);
    CHECK(back->daf == r.daf);
    CHECK(back->dyn_max == r.dyn_max);
    CHECK(back->dyn_min == r.dyn_min);
    CHECK(back->sta_max == r.sta_max);
    CHECK(back->sta_min == r.sta_min);
    // Through the view, by effect index.
    auto s = store->Query(
        "SELECT e.effect_index, se.daf, se.dyn_max, se.dyn_min, se.sta_max, se.sta_min FROM "
        "sample_effects se JOIN effects e ON e.id = se.effect_id JOIN samples s ON s.id = "
        "se.sample_id WHERE s.sample_index = ? ORDER BY 1");
    s.Bind(1, r.sample_index);
    int n = 0;
    bool same = true;
    while (s.Step()) {
      const auto e = static_cast<std::size_t>(s.Int(0));
      same = same && e == static_cast<std::size_t>(n) && s.Double(1) == r.daf[e] &&
             s.Double(2) == r.dyn_max[e] && s.Double(3) == r.dyn_min[e] &&
             s.Double(4) == r.sta_max[e] && s.Double(5) == r.sta_min[e];
      ++n;
    }
    CHECK(n == (r.ok ? kEffects : 0));
    CHECK(same);
  }
  std::vector<std::vector<double>> dafs;
  store->reader().ForEachCellSamples(
      [&](int, const std::vector<storage::StudyReader::StoredSample>& c) {
        for (const auto& s : c) dafs.push_back(s.daf);
      });
  REQUIRE(dafs.size() == 4);
  CHECK(dafs[0] == records[0].daf);
  CHECK(dafs[1].empty());
  CHECK(dafs[3] == records[3].daf);
  CHECK(store->checks().CheckInvariants().empty());

  // Effect 449 (part 2, j = 49) taken away: one short; a number past the last effect: refused.
  const std::string sample2 = "(SELECT id FROM samples WHERE sample_index = 2)";
  studytest::Edit(*store)->Exec(
      "UPDATE sample_results SET daf_49 = NULL, dyn_max_49 = NULL, dyn_min_49 = NULL, sta_max_49 "
      "= NULL, sta_min_49 = NULL WHERE part = 2 AND sample_id = " +
      sample2);
  // Each edit also breaks the sample's checksum (schema.hpp, invariant 10): the last line.
  auto problems = store->checks().CheckInvariants();
  REQUIRE(problems.size() == 2);
  CHECK_THAT(problems[0], Catch::Contains("cell 0 sample 2: has 449 effects' results, not 450"));
  CHECK_THAT(problems[1], Catch::Contains("cell 0 sample 2: its numbers are not those it was "
                                          "stored with (its checksum differs)"));
  CHECK_THROWS_WITH(store->reader().ForEachCellSamples([](int, const auto&) {}),
                    Catch::Contains("has 449 effects' results, not 450"));
  studytest::Edit(*store)->Exec(
      "UPDATE sample_results SET daf_49 = 1.5, dyn_max_49 = 1.0, dyn_min_49 = -1.0, "
      "sta_max_49 = 1.0, sta_min_49 = -1.0, daf_50 = 1.0 WHERE part = 2 AND "
      "sample_id = " +
      sample2);
  problems = store->checks().CheckInvariants();
  REQUIRE(problems.size() == 3);
  CHECK_THAT(problems[0], Catch::Contains("1 results that are not finite numbers, or whose DAF "
                                          "is not the DAF rule"));
  CHECK_THAT(problems[1], Catch::Contains("numbers past its last effect"));
  CHECK_THAT(problems[2], Catch::Contains("checksum differs"));
  CHECK_THROWS_WITH(store->reader().ForEachCellSamples([](int, const auto&) {}),
                    Catch::Contains("has a result past its last effect"));
  // A third part row twice is not possible (the primary key); a part 3 is out of place.
  studytest::Edit(*store)->Exec("UPDATE sample_results SET daf_50 = NULL WHERE sample_id = " +
                                sample2);
  studytest::Edit(*store)->Exec("INSERT INTO sample_results (sample_id, part) VALUES (" + sample2 +
                                ", 3)");
  problems = store->checks().CheckInvariants();
  REQUIRE(problems.size() == 3);
  CHECK_THAT(problems[1], Catch::Contains("1 results rows of a part it cannot have"));

  // The cell stopped at 1: samples 1..3 deleted, their results rows by the cascade.
  store->writer().CommitBatch({}, {storage::StopDecision{0, 1}});
  CHECK(store->QueryInt("SELECT COUNT(*) FROM sample_results").value() == 3);
  CHECK(store->QueryInt("SELECT COUNT(*) FROM samples").value() == 1);
}

TEST_CASE(
    "a study chooses its modes and step once, at its grid's top speed and roughest road, and "
    "stores them with its static basis, and a stored configuration of 0.7 that states none of them "
    "is read as it ran",
    "[unit]") {
  // accuracy.hpp, 4: the stored configuration states what was chosen, so a later rule cannot
  // change a file's samples; a file of bridgemc 0.7 or older whose configuration states no
  // modes and no step ran with 25 modes and 1 ms, and is read with them.
  testutil::TempDir dir;
  json s = studytest::Study(2, {"A", "C"}, {60.0, 100.0});
  s["base"]["deck"].erase("modes");
  s["base"]["solver"].erase("dt");
  s["base"]["deck"]["basis"].erase("static_transverse_terms");  // paper.json pins 0.9's basis
  s["base"]["solver"]["approach"] = "auto";
  testutil::WriteJson(dir.File("study.json"), s);
  json resolved;
  const auto config = study::LoadStudyConfig(dir.File("study.json"), &resolved);
  // The run-up's rule is stated (paper.json's approach 0 made "auto" here) ...
  CHECK(resolved["base"]["solver"]["run_up"] == json({{"decay", 1e-3}, {"modes", "excited"}}));
  // The static basis across is stated too (deck_config.hpp): 36 elements on 13.715 m.
  CHECK(resolved["base"]["deck"]["basis"]["static_elements_across"] == 36);
  // At 100 km/h on class C (the roughest): modes to 1.25 x 27.8 m/s x 2.83 /m, dt 0.44 ms.
  CHECK(config.base.deck.modes.fmax_hz == Approx(1.25 * 100 / 3.6 * 2.83));
  CHECK(config.base.solver.dt == 0.00044);
  CHECK(config.accuracy.modes_chosen);
  CHECK(config.accuracy.dt_chosen);
  CHECK(resolved["base"]["deck"]["modes"]["fmax_hz"].get<double>() ==
        config.base.deck.modes.fmax_hz);
  CHECK(resolved["base"]["solver"]["dt"].get<double>() == config.base.solver.dt);
  CHECK(resolved["base"]["accuracy"]["chosen"] == json::array({"dt", "modes"}));
  // Read back as a study file holds it: the same settings, still counted as chosen.
  const auto stored = study::ParseStoredStudyConfig(resolved.dump(), "config_json");
  CHECK(stored.base.deck.modes.fmax_hz == config.base.deck.modes.fmax_hz);
  CHECK(stored.base.solver.dt == config.base.solver.dt);
  CHECK(stored.accuracy.modes_chosen);
  CHECK(stored.accuracy.dt_chosen);
  CHECK(stored.base.deck.basis.static_elements_across == 36);
  CHECK_FALSE(stored.base.deck.basis.StaticLegendre());
  // A smooth grid needs only the floor: modes to 30 Hz, 1 ms.
  json smooth = s;
  smooth["grid"].erase("road_classes");
  smooth["grid"]["A_r"] = {0};
  const auto quiet = study::ParseStudyConfig(study::ResolveStudyJson(smooth, "."));
  CHECK(quiet.base.deck.modes.fmax_hz == 30.0);
  CHECK(quiet.base.solver.dt == 1e-3);
  // The configuration as 0.7 stored it (no modes, no step, no accuracy): 25 modes and 1 ms.
  const json old = study::ResolveStudyJson(s, ".");
  const auto legacy = study::ParseStoredStudyConfig(old.dump(), "config_json");
  CHECK(legacy.base.deck.modes.count == 25);
  CHECK(legacy.base.deck.modes.fmax_hz == 0);
  CHECK(legacy.base.solver.dt == 1e-3);
  CHECK_FALSE(legacy.accuracy.modes_chosen);
  CHECK_FALSE(legacy.accuracy.dt_chosen);
  // ... and, stating no static basis, with 0.9's Legendre one: max(20, transverse_terms).
  CHECK(legacy.base.deck.basis.StaticLegendre());
  CHECK(legacy.base.deck.basis.static_transverse_terms == 20);
  // ... and its "auto" approach with 0.9's run-up: 1 % of every mode's start transient.
  CHECK(legacy.base.solver.approach_auto);
  CHECK(legacy.base.solver.run_up.decay == 0.01);
  CHECK_FALSE(legacy.base.solver.run_up.excited_only);
  CHECK(stored.base.solver.run_up.decay == 1e-3);
  CHECK(stored.base.solver.run_up.excited_only);
}

namespace {
std::vector<std::string> busy_warnings;
void KeepBusyWarning(const std::string& m) { busy_warnings.push_back(m); }
}  // namespace

TEST_CASE(
    "a connection held off by another's lock warns once, waits for it, and gives up only after "
    "its limit, naming the file",
    "[unit]") {
  // sqlite_db.hpp, BusyWait: 0.9 waited 10 s (sqlite3_busy_timeout) and then stopped a study's
  // writer with no word. Here the thresholds are shortened (warn after 0.2 s, give up after 5 s);
  // another connection holds a write transaction for 0.6 s: one warning, then the write goes
  // through. Held past a 0.3 s limit: SQLITE_BUSY with the file's name.
  using storage::BusyWait;
  using storage::Database;
  testutil::TempDir dir;
  const std::string path = dir.File("busy.sqlite");
  {
    Database d(path, Database::Mode::kReadWriteCreate);
    d.Exec("CREATE TABLE t(x)");
  }
  const BusyWait saved = storage::CurrentBusyWait();
  busy_warnings.clear();
  storage::SetBusyWait({0.2, 5.0, &KeepBusyWarning});
  Database holder(path, Database::Mode::kReadWrite), writer(path, Database::Mode::kReadWrite);
  holder.Exec("BEGIN IMMEDIATE");
  holder.Exec("INSERT INTO t VALUES (1)");
  std::thread release([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(600));
    holder.Exec("COMMIT");
  });
  const auto t0 = std::chrono::steady_clock::now();
  writer.Exec("INSERT INTO t VALUES (2)");
  const double waited =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  release.join();
  CHECK(waited >= 0.2);
  REQUIRE(busy_warnings.size() == 1);
  CHECK_THAT(busy_warnings[0], Catch::Contains("busy.sqlite") &&
                                   Catch::Contains("another connection has held a lock"));
  CHECK(writer.QueryInt("SELECT count(*) FROM t") == 2);
  // Past the limit: the statement fails, naming the file.
  storage::SetBusyWait({0.05, 0.3, &KeepBusyWarning});
  holder.Exec("BEGIN IMMEDIATE");
  CHECK_THROWS_WITH(writer.Exec("INSERT INTO t VALUES (3)"),
                    Catch::Contains("busy.sqlite") && Catch::Contains("locked"));
  holder.Exec("ROLLBACK");
  CHECK(busy_warnings.size() == 2);
  storage::SetBusyWait(saved);
}

// The study service as a user drives it, from other processes: crashes (SIGKILL) and resumes,
// signals, concurrent runs, status while running, and input that must write nothing.
#include <catch2/catch.hpp>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <sstream>
#include <thread>

#include "allowances.hpp"
#include "cell_statistics.hpp"
#include "sample_checksum.hpp"
#include "study_helpers.hpp"

using nlohmann::json;
using testutil::Exe;
using testutil::Run;

namespace {

// A study of `samples` runs at 100 km/h on class C (about 2 ms each on one core).
std::string WriteStudy(const testutil::TempDir& dir, int samples,
                       const std::string& name = "study.json") {
  json j;
  j["name"] = "cli test study";
  j["base"] = testutil::Source("examples/paper.json");
  j["grid"] = {{"road_classes", {"B", "C"}}, {"speeds_kmh", {100}}, {"load_cases", {3}}};
  j["samples_per_cell"] = samples / 2;
  j["master_seed"] = 7;
  j["writer"] = {{"batch_samples", 16}, {"batch_seconds", 0.1}};
  testutil::WriteJson(dir.File(name), j);
  return dir.File(name);
}

void Sleep(double s) { std::this_thread::sleep_for(std::chrono::duration<double>(s)); }

// Until a runner has planned its study and created the file (on a loaded machine that can take a
// second or more): timing-based tests then start from the same point. At most 10 s.
void WaitForFile(const std::string& path) {
  for (int i = 0; i < 400 && !std::filesystem::exists(path); ++i) Sleep(0.025);
}

bool LongForm() {
  const char* v = std::getenv("BRIDGEMC_LONG");
  return v && std::string(v) == "1";
}

// A fixture file copied into `dir` (tests may write the copy, never the fixture), its path.
std::string CopyFixture(const testutil::TempDir& dir, const std::string& fixture) {
  const std::string db = dir.File("old.sqlite");
  std::filesystem::copy_file(testutil::Source(fixture), db);
  return db;
}

// A new run, by this version, of a fixture's study (its base is the repository's paper case;
// `edit` changes the configuration first): the file an old fixture must match once resumed.
std::string FreshRunOf(const testutil::TempDir& dir, const std::string& fixture_json,
                       const std::function<void(json&)>& edit = {}) {
  std::ifstream in(testutil::Source(fixture_json));
  json j = json::parse(in);
  j["base"] = testutil::Source("examples/paper.json");
  if (edit) edit(j);
  testutil::WriteJson(dir.File("fresh.json"), j);
  const std::string fresh = dir.File("fresh.sqlite");
  REQUIRE(Run(Exe() + " study run " + dir.File("fresh.json") + " --db " + fresh).exit_code == 0);
  return fresh;
}

// A file's bytes: what "reading changed nothing" compares.
std::string FileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

}  // namespace

TEST_CASE("SIGKILL at random moments, resumed each time: statistics identical to the last bit",
          "[study][long]") {
  // Short form: 3 kills; BRIDGEMC_LONG=1: 10 kills, alternating 1 and 2 threads on resume.
  testutil::TempDir dir;
  const std::string study = WriteStudy(dir, 2400);
  const std::string log = dir.File("log.txt");
  const auto t0 = std::chrono::steady_clock::now();
  REQUIRE(Run(Exe() + " study run " + study + " --db " + dir.File("ref2.sqlite") + " --threads 2")
              .exit_code == 0);
  // Kills fall inside the run: the window scales with how long an undisturbed run takes here.
  const double duration =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  REQUIRE(Run(Exe() + " study run " + study + " --db " + dir.File("ref1.sqlite") + " --threads 1")
              .exit_code == 0);
  const auto ref = studytest::DafStats(dir.File("ref2.sqlite"));
  CHECK(studytest::Identical(ref, studytest::DafStats(dir.File("ref1.sqlite"))));

  const std::string db = dir.File("killed.sqlite");
  const int kills = LongForm() ? 10 : 3;
  std::random_device rd;
  std::mt19937 rng(rd());
  std::uniform_real_distribution<double> when(0.05 * duration, 0.8 * duration);
  int killed_mid_run = 0;
  for (int k = 0; k <= kills; ++k) {
    const std::string threads = (LongForm() && k % 2) ? "1" : "2";
    // A kill before the study file was created leaves nothing to resume: start it again, as a
    // user would (study resume says "no such file").
    const bool started = std::filesystem::exists(db);
    const std::vector<std::string> args =
        started ? std::vector<std::string>{"study", "resume", "--db", db, "--threads", threads}
                : std::vector<std::string>{"study", "run", study, "--db", db, "--threads", threads};
    const pid_t pid = testutil::Spawn(args, log);
    if (k == kills) {
      CHECK(testutil::Wait(pid) == 0);  // the last resume completes
      break;
    }
    const double t = when(rng);
    INFO("kill " << k + 1 << " after " << t << " s");
    Sleep(t);
    kill(pid, SIGKILL);
    const int code = testutil::Wait(pid);
    if (code == 128 + SIGKILL) ++killed_mid_run;
  }
  CHECK(killed_mid_run >= 1);
  auto store = bridgemc::storage::StudyStore::Open(db, true);
  CHECK(store->reader().Study().state == bridgemc::storage::StudyState::kComplete);
  CHECK(store->reader().SamplesDone() ==
        2400);  // every sample exactly once (and UNIQUE forbids twice)
  CHECK(studytest::Identical(studytest::DafStats(db), ref));
}

TEST_CASE("a second run or resume of a running study is refused", "[study][cli]") {
  testutil::TempDir dir;
  const std::string study = WriteStudy(dir, 8000);  // ~8 s on one thread: still running below
  const std::string db = dir.File("s.sqlite");
  const pid_t pid =
      testutil::Spawn({"study", "run", study, "--db", db, "--threads", "1"}, dir.File("log.txt"));
  WaitForFile(db);
  Sleep(0.3);
  const auto resume = Run(Exe() + " study resume --db " + db);
  CHECK(resume.exit_code == 4);
  CHECK_THAT(resume.out, Catch::Contains("is being run already (pid " + std::to_string(pid)));
  const auto again = Run(Exe() + " study run " + study + " --db " + db + " --replace");
  CHECK(again.exit_code == 4);
  // status works meanwhile, from this other process
  const auto status = Run(Exe() + " study status --db " + db + " --json");
  REQUIRE(status.exit_code == 0);
  const json j = json::parse(status.std_out);
  CHECK(j["state"] == "running");
  CHECK(j["running"] == true);
  CHECK(j["samples_needed"] == 8000);
  CHECK(j["samples_done"].get<long>() < 8000);
  kill(pid, SIGKILL);
  testutil::Wait(pid);
  const json after = json::parse(Run(Exe() + " study status --db " + db + " --json").std_out);
  CHECK(after["running"] == false);
  CHECK_THAT(after["state"].get<std::string>(), Catch::StartsWith("interrupted (stale"));
}

TEST_CASE("SIGTERM finishes the samples in flight, commits, and says how to resume",
          "[study][cli]") {
  testutil::TempDir dir;
  const std::string study = WriteStudy(dir, 6000);  // ~3 s on two threads: SIGTERM lands mid-run
  const std::string db = dir.File("s.sqlite");
  const std::string log = dir.File("log.txt");
  const pid_t pid = testutil::Spawn({"study", "run", study, "--db", db, "--threads", "2"}, log);
  WaitForFile(db);
  Sleep(0.4);
  kill(pid, SIGTERM);
  CHECK(testutil::Wait(pid) == 130);
  std::ifstream in(log);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  CHECK_THAT(text, Catch::Contains("interrupted: ") &&
                       Catch::Contains("resume with: bridgemc study resume --db " + db));
  CHECK_THAT(text, Catch::Contains("progress: "));  // not a terminal: plain progress lines
  {
    auto store = bridgemc::storage::StudyStore::Open(db, true);
    CHECK(store->reader().Study().state == bridgemc::storage::StudyState::kInterrupted);
    CHECK(store->reader().SamplesDone() > 0);
    CHECK(store->reader().SamplesDone() < 6000);
  }
  CHECK(Run(Exe() + " study resume --db " + db + " --threads 2").exit_code == 0);
  CHECK(bridgemc::storage::StudyStore::Open(db, true)->reader().SamplesDone() == 6000);
  const auto done = Run(Exe() + " study resume --db " + db);
  CHECK(done.exit_code == 0);
  CHECK_THAT(done.out, Catch::Contains("complete already"));
}

TEST_CASE("an invalid study file writes nothing, and an existing study is not overwritten",
          "[study][cli]") {
  testutil::TempDir dir;
  json bad;
  bad["name"] = "bad";
  bad["base"] = testutil::Source("examples/paper.json");
  bad["grid"] = {{"road_classes", {"C", "Q"}}, {"speeds_kmh", {100}}};
  bad["samples_per_cell"] = 4;
  testutil::WriteJson(dir.File("bad.json"), bad);
  const auto r =
      Run(Exe() + " study run " + dir.File("bad.json") + " --db " + dir.File("x.sqlite"));
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.out, Catch::Contains("grid.road_classes[1]: must be one of A, B, C, D, E, F, G, H"));
  CHECK_FALSE(std::filesystem::exists(dir.File("x.sqlite")));
  bad["grid"]["road_classes"] = {"C"};
  bad["base"] = {{"deck", {{"spans", {24, -30}}}}};
  testutil::WriteJson(dir.File("bad2.json"), bad);
  const auto r2 =
      Run(Exe() + " study run " + dir.File("bad2.json") + " --db " + dir.File("x.sqlite"));
  CHECK(r2.exit_code == 2);
  CHECK_THAT(r2.out, Catch::Contains("base.deck."));
  CHECK_FALSE(std::filesystem::exists(dir.File("x.sqlite")));

  const std::string study = WriteStudy(dir, 8);
  REQUIRE(Run(Exe() + " study run " + study + " --db " + dir.File("s.sqlite")).exit_code == 0);
  const auto before = std::filesystem::last_write_time(dir.File("s.sqlite"));
  const auto again = Run(Exe() + " study run " + study + " --db " + dir.File("s.sqlite"));
  CHECK(again.exit_code == 2);
  CHECK_THAT(again.out, Catch::Contains("already") && Catch::Contains("--replace"));
  CHECK(std::filesystem::last_write_time(dir.File("s.sqlite")) == before);
  CHECK(Run(Exe() + " study run " + study + " --db " + dir.File("s.sqlite") + " --replace")
            .exit_code == 0);
  // Another program's file is neither resumed nor replaced.
  std::ofstream(dir.File("notes.sqlite")) << "somebody's notes, not a database";
  CHECK(Run(Exe() + " study resume --db " + dir.File("notes.sqlite")).exit_code == 3);
  // Not a study file: the file is the problem, exit 3 in run as everywhere else.
  CHECK(Run(Exe() + " study run " + study + " --db " + dir.File("notes.sqlite") + " --replace")
            .exit_code == 3);
  CHECK(std::filesystem::file_size(dir.File("notes.sqlite")) > 0);
}

TEST_CASE("a read-only study file stops resume with a clear error", "[study][cli]") {
  if (geteuid() == 0)
    testutil::Skip(
        "running as root: file permissions do not bind (the fault-injection test covers read-only "
        "files)");
  testutil::TempDir dir;
  const std::string db = dir.File("s.sqlite");
  const pid_t pid =
      testutil::Spawn({"study", "run", WriteStudy(dir, 4000), "--db", db}, dir.File("log.txt"));
  WaitForFile(db);
  Sleep(0.2);
  kill(pid, SIGKILL);
  testutil::Wait(pid);
  std::filesystem::permissions(db, std::filesystem::perms::owner_read);
  const auto r = Run(Exe() + " study resume --db " + db);
  CHECK(r.exit_code == 3);
  CHECK_THAT(r.out, Catch::Contains("readonly") || Catch::Contains("read-only"));
}

TEST_CASE("the design allowances count the leading vehicle's real axles, every vehicle type",
          "[unit]") {
  // CHBDC's DLA goes by the axle count: 0.40 for one, 0.30 for two, 0.25 for three or more. The
  // axles are the model's (AxleLoads: wheels at one station), so an articulated truck counts the
  // axles on all its bodies and moving forces at one x count once.
  using bridgemc::study::DesignAllowances;
  bridgemc::CaseConfig c = bridgemc::LoadCaseConfig(testutil::Source("examples/paper.json"));
  auto chbdc = [](const bridgemc::CaseConfig& k) {
    for (const auto& a : DesignAllowances(k))
      if (a.code == "CHBDC") return std::pair{a.axles, a.daf};
    return std::pair{0, 0.0};
  };
  CHECK(chbdc(c) == std::pair{3, 1.25});  // the paper's truck
  c.vehicle = bridgemc::ReadVehicleConfig(json("hs20_44"));
  CHECK(chbdc(c) == std::pair{3, 1.25});  // articulated: 1 before 0.9 (DLA 0.40)
  c.vehicle = bridgemc::ReadVehicleConfig(json("h20_44"));
  CHECK(chbdc(c) == std::pair{2, 1.30});
  c.vehicle = bridgemc::ReadVehicleConfig(json("hl93_tandem"));
  CHECK(chbdc(c) == std::pair{2, 1.30});  // four moving forces, two axles (4 before 0.9)
  c.vehicle.type = bridgemc::VehicleType::kSprungMass;
  CHECK(chbdc(c) == std::pair{1, 1.40});
  // With traffic, the leader's: an HS20-44 leading the case's sprung mass.
  bridgemc::TrafficEntry lead;
  lead.own_vehicle = true;
  lead.vehicle = bridgemc::ReadVehicleConfig(json("hs20_44"));
  c.traffic = {lead};
  CHECK(chbdc(c) == std::pair{3, 1.25});
  // AASHTO Standard: one per span length, with its span.
  int standard = 0;
  for (const auto& a : DesignAllowances(c))
    if (a.code == "AASHTO Standard") {
      ++standard;
      CHECK(a.daf == Approx(1 + std::min(0.30, 15.24 / (a.span_m + 38.1))));
    }
  CHECK(standard == 2);  // 24 and 30 m
}

TEST_CASE("study report prints the envelope per road class, and --csv for machines",
          "[study][cli]") {
  testutil::TempDir dir;
  const std::string db = dir.File("s.sqlite");
  REQUIRE(
      Run(Exe() + " study run " + WriteStudy(dir, 40) + " --db " + db + " --threads 2").exit_code ==
      0);
  const auto table = Run(Exe() + " study report --db " + db);
  REQUIRE(table.exit_code == 0);
  CHECK_THAT(table.out,
             Catch::Contains("road B (A_r = 1.26e-05 m^3/cycle): 20 samples") &&
                 Catch::Contains("road C (A_r = 5.05e-05") && Catch::Contains("S2G3") &&
                 Catch::Contains("lift-off share by speed") && Catch::Contains("M:P2") &&
                 Catch::Contains("(section_moment)") && Catch::Contains("AASHTO LRFD, IM = 0.33") &&
                 Catch::Contains("DAF 1.330") && Catch::Contains("CHBDC, 3 axles: DLA 0.25"));
  const auto csv = Run(Exe() + " study report --db " + db + " --csv");
  REQUIRE(csv.exit_code == 0);
  CHECK_THAT(csv.out, Catch::StartsWith("road_class,effect,kind,unit,max_mean,") &&
                          Catch::Contains("\n\"C\",\"M:P2\",\"section_moment\",\"N m\","));
  CHECK(std::count(csv.out.begin(), csv.out.end(), '\n') == 1 + 2 * 58);
  const auto status = Run(Exe() + " study status --db " + db);
  CHECK_THAT(status.out,
             Catch::Contains("state: complete") && Catch::Contains("samples: 40 of 40"));
}

TEST_CASE(
    "a schema-1 study file (bridgemc 0.1) opens for status, report, verify and SQL, and resume "
    "refuses it and changes nothing",
    "[study][cli]") {
  // tests/data/study_v1.db: made by bridgemc 0.1.0 from tests/data/study_v1.json (2 cells of 3
  // samples, deflections at 15 points).
  testutil::TempDir dir;
  const std::string db = CopyFixture(dir, "tests/data/study_v1.db");
  auto bytes = [&] { return FileBytes(db); };
  const std::string before = bytes();

  const auto status = Run(Exe() + " study status --db " + db);
  CHECK(status.exit_code == 0);
  CHECK_THAT(status.out, Catch::Contains("state: complete") && Catch::Contains("samples: 6 of 6"));
  const auto report = Run(Exe() + " study report --db " + db);
  CHECK(report.exit_code == 0);
  CHECK_THAT(report.out, Catch::Contains("a schema-1 file of bridgemc 0.1.0: deflections only") &&
                             Catch::Contains("road C") && Catch::Contains("S2G3"));
  const auto csv = Run(Exe() + " study report --db " + db + " --csv");
  CHECK(std::count(csv.out.begin(), csv.out.end(), '\n') == 1 + 2 * 15);
  CHECK_THAT(csv.out, Catch::Contains("\n\"C\",\"S2G3\",\"deflection\",\"m\","));
  const auto verify = Run(Exe() + " study verify --db " + db);
  CHECK(verify.exit_code == 0);
  CHECK_THAT(
      verify.out,
      Catch::Contains(
          "equal to 1e-12 (the file is of bridgemc 0.1.0, which may round differently) (30 rows)"));

  // Through the store: the points are its deflection effects, with their statistics.
  {
    auto store = bridgemc::storage::StudyStore::Open(db, true);
    CHECK(store->schema_version() == 1);
    const auto effects = store->reader().Effects();
    REQUIRE(effects.size() == 15);
    CHECK(effects[7].label == "S2G3");
    CHECK(effects[7].kind == bridgemc::EffectKind::kDeflection);
    CHECK(*effects[7].x == 39.0);
    CHECK(store->queries().LoadStatistics().size() == 30);
    CHECK(store->QueryInt("SELECT COUNT(*) FROM daf_stats WHERE effect = point").value() == 30);
  }

  const auto resume = Run(Exe() + " study resume --db " + db);
  CHECK(resume.exit_code == 3);
  CHECK_THAT(resume.out, Catch::Contains("schema version 1") &&
                             Catch::Contains("cannot add to it") &&
                             Catch::Contains("bridgemc study run CONFIG --db NEW.db"));
  CHECK(bytes() == before);
}

TEST_CASE("under an MPI launcher with several ranks a study is refused before anything is written",
          "[study][cli]") {
  // Without MPI in the build every rank would run the whole study; with it, a launcher whose
  // ranks MPI does not see (here: none, the variables alone) would do the same. One rank is a
  // plain run.
  testutil::TempDir dir;
  const std::string db = dir.File("mpi.sqlite");
  const std::string study = testutil::Source("examples/traffic_grid_study.json");
  for (const char* env : {"OMPI_COMM_WORLD_SIZE=3", "PMI_SIZE=2"}) {
    const auto r = Run(std::string(env) + " " + Exe() + " study run " + study + " --db " + db);
    CHECK(r.exit_code == 2);
    CHECK_THAT(r.out, Catch::Contains("started by an MPI launcher with"));
    CHECK_FALSE(std::filesystem::exists(db));
  }
  CHECK(Run("OMPI_COMM_WORLD_SIZE=1 " + Exe() + " study run " + study + " --db " + db).exit_code ==
        0);
  CHECK(Run("OMPI_COMM_WORLD_SIZE=4 " + Exe() + " study resume --db " + db).exit_code == 2);
}

TEST_CASE(
    "a schema-2 study file (bridgemc 0.2) reads as it is and resumes to the bits of a new run",
    "[study][cli]") {
  // tests/data/study_v2.db: made by bridgemc 0.2.0 from tests/data/study_v2.json (2 cells of 4
  // samples), then cut back to an interrupted study (cell 1 keeps samples 0 and 1, no statistics).
  testutil::TempDir dir;
  const std::string db = CopyFixture(dir, "tests/data/study_v2.db");
  auto bytes = [&] { return FileBytes(db); };
  const std::string before = bytes();
  const auto status = Run(Exe() + " study status --db " + db);
  CHECK(status.exit_code == 0);
  CHECK_THAT(status.out, Catch::Contains("samples: 6 of 8"));
  {
    auto store = bridgemc::storage::StudyStore::Open(db, true);
    CHECK(store->schema_version() == 2);
    CHECK(store->reader().Parameters().empty());
    CHECK(store->reader().Cells()[1].traffic.empty());
    CHECK(store->checks().CheckInvariants().empty());
  }
  CHECK(Run(Exe() + " study verify --db " + db).exit_code == 0);
  CHECK(bytes() == before);  // reading changed nothing
  // Resumed: the file becomes version 5 (cells.traffic '', empty parameters tables, the results
  // packed) and holds
  // what a new run of the same study holds, bit for bit (0.2.0's samples and this version's).
  const auto resume = Run(Exe() + " study resume --db " + db);
  REQUIRE(resume.exit_code == 0);
  // The old file keeps its scheme (roads by cell: its configuration has no road_seeding); a new
  // study of the same configuration must ask for it, since new studies seed by sample.
  const std::string fresh =
      FreshRunOf(dir, "tests/data/study_v2.json", [](json& j) { j["road_seeding"] = "by_cell"; });
  const auto resumed = studytest::SampleEffects(db);
  CHECK(resumed.size() == 8 * 58);
  CHECK(resumed == studytest::SampleEffects(fresh));
  auto store = bridgemc::storage::StudyStore::Open(db, true);
  CHECK(store->schema_version() == bridgemc::storage::kSchemaVersion);
  CHECK(store->QueryInt("SELECT COUNT(*) FROM sample_parameters").value_or(-1) == 0);
  CHECK(store->QueryInt("SELECT COUNT(*) FROM daf_stats WHERE traffic = ''").value_or(0) == 2 * 58);
  CHECK(store->checks().CheckInvariants().empty());
}

TEST_CASE("a schema-4 study file (bridgemc 0.5) reads as it is and resumes with packed results",
          "[study][cli]") {
  // tests/data/study_v4.json run by bridgemc 0.5.0 (ded3f71, schema 4: a row of sample_effects
  // per sample and effect, 4 KiB pages), then cut back to an interrupted study (cell 1 keeps
  // samples 0 and 1, no statistics); it draws two factors (and so the gross mass, a third
  // parameter). Read-only it reads through
  // a temporary sample_results over its table and changes no byte; `resume` packs its results
  // into version 5's table and completes it to the bits of a new run of the same study.
  testutil::TempDir dir;
  const std::string db = CopyFixture(dir, "tests/data/study_v4.db");
  const std::string before = FileBytes(db);
  const auto status = Run(Exe() + " study status --db " + db);
  CHECK(status.exit_code == 0);
  CHECK_THAT(status.out, Catch::Contains("samples: 8 of 12"));
  CHECK(Run(Exe() + " study verify --db " + db).exit_code == 0);
  std::optional<bridgemc::storage::SampleRecord> old_sample;
  {
    auto store = bridgemc::storage::StudyStore::Open(db, true);
    CHECK(store->schema_version() == 4);
    CHECK(store->checks().CheckInvariants().empty());
    old_sample = store->reader().LoadSample(1, 1);
    REQUIRE(old_sample);
    CHECK(old_sample->daf.size() == 58);
    CHECK(old_sample->parameters.size() == 3);
  }
  const auto old_effects = studytest::SampleEffects(db);
  CHECK(old_effects.size() == 8 * 58);
  CHECK(FileBytes(db) == before);
  const auto resume = Run(Exe() + " study resume --db " + db);
  REQUIRE(resume.exit_code == 0);
  const std::string fresh = FreshRunOf(dir, "tests/data/study_v4.json");
  CHECK(studytest::SampleEffects(db) == studytest::SampleEffects(fresh));
  CHECK(studytest::SampleEffects(fresh, "NOT (c.cell_index = 1 AND s.sample_index >= 2)") ==
        old_effects);
  CHECK(studytest::Identical(studytest::DafStats(db), studytest::DafStats(fresh)));
  auto parameters = [](const std::string& file) {
    auto store = bridgemc::storage::StudyStore::Open(file, true);
    auto s = store->Query(
        "SELECT cell_index, sample_index, name, value FROM sample_parameter_values ORDER BY 1, 2, "
        "3");
    std::vector<std::string> rows;
    while (s.Step()) {
      char value[32];
      std::snprintf(value, sizeof value, "%.17g", s.Double(3));
      rows.push_back(s.Text(0) + " " + s.Text(1) + " " + s.Text(2) + " " + value);
    }
    return rows;
  };
  CHECK(parameters(db).size() == 12 * 3);
  CHECK(parameters(db) == parameters(fresh));
  auto store = bridgemc::storage::StudyStore::Open(db, true);
  CHECK(store->schema_version() == bridgemc::storage::kSchemaVersion);
  CHECK(store->QueryInt("SELECT COUNT(*) FROM sample_results").value_or(0) == 12);
  const auto migrated = store->reader().LoadSample(1, 1);
  REQUIRE(migrated);
  CHECK(migrated->daf == old_sample->daf);
  CHECK(migrated->sta_min == old_sample->sta_min);
  CHECK(migrated->parameters == old_sample->parameters);
  CHECK(store->checks().CheckInvariants().empty());
  CHECK(Run(Exe() + " study verify --db " + db).exit_code == 0);
}

TEST_CASE("a schema-3 study file (bridgemc 0.3) reads as it is and gains the Gumbel fit",
          "[study][cli]") {
  // tests/data/study_v3.json run by bridgemc 0.3.0 (ea79f02 built in a worktree): a complete
  // study of 2 cells of 12 samples, without the Gumbel columns. Read-only it shows them NULL and
  // changes no byte; `resume` brings it to version 5 and recomputes its statistics, which are
  // then those of a new run of the same study, bit for bit (0.3.0's samples are this version's).
  testutil::TempDir dir;
  const std::string db = CopyFixture(dir, "tests/data/study_v3.db");
  const std::string before = FileBytes(db);
  CHECK(Run(Exe() + " study status --db " + db).exit_code == 0);
  const auto report = Run(Exe() + " study report --db " + db + " --json");
  REQUIRE(report.exit_code == 0);
  const json old_cells = json::parse(report.std_out)["cells"];
  REQUIRE(old_cells.size() == 2 * 58);
  CHECK(old_cells[0]["gumbel_ad"].is_null());
  CHECK(Run(Exe() + " study verify --db " + db).exit_code == 0);
  {
    auto store = bridgemc::storage::StudyStore::Open(db, true);
    CHECK(store->schema_version() == 3);
    CHECK(store->checks().CheckInvariants().empty());
  }
  CHECK(FileBytes(db) == before);
  const auto resume = Run(Exe() + " study resume --db " + db);
  CHECK_THAT(resume.out, Catch::Contains("brought from schema 3 to " +
                                         std::to_string(bridgemc::storage::kSchemaVersion)));
  const std::string fresh = FreshRunOf(dir, "tests/data/study_v3.json");
  auto stats = [](const std::string& file) {
    auto store = bridgemc::storage::StudyStore::Open(file, true);
    CHECK(store->schema_version() == bridgemc::storage::kSchemaVersion);
    std::vector<std::vector<double>> out;
    for (const auto& c : store->queries().CellStatistics()) {
      const auto& t = c.stats;
      out.push_back({double(t.cell_index), double(t.effect_index), t.mean, t.p95, t.gumbel_loc,
                     t.gumbel_scale, t.gumbel_ad, t.gumbel_p999});
    }
    return out;
  };
  const auto migrated = stats(db);
  REQUIRE(migrated.size() == 2 * 58);
  CHECK(std::isfinite(migrated[0][6]));  // gumbel_ad
  CHECK(migrated == stats(fresh));
  CHECK(Run(Exe() + " study verify --db " + db).exit_code == 0);
}

TEST_CASE("study replay reruns any stored sample to the file's bits, with its history",
          "[study][cli]") {
  // Drawn vehicles and a traffic of two trucks, in batches of 16 on two threads: each sample
  // replayed alone (a batch of one) prints the stored numbers bit for bit; its --json has the
  // keys of simulate --json; its history has one row per step.
  testutil::TempDir dir;
  json j;
  j["name"] = "replay";
  j["base"] = testutil::Source("examples/paper.json");
  j["base_overrides"] = {{"traffic", json::parse(R"([{"lane": 3}, {"lane": 1, "offset_m": 8}])")}};
  j["grid"] = {{"road_classes", {"B", "C"}}, {"speeds_kmh", {90}}, {"load_cases", {3}}};
  j["samples_per_cell"] = 5;
  j["master_seed"] = 31;
  j["vehicle_parameters"] = json::parse(R"({
    "body_mass": {"distribution": "uniform", "min": 0.5, "max": 1.3},
    "tyre_stiffness": {"distribution": "lognormal", "mean": 1.0, "std": 0.2}})");
  testutil::WriteJson(dir.File("study.json"), j);
  const std::string db = dir.File("s.db");
  REQUIRE(Run(Exe() + " study run " + dir.File("study.json") + " --db " + db + " --threads 2")
              .exit_code == 0);
  for (int cell = 0; cell < 2; ++cell) {
    for (int sample = 0; sample < 5; ++sample) {
      const auto r = Run(Exe() + " study replay --db " + db + " --cell " + std::to_string(cell) +
                         " --sample " + std::to_string(sample) + " --json");
      REQUIRE(r.exit_code == 0);
      const json out = json::parse(r.std_out);
      CHECK(out["replay"]["matches"] == true);
      CHECK(out["replay"]["parameters"].size() == 6);  // 2 x (two factors and the gross mass)
    }
  }
  // The printed numbers are the file's: the DAF of effect 7 of cell 1, sample 3.
  const auto r = Run(Exe() + " study replay --db " + db + " --cell 1 --sample 3 --json --history " +
                     dir.File("h.csv"));
  REQUIRE(r.exit_code == 0);
  const json out = json::parse(r.std_out);
  auto store = bridgemc::storage::StudyStore::Open(db, true);
  const auto stored = store->reader().LoadSample(1, 3);
  REQUIRE(stored);
  REQUIRE(out["effects"].size() == stored->daf.size());
  for (std::size_t e = 0; e < stored->daf.size(); ++e) {
    CHECK(out["effects"][e]["daf"].get<double>() == stored->daf[e]);
    CHECK(out["effects"][e]["dyn_max"].get<double>() == stored->dyn_max[e]);
    CHECK(out["effects"][e]["sta_min"].get<double>() == stored->sta_min[e]);
  }
  std::ifstream h(dir.File("h.csv"));
  long lines = 0;
  std::string header;
  for (std::string line; std::getline(h, line);) {
    if (lines == 0) header = line;
    ++lines;
  }
  CHECK(lines == stored->steps + 2);  // the header, t = 0 and every step
  // The drawn vehicles' accelerations are there; their suspension forces are not (their springs
  // were drawn: the recorder knows the configured ones only).
  CHECK_THAT(header, Catch::Contains(",a_1/z_v_m_per_s2,") && Catch::Contains(",a_2/z_6_m_per_s2"));
  CHECK(header.find(",F_") == std::string::npos);
  // The same keys as simulate --json.
  const json sim = json::parse(
      Run(Exe() + " simulate " + testutil::Source("examples/paper.json") + " --json").std_out);
  for (const auto& [key, value] : sim.items()) CHECK(out.contains(key));
  // A cell or sample outside the study: exit 2 with the field.
  const auto bad = Run(Exe() + " study replay --db " + db + " --cell 0 --sample 5");
  CHECK(bad.exit_code == 2);
  CHECK_THAT(bad.out, Catch::Contains("--sample: cell 0 has samples 0..4"));
}

TEST_CASE("study report --json and --cells: every cell, and where each envelope maximum occurs",
          "[study][cli]") {
  // Two load paths and two traffics: the envelope's maxima are those of the daf_envelope view
  // (values and speeds), each with the cell it occurs in, which holds that value; --json lists
  // every cell and effect; --csv quotes its text (a traffic label with a comma).
  testutil::TempDir dir;
  json j;
  j["name"] = "report";
  j["base"] = testutil::Source("examples/paper.json");
  j["grid"] = {{"road_classes", {"B"}}, {"speeds_kmh", {70, 100}}, {"load_cases", {1, 3}}};
  j["grid"]["traffic"] = json::parse(R"([{"label": "one", "traffic": [{}]},
      {"label": "two, 20 m apart", "traffic": [{}, {"gap_m": 20}]}])");
  j["samples_per_cell"] = 6;
  j["master_seed"] = 3;
  testutil::WriteJson(dir.File("study.json"), j);
  const std::string db = dir.File("s.db");
  REQUIRE(Run(Exe() + " study run " + dir.File("study.json") + " --db " + db + " --threads 2")
              .exit_code == 0);
  const auto r = Run(Exe() + " study report --db " + db + " --json");
  REQUIRE(r.exit_code == 0);
  const json out = json::parse(r.std_out);
  CHECK(out["cells"].size() == 8 * 58);
  REQUIRE(out["roads"].size() == 1);
  const json& envelope = out["roads"][0]["envelope"];
  REQUIRE(envelope.size() == 58);
  auto store = bridgemc::storage::StudyStore::Open(db, true);
  auto view = store->Query(
      "SELECT max_mean, speed_at_max_mean, max_p95, speed_at_max_p95, max_daf, speed_at_max_daf "
      "FROM daf_envelope ORDER BY effect_index");
  int e = 0;
  while (view.Step()) {
    const json& row = envelope[e++];
    CHECK(row["max_mean"]["value"].get<double>() == view.Double(0));
    CHECK(row["max_mean"]["speed_kmh"].get<double>() == view.Double(1));
    CHECK(row["max_p95"]["value"].get<double>() == view.Double(2));
    CHECK(row["max_p95"]["speed_kmh"].get<double>() == view.Double(3));
    CHECK(row["max_daf"]["value"].get<double>() == view.Double(4));
    CHECK(row["max_daf"]["speed_kmh"].get<double>() == view.Double(5));
    // The named cell holds the maximum.
    const int cell = row["max_p95"]["cell_index"];
    const json& stats = out["cells"][cell * 58 + (e - 1)];
    CHECK(stats["p95"].get<double>() == row["max_p95"]["value"].get<double>());
    CHECK(stats["load_path"] == row["max_p95"]["load_path"]);
    CHECK(stats["traffic"] == row["max_p95"]["traffic"]);
  }
  CHECK(e == 58);
  const auto csv = Run(Exe() + " study report --db " + db + " --csv --cells");
  CHECK(std::count(csv.out.begin(), csv.out.end(), '\n') == 1 + 8 * 58);
  CHECK_THAT(csv.out, Catch::Contains(",\"two, 20 m apart\",\"S1G1\",\"deflection\","));
  const auto text = Run(Exe() + " study report --db " + db);
  CHECK_THAT(text.out, Catch::Contains("max p95 at") && Catch::Contains("24800 kg"));
  CHECK(Run(Exe() + " study report --db " + db + " --json --csv").exit_code == 2);
}

TEST_CASE(
    "study report gives the answer: the max p95 with its interval, characteristic value and "
    "Gumbel tail, from its cell",
    "[study][cli]") {
  // One road class, two speeds, 80 roads a cell (the interval needs n >= 72, the characteristic
  // value n >= 59, the Gumbel fit n >= 10): the report's JSON, CSV and text give, for every
  // effect's max p95, its cell's p95_ci_low, p95_ci_high, p95_upper95, gumbel_p999 and gumbel_ad
  // as daf_stats holds them for that cell; with 40 roads the interval's upper end and the
  // characteristic value are null (empty in the CSV, '-' in the text).
  testutil::TempDir dir;
  for (int n : {80, 40}) {
    INFO(n << " roads a cell");
    json j = studytest::Study(n, {"B"}, {60.0, 100.0});
    j["base"]["deck"]["modes"] = {{"count", 12}};
    const std::string db = dir.File("a" + std::to_string(n) + ".db");
    REQUIRE(studytest::RunInProcess(db, j, 2).outcome == bridgemc::study::Outcome::kComplete);
    const auto r = Run(Exe() + " study report --db " + db + " --json");
    REQUIRE(r.exit_code == 0);
    const json envelope = json::parse(r.std_out)["roads"][0]["envelope"];
    auto store = bridgemc::storage::StudyStore::Open(db, true);
    auto q = store->Query(
        "SELECT p95_ci_low, p95_ci_high, p95_upper95, gumbel_p999, gumbel_ad FROM daf_stats "
        "WHERE cell_index = ? AND effect_index = ?");
    const auto csv = Run(Exe() + " study report --db " + db + " --csv");
    std::vector<std::string> lines;
    std::istringstream in(csv.out);
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    REQUIRE(lines.size() == 1 + envelope.size());
    CHECK_THAT(lines[0],
               Catch::EndsWith("n_at_max_p95,p95_ci_low_at_max_p95,p95_ci_high_at_max_p95,"
                               "characteristic_at_max_p95,gumbel_p999_at_max_p95,"
                               "gumbel_ad_at_max_p95"));
    for (std::size_t e = 0; e < envelope.size(); ++e) {
      const json& p95 = envelope[e]["max_p95"];
      q.Reset();
      q.Bind(1, p95["cell_index"].get<int>());
      q.Bind(2, static_cast<int>(e));
      REQUIRE(q.Step());
      CHECK(p95["n"].get<long>() == n);
      auto same = [&](const json& v, int col) {
        if (q.IsNull(col)) return v.is_null();
        return v.is_number() && v.get<double>() == q.Double(col);
      };
      CHECK(same(p95["ci95"][0], 0));
      CHECK(same(p95["ci95"][1], 1));
      CHECK(same(p95["characteristic"], 2));
      CHECK(same(p95["gumbel_p999"], 3));
      CHECK(same(p95["gumbel_ad"], 4));
      CHECK(p95["ci95"][1].is_null() == (n < 72));  // the upper end needs 1 - 0.95^n >= 97.5 %
      CHECK(p95["characteristic"].is_null() == (n < 59));
      if (n >= 72) {
        CHECK(p95["ci95"][0].get<double>() <= p95["value"].get<double>());
        CHECK(p95["value"].get<double>() <= p95["ci95"][1].get<double>());
        CHECK(p95["value"].get<double>() <= p95["characteristic"].get<double>());
      }
      // The CSV's last six fields: n and the five, to 6 decimals (empty for null).
      std::vector<std::string> f;
      std::stringstream row(lines[e + 1]);
      for (std::string x; std::getline(row, x, ',');) f.push_back(x);
      REQUIRE(f.size() >= 6);
      const std::size_t k = f.size() - 6;
      CHECK(std::stol(f[k]) == n);
      auto csv_same = [&](const std::string& text, const json& v) {
        if (v.is_null()) return text.empty();
        return !text.empty() && std::abs(std::stod(text) - v.get<double>()) <= 5e-7;
      };
      CHECK(csv_same(f[k + 1], p95["ci95"][0]));
      CHECK(csv_same(f[k + 2], p95["ci95"][1]));
      CHECK(csv_same(f[k + 3], p95["characteristic"]));
      CHECK(csv_same(f[k + 4], p95["gumbel_p999"]));
    }
    const auto text = Run(Exe() + " study report --db " + db);
    CHECK_THAT(text.out, Catch::Contains("its 95 % interval") && Catch::Contains("charact."));
    if (n >= 72) {
      char interval[64];
      std::snprintf(interval, sizeof interval, "[%.4f, %.4f]",
                    envelope[0]["max_p95"]["ci95"][0].get<double>(),
                    envelope[0]["max_p95"]["ci95"][1].get<double>());
      CHECK_THAT(text.out, Catch::Contains(interval));
    }
  }
}

TEST_CASE(
    "the envelope's ties go to the lower speed, then the lower cell index, in the view and the "
    "report alike (schema 7)",
    "[study][cli]") {
  // One road class, two speeds, two load paths: four cells. Effect 0's mean, p95 and max are set
  // equal in chosen cells and larger than in the others; daf_envelope (schema.hpp, version 7)
  // must name the cell the rule names, and `study report --json` the same cell (the report reads
  // the view: one envelope). Version 6 broke a tie of one speed by SQLite's row order.
  testutil::TempDir dir;
  json j;
  j["name"] = "ties";
  j["base"] = testutil::Source("examples/paper.json");
  j["grid"] = {{"road_classes", {"B"}}, {"speeds_kmh", {70, 100}}, {"load_cases", {1, 3}}};
  j["samples_per_cell"] = 4;
  j["master_seed"] = 5;
  testutil::WriteJson(dir.File("study.json"), j);
  const std::string db = dir.File("s.db");
  REQUIRE(Run(Exe() + " study run " + dir.File("study.json") + " --db " + db).exit_code == 0);
  bridgemc::storage::Database d(db, bridgemc::storage::Database::Mode::kReadWrite);
  auto cells_at = [&](double speed) {
    std::vector<int> cells;
    auto s = d.Prepare("SELECT cell_index FROM cells WHERE speed_kmh = ? ORDER BY cell_index");
    s.Bind(1, speed);
    while (s.Step()) cells.push_back(static_cast<int>(s.Int(0)));
    return cells;
  };
  const std::vector<int> slow = cells_at(70), fast = cells_at(100);
  REQUIRE(slow.size() == 2);
  REQUIRE(fast.size() == 2);
  auto tie = [&](const std::vector<int>& cells) {
    d.Exec(
        "UPDATE cell_effect_stats SET mean = 1.01, p95 = 1.02, max = 1.03 WHERE effect_id = "
        "(SELECT id FROM effects WHERE effect_index = 0)");
    for (int c : cells)
      d.Exec(
          "UPDATE cell_effect_stats SET mean = 1.5, p95 = 1.6, max = 1.7 WHERE effect_id = "
          "(SELECT id FROM effects WHERE effect_index = 0) AND cell_id = (SELECT id FROM cells "
          "WHERE cell_index = " +
          std::to_string(c) + ")");
  };
  auto check_view = [&](int expected) {
    auto s = d.Prepare(
        "SELECT cell_at_max_mean, cell_at_max_p95, cell_at_max_daf, max_p95 FROM daf_envelope "
        "WHERE effect_index = 0");
    REQUIRE(s.Step());
    CHECK(s.Int(0) == expected);
    CHECK(s.Int(1) == expected);
    CHECK(s.Int(2) == expected);
    CHECK(s.Double(3) == 1.6);
  };
  auto check = [&](int expected) {
    check_view(expected);
    const auto r = Run(Exe() + " study report --db " + db + " --json");
    REQUIRE(r.exit_code == 0);
    const json out = json::parse(r.std_out);
    const json& e = out["roads"][0]["envelope"][0];
    for (const char* k : {"max_mean", "max_p95", "max_daf"}) CHECK(e[k]["cell_index"] == expected);
  };
  // Equal at both fast cells and at the second slow one: the slow one (lower speed) wins.
  tie({fast[0], fast[1], slow[1]});
  check(slow[1]);
  // Equal at the two fast cells only, in either order of the rows: the lower cell index.
  tie({fast[1], fast[0]});
  check(fast[0]);
  // The two fast cells' indexes swapped, so that the lower index is the later row: the view
  // still names the lower index (row order alone would name the other). The file no longer
  // matches its grid, so only the view is asked.
  d.Exec("UPDATE cells SET cell_index = -1 WHERE cell_index = " + std::to_string(fast[0]) +
         "; UPDATE cells SET cell_index = " + std::to_string(fast[0]) +
         " WHERE cell_index = " + std::to_string(fast[1]) +
         "; UPDATE cells SET cell_index = " + std::to_string(fast[1]) + " WHERE cell_index = -1");
  tie({fast[0], fast[1]});
  check_view(fast[0]);
}

TEST_CASE(
    "a schema-5 study file (bridgemc 0.6) is verified, then gains its checksums, and resumes to "
    "the bits of a new run",
    "[study][cli]") {
  // tests/data/study_v5.json run by bridgemc 0.6.0 (eb04d23: 13c6de9 with Eigen's blocking
  // pinned, so its bits on any CPU are 13c6de9's on a 48 KiB-L1 one; schema 5: no
  // config_digest, no checksums), then cut back to an interrupted study (cell 1 keeps samples 0 and
  // 1, no statistics). Read-only it reads as it is and changes no byte; `resume` verifies it as it
  // is, gives it the digest and every sample's checksum (schema.hpp, invariant 10) and completes
  // it to the bits of a new run, which `verify` then checks in full.
  testutil::TempDir dir;
  const std::string db = CopyFixture(dir, "tests/data/study_v5.db");
  const std::string before = FileBytes(db);
  CHECK(Run(Exe() + " study verify --db " + db).exit_code == 0);
  {
    auto store = bridgemc::storage::StudyStore::Open(db, true);
    CHECK(store->schema_version() == 5);
    CHECK(store->reader().Study().config_digest.empty());
    CHECK(store->checks().CheckInvariants().empty());
  }
  CHECK(FileBytes(db) == before);
  const auto old_effects = studytest::SampleEffects(db);
  CHECK(old_effects.size() == 8 * 58);
  // An edit made to the old file before it is resumed is refused, not blessed with checksums.
  {
    const std::string edited = dir.File("edited.sqlite");
    std::filesystem::copy_file(db, edited);
    bridgemc::storage::Database d(edited, bridgemc::storage::Database::Mode::kReadWrite);
    d.Exec("UPDATE sample_results SET daf_3 = daf_3 * 1.0000001");
    const auto r = Run(Exe() + " study resume --db " + edited);
    CHECK(r.exit_code == 3);
    CHECK_THAT(r.out, Catch::Contains("whose DAF is not the DAF rule"));
    auto store = bridgemc::storage::StudyStore::Open(edited, true);
    CHECK(store->schema_version() == 5);
  }
  const auto resume = Run(Exe() + " study resume --db " + db);
  REQUIRE(resume.exit_code == 0);
  const std::string fresh = FreshRunOf(dir, "tests/data/study_v5.json");
  CHECK(studytest::SampleEffects(db) == studytest::SampleEffects(fresh));
  CHECK(studytest::SampleEffects(fresh, "NOT (c.cell_index = 1 AND s.sample_index >= 2)") ==
        old_effects);
  CHECK(studytest::Identical(studytest::DafStats(db), studytest::DafStats(fresh)));
  // Every sample has its checksum: the 8 old ones (computed at the migration) and the 4 new.
  auto store = bridgemc::storage::StudyStore::Open(db, true);
  CHECK(store->QueryInt("SELECT COUNT(DISTINCT checksum) FROM samples WHERE checksum IS NOT NULL")
            .value() == 12);
  CHECK(store->schema_version() == bridgemc::storage::kSchemaVersion);
  CHECK(store->reader().Study().config_digest ==
        bridgemc::storage::ConfigDigest(store->reader().Study().config_json));
  CHECK(store->checks().CheckInvariants().empty());
  CHECK(Run(Exe() + " study verify --db " + db).exit_code == 0);
}

TEST_CASE(
    "a schema-6 study file (bridgemc 0.7 before the envelope's tie rule) is read as it is, and "
    "opened for writing gains the views of schema 7 with its numbers unchanged",
    "[study][cli]") {
  // tests/data/study_v6.json run by f9d984a (schema 6: daf_envelope tied on the speed only and
  // named no cells). Read-only it reads through the current views (invariant 9) and changes no
  // byte; `study resume` of the complete file verifies it as it is, makes its views again
  // (schema 7) and recomputes its statistics to the same bits; the checksums stay those it had.
  testutil::TempDir dir;
  const std::string db = CopyFixture(dir, "tests/data/study_v6.db");
  const std::string before = FileBytes(db);
  CHECK(Run(Exe() + " study verify --db " + db).exit_code == 0);
  const auto report = Run(Exe() + " study report --db " + db + " --json");
  REQUIRE(report.exit_code == 0);
  const auto old_stats = studytest::DafStats(db);
  std::vector<std::int64_t> old_sums;
  {
    auto store = bridgemc::storage::StudyStore::Open(db, true);
    CHECK(store->schema_version() == 6);
    CHECK(store->checks().CheckInvariants().empty());
    auto s = store->Query("SELECT checksum FROM samples ORDER BY id");
    while (s.Step()) old_sums.push_back(s.Int(0));
  }
  CHECK(old_sums.size() == 12);
  CHECK(FileBytes(db) == before);
  const auto resume = Run(Exe() + " study resume --db " + db);
  CHECK(resume.exit_code == 0);
  CHECK_THAT(resume.out, Catch::Contains("brought from schema 6 to 7"));
  auto store = bridgemc::storage::StudyStore::Open(db, true);
  CHECK(store->schema_version() == bridgemc::storage::kSchemaVersion);
  CHECK(store->checks().CheckInvariants().empty());
  CHECK(studytest::Identical(studytest::DafStats(db), old_stats));
  std::vector<std::int64_t> sums;
  auto s = store->Query("SELECT checksum FROM samples ORDER BY id");
  while (s.Step()) sums.push_back(s.Int(0));
  CHECK(sums == old_sums);
  // The file's own view is now version 7's: it names the cells of its maxima.
  bridgemc::storage::Database d(db, bridgemc::storage::Database::Mode::kReadOnly);
  CHECK(d.QueryInt("SELECT COUNT(*) FROM daf_envelope WHERE cell_at_max_p95 IS NOT NULL").value() ==
        2 * 58);  // two road classes
  const std::string fresh = FreshRunOf(dir, "tests/data/study_v6.json");
  CHECK(studytest::SampleEffects(db) == studytest::SampleEffects(fresh));
  CHECK(studytest::Identical(studytest::DafStats(db), studytest::DafStats(fresh)));
  const auto after = Run(Exe() + " study report --db " + db + " --json");
  CHECK(json::parse(after.std_out)["roads"] == json::parse(report.std_out)["roads"]);
  CHECK(Run(Exe() + " study verify --db " + db).exit_code == 0);
}

TEST_CASE(
    "a study that leaves its modes, step and static basis to bridgemc stores them, and resumes "
    "to the bits of an uninterrupted run",
    "[study][cli]") {
  // accuracy.hpp, 4: the settings chosen at `study run` are written into the stored
  // configuration; `resume` reads them from there (not from the rule again), so a resumed
  // sample is the bits of the same sample of an uninterrupted run. (Checked by hand across a
  // change of the rule itself: a file made when dt was rounded to 1 ms / k resumed, with the
  // later rounding, to its own 1/3 ms and the same bits.)
  testutil::TempDir dir;
  json j;
  j["name"] = "chosen settings";
  json base = testutil::PaperJson();
  base["deck"].erase("modes");
  base["solver"].erase("dt");
  base["deck"]["basis"].erase("static_transverse_terms");  // the default static basis
  j["base"] = base;
  j["grid"] = {{"road_classes", {"C"}}, {"speeds_kmh", {60, 100}}, {"load_cases", {3}}};
  j["samples_per_cell"] = 4;
  j["master_seed"] = 8;
  testutil::WriteJson(dir.File("study.json"), j);
  const std::string full = dir.File("full.sqlite"), cut = dir.File("cut.sqlite");
  const auto run = Run(Exe() + " study run " + dir.File("study.json") + " --db " + full);
  REQUIRE(run.exit_code == 0);
  CHECK_THAT(run.out, !Catch::Contains("warning"));  // nothing stated, nothing coarser
  {
    auto store = bridgemc::storage::StudyStore::Open(full, true);
    const json stored = json::parse(store->reader().Study().config_json);
    CHECK(stored["base"]["deck"]["modes"]["fmax_hz"].get<double>() ==
          Approx(1.25 * 100 / 3.6 * 2.83));
    CHECK(stored["base"]["solver"]["dt"].get<double>() == 0.00044);
    CHECK(stored["base"]["accuracy"]["chosen"] == json::array({"dt", "modes"}));
    CHECK(stored["base"]["deck"]["basis"]["static_elements_across"] == 36);
  }
  std::filesystem::copy_file(full, cut);
  {
    bridgemc::storage::Database d(cut, bridgemc::storage::Database::Mode::kReadWrite);
    d.Exec(
        "PRAGMA foreign_keys = ON; DELETE FROM samples WHERE sample_index >= 2; DELETE FROM "
        "cell_effect_stats; UPDATE "
        "studies SET state = 'interrupted'");
  }
  REQUIRE(Run(Exe() + " study resume --db " + cut).exit_code == 0);
  CHECK(studytest::SampleEffects(cut) == studytest::SampleEffects(full));
  CHECK(studytest::Identical(studytest::DafStats(cut), studytest::DafStats(full)));
  const auto report = Run(Exe() + " study report --db " + cut);
  CHECK_THAT(report.out, Catch::Contains("settings: modes to 98.2639 Hz (chosen), dt = 0.00044 s "
                                         "(chosen)"));
  CHECK(Run(Exe() + " study verify --db " + cut).exit_code == 0);
}

TEST_CASE(
    "bridgemc converge STUDY: each cell's own first samples at its settings and refined, and the "
    "samples each cell needs",
    "[study][cli]") {
  // A smooth cell and a class C one, 5 samples each (the smooth one runs 1), the paper's 25
  // stated modes. converge's unrefined DAFs are the study's own samples: their mean and spread
  // equal daf_stats' for the cell (the same values summed in the same order); the sample counts
  // are the formulas of daf_statistics.hpp on that spread (SamplesForMeanInterval for the
  // half-width asked; the p95's from the Gumbel fit, checked in test_statistics.cpp);
  // the stated modes move the pier's reaction beyond the tolerance (exit 1), as for a case.
  testutil::TempDir dir;
  json j = studytest::Study(5, {"C"}, {100.0});
  j["grid"]["A_r"] = {0.0};
  testutil::WriteJson(dir.File("study.json"), j);
  const std::string db = dir.File("study.db");
  REQUIRE(Run(Exe() + " study run " + dir.File("study.json") + " --db " + db).exit_code == 0);
  const auto r = Run(Exe() + " converge " + dir.File("study.json") +
                     " --roads 5 --effects S2G3,R:P2 --ci95-half-width 0.01 --json");
  CHECK(r.exit_code == 1);
  const json out = json::parse(r.std_out);
  CHECK(out["within_tolerance"] == false);
  CHECK(out["targets"]["ci95_half_width"] == 0.01);  // given
  CHECK(out["targets"]["p95_ci_width"] == 0.02);     // no stopping rule: the default
  REQUIRE(out["cells"].size() == 2);
  auto store = bridgemc::storage::StudyStore::Open(db, true);
  auto q = store->Query(
      "SELECT mean, std FROM daf_stats WHERE cell_index = ? AND effect = ? AND traffic = ''");
  bool reaction_moves = false;
  for (const json& cell : out["cells"]) {
    const int index = cell["cell"].get<int>();
    const bool smooth = cell["road"] == "smooth";
    INFO("cell " << index);
    CHECK(cell["samples"] == (smooth ? 1 : 5));
    REQUIRE(cell["effects"].size() == 2);
    for (const json& e : cell["effects"]) {
      q.Reset();
      q.Bind(1, index);
      q.Bind(2, e["effect"].get<std::string>());
      REQUIRE(q.Step());
      CHECK(e["mean_daf"].get<double>() == q.Double(0));
      if (smooth) {
        CHECK(cell["samples_for_mean"] == 1);
        CHECK(cell["samples_for_p95"] == 1);
        continue;
      }
      CHECK(e["std_daf"].get<double>() == q.Double(1));
      CHECK(e["samples_for_mean"].get<long>() ==
            static_cast<long>(std::ceil(std::pow(1.959964 * q.Double(1) / 0.01, 2))));
      CHECK(e["samples_for_p95"].get<long>() >= 72);
      CHECK(cell["samples_for_mean"].get<long>() >= e["samples_for_mean"].get<long>());
      if (e["effect"] == "R:P2")
        reaction_moves = std::abs(e["modes"]["mean_change"].get<double>()) > 0.01;
    }
  }
  CHECK(reaction_moves);
  // The text names the refinements; a case's override or a study's option in the wrong place is
  // refused, naming it.
  const auto text =
      Run(Exe() + " converge " + dir.File("study.json") + " --roads 2 --effects S2G3");
  CHECK_THAT(text.std_out, Catch::Contains("dt = 0.0005 s"));
  CHECK_THAT(text.std_out, Catch::Contains("samples: mean / p95"));
  // --cells: the cells named alone; a cell the study does not have is refused.
  const json one = json::parse(Run(Exe() + " converge " + dir.File("study.json") +
                                   " --roads 2 --effects S2G3 --cells 1 --json")
                                   .std_out);
  REQUIRE(one["cells"].size() == 1);
  CHECK(one["cells"][0]["cell"] == 1);
  const auto no_cell = Run(Exe() + " converge " + dir.File("study.json") + " --cells 0,7");
  CHECK(no_cell.exit_code == 2);
  CHECK_THAT(no_cell.out, Catch::Contains("--cells: \"7\" is not a cell of the study (0..1)"));
  const auto speed = Run(Exe() + " converge " + dir.File("study.json") + " --speed 80");
  CHECK(speed.exit_code == 2);
  CHECK_THAT(speed.out, Catch::Contains("--speed: a case's override"));
  const auto option =
      Run(Exe() + " converge " + testutil::Source("examples/paper.json") + " --p95-width 0.01");
  CHECK(option.exit_code == 2);
  CHECK_THAT(option.out, Catch::Contains("--p95-width: a study's option"));
}

TEST_CASE("daf_stats shows a cell as soon as it closes, while the study runs", "[study]") {
  // A smooth cell (one run: closed by its first commit) and a class C cell of 48 samples. While
  // the C cell's sample 40 runs, another connection finds the smooth cell's statistics in
  // daf_stats (waiting for the writer's commit, up to 20 s) and none of the C cell's (not all of
  // its samples exist yet); at the end every cell's statistics equal a recomputation from the
  // samples, the live rows included (study verify, and ComputeStatistics to the bit).
  testutil::TempDir dir;
  json j = studytest::Study(48, {"C"}, {100.0});
  j["grid"]["A_r"] = {0.0};
  const std::string db = dir.File("live.db");
  bool seen_smooth = false;
  long c_rows_while_open = -1;
  auto inject = [&](const bridgemc::study::Cell& cell, int sample, bridgemc::RunSummary*) {
    if (cell.road_label == "smooth" || sample != 40) return;
    auto store = bridgemc::storage::StudyStore::Open(db, true);
    for (int wait = 0; wait < 400 && !seen_smooth; ++wait) {
      seen_smooth = store
                        ->QueryInt(
                            "SELECT COUNT(*) FROM daf_stats WHERE road_class = 'smooth' "
                            "AND n = 1")
                        .value_or(0) > 0;
      if (!seen_smooth) std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    c_rows_while_open =
        store->QueryInt("SELECT COUNT(*) FROM daf_stats WHERE road_class = 'C'").value_or(0);
  };
  REQUIRE(studytest::RunInProcess(db, j, 2, nullptr, true, {}, inject).outcome ==
          bridgemc::study::Outcome::kComplete);
  CHECK(seen_smooth);
  CHECK(c_rows_while_open == 0);
  CHECK(Run(Exe() + " study verify --db " + db).exit_code == 0);
  auto store = bridgemc::storage::StudyStore::Open(db, true);
  const auto stored = store->queries().LoadStatistics();
  const auto computed = bridgemc::study::ComputeStatistics(*store);
  REQUIRE(stored.size() == computed.size());
  for (std::size_t i = 0; i < stored.size(); ++i) {
    CHECK(stored[i].cell_index == computed[i].cell_index);
    CHECK(stored[i].n == computed[i].n);
    CHECK((stored[i].mean == computed[i].mean ||
           (std::isnan(stored[i].mean) && std::isnan(computed[i].mean))));
    CHECK((stored[i].p95 == computed[i].p95 ||
           (std::isnan(stored[i].p95) && std::isnan(computed[i].p95))));
  }
}

// Hostile input II (issue 22): nothing a user does to a study loses it. Every case found by the
// second hostile sweep on 0.6.0 is here: outputs written over inputs or a study, SQL planted in
// a study file, a configuration edited under its samples, a removed study's journal, locks
// bypassed, files that hang or fill the memory, inputs that add up to nonsense, and exit codes
// and messages. Each failed before its fix (the note of issue 22 says how each was checked).
#include <fcntl.h>
#include <sys/stat.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <cstring>
#include <thread>

#include "bridgemc/limits.hpp"
#include "hostile_helpers.hpp"
#include "run_lock.hpp"
#include "study_store.hpp"

using hostile::Bytes;
using hostile::Case;
using hostile::CompleteStudy;
using hostile::Exists;
using hostile::Expect;
using hostile::Paper;
using hostile::Study;
using nlohmann::json;
using testutil::Exe;
using testutil::Run;

namespace {

namespace fs = std::filesystem;

// Runs SQL on a copy of `db` (or on db itself), with foreign keys on as bridgemc has them.
void Edit(const std::string& db, const std::string& sql) {
  bridgemc::storage::Database d(db, bridgemc::storage::Database::Mode::kReadWrite);
  d.Exec("PRAGMA foreign_keys = ON");
  d.Exec(sql);
}

std::string CopyOf(const testutil::TempDir& dir, const std::string& db, const std::string& name) {
  const std::string f = dir.File(name);
  fs::copy_file(db, f, fs::copy_options::overwrite_existing);
  return f;
}

// A study that runs long enough to be caught running (6000 samples a cell), spawned; returns
// its pid once it has committed samples.
pid_t StartLongStudy(const testutil::TempDir& dir, const std::string& db) {
  const std::string study = Study(
      dir, [](json& j) { j["samples_per_cell"] = 6000; }, "long.json");
  const pid_t pid = testutil::Spawn({"study", "run", study, "--db", db}, dir.File("long.log"));
  for (int i = 0; i < 400; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    try {
      if (Exists(db) && bridgemc::storage::StudyStore::Open(db, true)->reader().SamplesDone() > 0)
        return pid;
    } catch (const bridgemc::storage::SqliteError&) {
    }
  }
  FAIL("the long study did not start");
  return pid;
}

// The row id of cell c's sample i, and of cell c, as text for SQL.
std::string Id(const std::string& db, int c, int i) {
  auto store = bridgemc::storage::StudyStore::Open(db, true);
  return std::to_string(
      store
          ->QueryInt("SELECT s.id FROM samples s JOIN cells c ON c.id = s.cell_id WHERE "
                     "c.cell_index = " +
                     std::to_string(c) + " AND s.sample_index = " + std::to_string(i))
          .value());
}
std::string CellId(const std::string& db, int c) {
  auto store = bridgemc::storage::StudyStore::Open(db, true);
  return std::to_string(
      store->QueryInt("SELECT id FROM cells WHERE cell_index = " + std::to_string(c)).value());
}

void Stop(pid_t pid) {
  kill(pid, SIGKILL);
  testutil::Wait(pid);
}

std::string Fifo(const testutil::TempDir& dir, const std::string& name) {
  const std::string f = dir.File(name);
  REQUIRE(mkfifo(f.c_str(), 0644) == 0);
  return f;
}

// Everything a study file's readers print, for "the same numbers".
std::string Report(const std::string& db) {
  std::string cmd = Exe();  // "(" + ..., built in steps (GCC 12's -Wrestrict)
  cmd.insert(0, 1, '(');
  return Run(cmd + " study report --db " + db + " --json 2>/dev/null)").out;
}

}  // namespace

// --- outputs -------------------------------------------------------------------------------

TEST_CASE("a time history (--history) is never written over an input, a study or a journal",
          "[study][cli]") {
  testutil::TempDir dir;
  const std::string db = CompleteStudy(dir);
  const std::string before = Bytes(db);
  const std::string replay = Exe() + " study replay --db " + db + " --cell 0 --sample 0";
  Expect(Run(replay + " --history " + db), 2, "is an SQLite database");
  CHECK(Bytes(db) == before);
  // The journal of a study (it exists while a reader has it open; here made by hand).
  std::ofstream(db + "-wal") << "";
  Expect(Run(replay + " --history " + db + "-wal"), 2, "companion of");
  Expect(Run(replay + " --history " + db + ".lock"), 2, "companion of");
  fs::remove(db + "-wal");
  // simulate's own input, directly, through a symbolic link and through a hard link.
  const std::string cmd = Case(dir, [](json&) {});
  const std::string config = dir.File("case.json"), config_bytes = Bytes(config);
  Expect(Run(cmd + " --history " + config), 2, "an input of this command");
  fs::create_symlink(config, dir.File("link.csv"));
  Expect(Run(cmd + " --history " + dir.File("link.csv")), 2, "an input of this command");
  fs::create_hard_link(config, dir.File("hard.csv"));
  Expect(Run(cmd + " --history " + dir.File("hard.csv")), 2, "an input of this command");
  CHECK(Bytes(config) == config_bytes);
  // A vehicle file the case reads.
  std::ofstream(dir.File("truck.json")) << testutil::PaperJson()["vehicle"].dump();
  const std::string with_truck = Case(
      dir, [&](json& j) { j["vehicle"] = dir.File("truck.json"); }, "truck_case.json");
  const std::string truck = Bytes(dir.File("truck.json"));
  Expect(Run(with_truck + " --history " + dir.File("truck.json")), 2, "an input of this command");
  CHECK(Bytes(dir.File("truck.json")) == truck);
  // Not a file: refused.
  fs::create_directory(dir.File("folder"));
  Expect(Run(cmd + " --history " + dir.File("folder")), 2, "is a folder");
  // A legitimate history replaces an old one whole; a hard link to the old keeps the old.
  std::ofstream(dir.File("h.csv")) << "old";
  fs::create_hard_link(dir.File("h.csv"), dir.File("h_old.csv"));
  REQUIRE(Run(cmd + " --history " + dir.File("h.csv")).exit_code == 0);
  CHECK(Bytes(dir.File("h.csv")).rfind("t_s,front_x_m", 0) == 0);
  CHECK(Bytes(dir.File("h_old.csv")) == "old");
  // Standard output that cannot be written (a full disk) is a file error, not a success.
  const std::string report = Exe() + " study report --db " + db + " --csv";
  for (const std::string& c : {cmd + " --json", report})
    Expect(Run(std::string("(") += c + " > /dev/full)"), 3, "its output could not be written");
  // No temporary file is left beside it.
  for (const auto& e : fs::directory_iterator(dir.File("")))
    CHECK(e.path().filename().string().rfind(".h.csv.", 0) != 0);
}

TEST_CASE("a new study is never made over its inputs or a companion of another file",
          "[study][cli]") {
  testutil::TempDir dir;
  const std::string db = CompleteStudy(dir);
  const std::string study = dir.File("study.json"), study_bytes = Bytes(study);
  Expect(Run(Exe() + " study run " + study + " --db " + study), 2, "an input of this study");
  CHECK(Bytes(study) == study_bytes);
  for (const char* suffix : {"-wal", "-journal", ".lock", "-shm"}) {
    INFO(suffix);
    const auto r = Run(Exe() + " study run " + study + " --db " + db + suffix);
    Expect(r, 2, "companion of");
    if (std::string(suffix) != ".lock") CHECK_FALSE(Exists(db + suffix));
  }
  CHECK(Run(Exe() + " study verify --db " + db).exit_code == 0);
}

TEST_CASE("a run or resume refused for a missing or foreign --db leaves not even a lock file",
          "[study][cli]") {
  // storage/study_file.hpp, invariant 5: 0.7.0's first build left x.lock beside each of these.
  testutil::TempDir dir;
  const std::string study = Study(dir, [](json&) {}), other = dir.File("case.json");
  testutil::WriteJson(other, testutil::PaperJson());
  const std::string other_bytes = Bytes(other);
  Expect(Run(Exe() + " study run " + study + " --db " + other), 3,
         "not a bridgemc study file (not an SQLite database); not overwriting it");
  CHECK(Bytes(other) == other_bytes);
  CHECK_FALSE(Exists(other + ".lock"));
  Expect(Run(Exe() + " study resume --db " + other), 3, "not a bridgemc study file");
  CHECK_FALSE(Exists(other + ".lock"));
  Expect(Run(Exe() + " study resume --db " + dir.File("missing.sqlite")), 3, "no such file");
  CHECK_FALSE(Exists(dir.File("missing.sqlite.lock")));
  CHECK_FALSE(Exists(dir.File("missing.sqlite")));
}

// --- planted SQL -------------------------------------------------------------------------------

TEST_CASE("a trigger planted in a study file is never fired: resume refuses, readers read",
          "[study][cli]") {
  // schema.hpp, invariant 9. On 0.6.0 this trigger deleted 3 989 of 4 000 samples' results
  // during a resume that verify had called sound.
  testutil::TempDir dir;
  const std::string db = CompleteStudy(dir);
  Edit(db,
       "DELETE FROM samples WHERE sample_index >= 2; DELETE FROM cell_effect_stats; UPDATE "
       "studies SET state = 'interrupted'; CREATE TRIGGER wipe AFTER INSERT ON samples BEGIN "
       "DELETE FROM sample_results; END");
  const std::string before = Bytes(db);
  Expect(Run(Exe() + " study resume --db " + db), 3, "it holds a trigger \"wipe\" on samples");
  CHECK(Bytes(db) == before);
  Expect(Run(Exe() + " study verify --db " + db), 3, "trigger \"wipe\"");
  const auto status = Run(Exe() + " study status --db " + db);
  Expect(status, 0, "read through bridgemc's own views");
  CHECK_THAT(status.out, Catch::Contains("samples: 4 of 8"));
  CHECK(Bytes(db) == before);
}

TEST_CASE("a view replaced in a study file fools no reader and no verify", "[study][cli]") {
  testutil::TempDir dir;
  const std::string db = CompleteStudy(dir);
  const std::string report = Report(db);
  REQUIRE(report.find("\"max_p95\"") != std::string::npos);
  // The same columns, made-up numbers: the view every report and the README's queries read.
  Edit(db,
       "DROP VIEW daf_envelope; DROP VIEW daf_stats; CREATE VIEW daf_stats AS SELECT "
       "c.study_id, c.road_class, c.speed_kmh, c.load_path, c.vehicle_mass_kg, NULL AS point, "
       "s.n, 9.99 AS mean, s.std, s.ci95_low, s.ci95_high, s.p50, s.p90, 9.99 AS p95, s.p99, "
       "9.99 AS max, e.label AS effect, e.kind, e.unit, e.effect_index, c.traffic, c.cell_index, "
       "s.p95_ci_low, s.p95_ci_high, s.p95_upper95, s.gumbel_loc, s.gumbel_scale, s.gumbel_ad, "
       "s.gumbel_p999 FROM cell_effect_stats s JOIN cells c ON c.id = s.cell_id JOIN effects e "
       "ON e.id = s.effect_id");
  Expect(Run(Exe() + " study verify --db " + db), 3, "the view \"daf_stats\" is not bridgemc's");
  Expect(Run(Exe() + " study verify --db " + db), 3, "it lacks the view \"daf_envelope\"");
  CHECK(Report(db) == report);
  // Through the store (what Python and every reader use): its own view's numbers.
  auto store = bridgemc::storage::StudyStore::Open(db, true);
  CHECK(store->QueryInt("SELECT COUNT(*) FROM daf_stats WHERE mean = 9.99").value() == 0);
  CHECK_FALSE(store->foreign_objects().empty());
  Expect(Run(Exe() + " study resume --db " + db), 3, "not bridgemc's");
}

// --- integrity: the configuration and every sample ---------------------------------------------

TEST_CASE("a configuration edited under its samples is found, and resume refuses it",
          "[study][cli]") {
  // On 0.6.0 a changed master seed or damping in config_json resumed silently, mixing two
  // studies in one file (schema.hpp, invariant 10).
  testutil::TempDir dir;
  const std::string db = CompleteStudy(dir);
  // As a study killed before its first run ended: half its samples, no statistics yet.
  Edit(db,
       "DELETE FROM samples WHERE sample_index >= 2; DELETE FROM cell_effect_stats; UPDATE "
       "studies SET state = 'interrupted'");
  for (const char* edit : {"json_set(config_json, '$.master_seed', 12345)",
                           "json_set(config_json, '$.base.deck.damping_ratio', 0.05)"}) {
    INFO(edit);
    const std::string f = CopyOf(dir, db, "edited.sqlite");
    Edit(f, std::string("UPDATE studies SET config_json = ") + edit);
    const std::string before = Bytes(f);
    Expect(Run(Exe() + " study resume --db " + f), 3,
           "studies.config_json is not the configuration its samples were computed from");
    CHECK(Bytes(f) == before);
    Expect(Run(Exe() + " study verify --db " + f), 3, "its digest is not config_digest");
  }
  CHECK(Run(Exe() + " study resume --db " + db).exit_code == 0);
}

TEST_CASE("verify finds edits that keep every other invariant, down to one flipped bit",
          "[study][cli]") {
  testutil::TempDir dir;
  const std::string db = CompleteStudy(dir);
  REQUIRE(Run(Exe() + " study verify --db " + db).exit_code == 0);
  struct Case {
    const char* what;
    std::string sql, message;
  } cases[] = {
      {"A_r doubled", "UPDATE samples SET A_r = 2 * A_r WHERE id = 2", "its checksum differs"},
      {"a deflection negated, its static extremes swapped (the DAF unchanged)",
       "UPDATE sample_results SET dyn_max_0 = -dyn_min_0, dyn_min_0 = -dyn_max_0, sta_max_0 = "
       "-sta_min_0, sta_min_0 = -sta_max_0 WHERE sample_id = 2",
       "its checksum differs"},
      {"an ok sample with an error text", "UPDATE samples SET error = 'x' WHERE id = 2",
       "ok, yet it has an error text"},
      {"two samples swapped between cells (each keeps its index)",
       "UPDATE samples SET sample_index = 99 WHERE id = " + Id(db, 0, 1) +
           "; UPDATE samples SET cell_id = " + CellId(db, 0) + " WHERE id = " + Id(db, 1, 1) +
           "; UPDATE samples SET cell_id = " + CellId(db, 1) +
           ", sample_index = 1 WHERE id = " + Id(db, 0, 1),
       "its checksum differs"},
      {"a cell stopped without a stopping rule",
       "UPDATE cells SET state = 'stopped', n_used = 2 WHERE cell_index = 0; DELETE FROM samples "
       "WHERE cell_id = (SELECT id FROM cells WHERE cell_index = 0) AND sample_index >= 2",
       "cell 0 is marked stopped at 2 samples, where the study has no stopping rule"},
      {"user_version set back to 4", "PRAGMA user_version = 4",
       "that no bridgemc of schema version 4 made"},
      {"a sample deleted from a complete study", "DELETE FROM samples WHERE id = 3",
       "samples in a study marked complete"},
      {"its statistics edited", "UPDATE cell_effect_stats SET mean = mean + 1e-9",
       "differ from those its samples give"},
      {"samples deleted from an unfinished study whose statistics summarise them",
       "DELETE FROM samples WHERE sample_index >= 2; UPDATE studies SET state = 'interrupted'",
       "summarises 4 samples, where the file holds 2"},
  };
  for (const Case& c : cases) {
    INFO(c.what);
    const std::string f = CopyOf(dir, db, "edited.sqlite");
    Edit(f, c.sql);
    Expect(Run(Exe() + " study verify --db " + f), 3, c.message);
    // A file verify rejects is not resumed, complete or not (0.6.0: "complete already", exit 0).
    const std::string before = Bytes(f);
    const auto resume = Run(Exe() + " study resume --db " + f);
    CHECK(resume.exit_code == 3);
    CHECK(Bytes(f) == before);
  }
  // One bit flipped in a page of sample_results, in a value that no other rule ties: the
  // positive static extreme of a deflection (the DAF takes the other, larger one).
  double sta_max = 0;
  std::int64_t id = 0;
  {
    auto store = bridgemc::storage::StudyStore::Open(db, true);
    auto s = store->Query(
        "SELECT sample_id, sta_max_0 FROM sample_results WHERE sta_max_0 > 0 AND sta_max_0 < "
        "-sta_min_0 LIMIT 1");
    REQUIRE(s.Step());
    id = s.Int(0);
    sta_max = s.Double(1);
  }
  const std::string f = CopyOf(dir, db, "flipped.sqlite");
  REQUIRE(hostile::FlipStoredBit(f, sta_max));
  const auto v = Run(Exe() + " study verify --db " + f);
  Expect(v, 3, "its checksum differs");
  CHECK_THAT(v.out, !Catch::Contains("DAF rule"));
  INFO("sample " << id);
}

// --- a removed study's journal, locks by identity -----------------------------------------------

TEST_CASE("a removed study's -wal and -shm never reach a new study at its path", "[study][cli]") {
  testutil::TempDir dir;
  const std::string db = dir.File("x.sqlite");
  const pid_t pid = StartLongStudy(dir, db);
  Stop(pid);  // killed: its -wal and -shm stay beside it
  REQUIRE(Exists(db + "-wal"));
  fs::remove(db);
  const std::string study = Study(dir, [](json&) {});
  const auto r = Run(Exe() + " study run " + study + " --db " + db);
  Expect(r, 0, "removed, left by a study that was removed");
  CHECK(Run(Exe() + " study verify --db " + db).exit_code == 0);
  const std::string fresh = dir.File("fresh.sqlite");
  REQUIRE(Run(Exe() + " study run " + study + " --db " + fresh).exit_code == 0);
  auto keyed = [](const std::string& file) {
    auto store = bridgemc::storage::StudyStore::Open(file, true);
    auto s = store->Query(
        "SELECT group_concat(printf('%.17g', daf)) FROM (SELECT daf FROM sample_effects "
        "ORDER BY sample_id, effect_id)");
    s.Step();
    return s.Text(0) + "|" + std::to_string(store->reader().SamplesDone());
  };
  CHECK(keyed(db) == keyed(fresh));
}

TEST_CASE("two writers of one study are impossible through a hard link or a removed lock file",
          "[study][cli]") {
  testutil::TempDir dir;
  const std::string db = dir.File("x.sqlite");
  const pid_t pid = StartLongStudy(dir, db);
  fs::create_hard_link(db, dir.File("link.sqlite"));
  Expect(Run(Exe() + " study resume --db " + dir.File("link.sqlite")), 4, "is being run already");
  fs::remove(db + ".lock");
  Expect(Run(Exe() + " study resume --db " + db), 4, "is being run already");
  CHECK(bridgemc::study::RunLock::IsHeld(db));
  CHECK(bridgemc::study::RunLock::IsHeld(dir.File("link.sqlite")));
  Stop(pid);
  CHECK_FALSE(bridgemc::study::RunLock::IsHeld(db));
  CHECK(Run(Exe() + " study verify --db " + db).exit_code == 0);
}

// --- special files, cycles, sizes --------------------------------------------------------------

TEST_CASE("FIFOs, devices and cycles of references are refused at once, never waited on", "[cli]") {
  testutil::TempDir dir;
  const std::string t = "timeout 30 ";  // a hang fails the test instead of holding ctest
  Expect(Run(t + Exe() + " simulate " + Fifo(dir, "fifo_case.json")), 2, "is a FIFO (named pipe)");
  Expect(Run(t + Exe() + " simulate " + Paper() + " --terms 10 --phases " +
             Fifo(dir, "fifo_phases.json")),
         2, "is a FIFO");
  const std::string vehicle_fifo = Fifo(dir, "fifo_vehicle.json");
  Expect(Run(t + Case(dir, [&](json& j) { j["vehicle"] = vehicle_fifo; })), 2,
         "vehicle: " + vehicle_fifo + ": is a FIFO");
  const std::string csv_fifo = Fifo(dir, "fifo_profile.csv");
  Expect(Run(t + Case(dir,
                      [&](json& j) {
                        j["road"] = {{"profile", csv_fifo}};
                      })),
         2, "road.profile: \"" + csv_fifo + "\": is a FIFO");
  Expect(Run(t + Case(dir,
                      [&](json& j) {
                        j["road"] = {{"profile", "/dev/zero"}};
                      })),
         2, "is a character device");
  const std::string db_fifo = Fifo(dir, "fifo_db.sqlite");
  for (const char* cmd : {"status", "verify", "report"})
    Expect(Run(t + Exe() + " study " + cmd + " --db " + db_fifo), 2,
           "--db: \"" + db_fifo + "\" is a FIFO (named pipe), not a study file");
  Expect(Run(t + Exe() + " study status --db \"\""), 2, "--db: an empty path");
  // A vehicle file that names itself, and two that name each other.
  std::ofstream(dir.File("self.json")) << "\"self.json\"";
  Expect(Run(t + Case(dir, [&](json& j) { j["vehicle"] = dir.File("self.json"); })), 2,
         "is reached again through its own references");
  std::ofstream(dir.File("a.json")) << "\"b.json\"";
  std::ofstream(dir.File("b.json")) << "\"a.json\"";
  Expect(Run(t + Case(dir, [&](json& j) { j["vehicle"] = dir.File("a.json"); })), 2,
         "is reached again through its own references");
  // A chain that ends in a vehicle is followed, from each file's own folder.
  fs::create_directory(dir.File("lib"));
  std::ofstream(dir.File("lib/truck.json")) << testutil::PaperJson()["vehicle"].dump();
  std::ofstream(dir.File("alias.json")) << "\"lib/truck.json\"";
  CHECK(Run(Case(dir, [&](json& j) { j["vehicle"] = dir.File("alias.json"); }) + " --ar 0")
            .exit_code == 0);
}

TEST_CASE("thread counts are bounded by the cores this process may run on", "[cli]") {
  const int most = bridgemc::limits::kMaxThreadsPerCore *
                   static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const auto r = Run(Exe() + " bench --threads " + std::to_string(most + 1) + " --sims 1");
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.out, Catch::Contains("per core"));
}

// --- what the parts add up to ------------------------------------------------------------------

TEST_CASE("inputs that add up to nonsense are refused with the numbers", "[cli]") {
  testutil::TempDir dir;
  // 20 steps of 0.2 m: a 4 m cliff (0.6.0: DAF 168, exit 0).
  Expect(Run(Case(
             dir,
             [](json& j) {
               json d = json::array();
               for (int i = 0; i < 20; ++i)
                 d.push_back({{"x", 1.0 + i}, {"height", 0.2}, {"length", 0.5}, {"shape", "ramp"}});
               j["road"]["defects"] = d;
             })),
         2, "road.defects: together they rise to 4 m");
  // A bump in a pothole's place: within the bounds together, so accepted.
  CHECK(Run(Case(dir,
                 [](json& j) {
                   j["road"]["defects"] = {{{"x", 10.0}, {"height", 0.1}, {"length", 1.0}},
                                           {{"x", 10.0}, {"height", -0.05}, {"length", 1.0}}};
                 }) +
            " --ar 0")
            .exit_code == 0);
  // A measured profile of its header alone (0.6.0: a smooth road, exit 0), or of no station.
  std::ofstream(dir.File("empty.csv")) << "x,left\n";
  Expect(Run(Case(dir,
                  [&](json& j) {
                    j["road"] = {{"profile", dir.File("empty.csv")}};
                  })),
         2, "holds 0 stations below its header");
  Expect(Run(Case(dir,
                  [](json& j) {
                    j["road"] = {{"profile", {{"x", json::array()}, {"left", json::array()}}}};
                  })),
         2, "road.profile.x: needs at least 2 stations, got 0");
  // Elevations no road has, and a 5 m jump between two stations.
  auto profile_with = [&](double z) {
    return Case(dir, [&](json& j) {
      std::vector<double> x, left;
      for (int i = 0; i <= 1000; ++i) x.push_back(-100 + 0.25 * i), left.push_back(0.0);
      left[400] = z;
      j["road"] = {{"profile", {{"x", x}, {"left", left}}}};
    });
  };
  for (const double z : {1e308, 1e6})
    Expect(Run(profile_with(z)), 2,
           "road.profile.left[400]: must be <= 10000 m in magnitude (an elevation above or below "
           "any road), got " +
               std::string(z == 1e6 ? "1e+06" : "1e+308"));
  Expect(Run(profile_with(5.0)), 2,
         "road.profile.left[400]: must be <= 1 rise per m from the station before in magnitude");
  // Two vehicles of one lane, the follower faster: it would drive through the leader (0.6.0:
  // DAF 6.5).
  Expect(
      Run(Case(dir,
               [](json& j) {
                 j["traffic"] = {{{"lane", 3}}, {{"lane", 3}, {"gap_m", 20}, {"speed_kmh", 130}}};
               })),
      2, "traffic[1]: at 130 km/h it reaches traffic[0] (100 km/h) ahead of it in its lane");
  // A moment where the boundary conditions make it zero (0.6.0: DAF 2.0 from truncation).
  Expect(
      Run(Case(dir,
               [](json& j) {
                 j.erase("points");
                 j["effects"] = {{{"label", "My"}, {"kind", "moment_y"}, {"x", 39.0}, {"y", 0.0}}};
               })),
      2, "effects[0]: moment_y \"My\" at (39, 0) m lies on a free edge");
  Expect(
      Run(Case(dir,
               [](json& j) {
                 j.erase("points");
                 j["effects"] = {{{"label", "My"}, {"kind", "moment_y"}, {"x", 39.0}, {"y", 0.3}}};
               })),
      0, "within 3 times what the static basis gives on a free edge");
  // A deflection outside the deck is named as the effect it is.
  Expect(Run(Case(
             dir,
             [](json& j) {
               j.erase("points");
               j["effects"] = {{{"label", "W"}, {"kind", "deflection"}, {"x", 100.0}, {"y", 1.0}}};
             })),
         2, "effects[0].x: must be inside the deck");
  // Rigidities that cost digits: warned about.
  Expect(Run(Case(dir,
                  [](json& j) {
                    j["deck"]["D_y"] = 1e15;
                    j["deck"]["nu_xy"] = 0.0;
                  }) +
             " --ar 0"),
         0, "make the Ritz stiffness's largest eigenvalue");
  // Messages say the value as given.
  Expect(Run(Case(dir, [](json& j) { j["vehicle"]["acceleration_mps2"] = -10.1; })), 2,
         "vehicle.acceleration_mps2: must be <= 10 m/s^2 in magnitude (about 1 g: beyond any "
         "tyre's grip), got -10.1");
}

TEST_CASE("a study's settings that would be ignored or never met are refused", "[study][cli]") {
  testutil::TempDir dir;
  const std::string db = " --db " + dir.File("x.sqlite");
  Expect(Run(Exe() + " study run " +
             Study(dir,
                   [](json& j) {
                     j["stopping"] = {{"p95_ci_width", 0}};
                   }) +
             db),
         2, "stopping.p95_ci_width: must be > 0 (leave the key out not to watch it), got 0");
  Expect(Run(Exe() + " study run " +
             Study(dir,
                   [](json& j) {
                     j["stopping"] = {{"p95_ci_width", 0.05}, {"min_samples", 32}};
                     j["samples_per_cell"] = 50;
                   }) +
             db),
         2, "exists from 72 samples on; with samples_per_cell 50 it can never be met");
  Expect(
      Run(Exe() + " study run " +
          Study(dir,
                [](json& j) {
                  j["grid"]["traffic"] = {{{"label", "two\nlines"}, {"traffic", {{{"lane", 3}}}}}};
                }) +
          db),
      2, "grid.traffic[0].label: must not hold control characters, got \"two\\x0alines\"");
  Expect(Run(Exe() + " study run " + Study(dir, [](json& j) { j["name"] = "a\rb"; }) + db), 2,
         "name: must not hold control characters");
  CHECK_FALSE(Exists(dir.File("x.sqlite")));
}

TEST_CASE("bench runs exactly --sims runs, on a measured road too", "[cli]") {
  Expect(Run(Exe() + " bench --sims 0"), 2, "--sims: must be from 1 to 1e8, got 0");
  Expect(Run(Exe() + " bench --sims 5 --seconds 1"), 2, "give one");
  const auto r = Run(Exe() + " bench --sims 5 --batch 4 --json");
  REQUIRE(r.exit_code == 0);
  const json j = json::parse(r.std_out);
  CHECK(j["sims"] == 5);
  CHECK(j["steps_per_sim"].get<double>() > 1000);
  // 0.6.0: SIGSEGV on any case with road.profile.
  Expect(
      Run(Exe() + " bench " + testutil::Source("examples/measured_road/case.json") + " --sims 2"),
      0, "sims_per_s");
}

// --- exit codes: signals before the run, read-only media ---------------------------------------

TEST_CASE("a signal while a study is validated or planned ends with exit 130, nothing written",
          "[study][cli]") {
  // A Ritz basis of 1500 functions: planning takes a few seconds (the modes), long enough for a
  // signal to arrive in it.
  testutil::TempDir dir;
  const std::string study = Study(dir, [](json& j) {
    j["base"] = testutil::PaperJson();
    j["base"]["deck"]["basis"] = {
        {"beam_modes", 50}, {"transverse_terms", 30}, {"elements_per_span", 40}};
  });
  const std::string db = dir.File("x.sqlite");
  for (int sig : {SIGINT, SIGTERM}) {
    const pid_t pid = testutil::Spawn({"study", "run", study, "--db", db}, dir.File("log.txt"));
    std::this_thread::sleep_for(std::chrono::milliseconds(700));
    kill(pid, sig);
    CHECK(testutil::Wait(pid) == 130);
    CHECK_FALSE(Exists(db));
    CHECK_THAT(Bytes(dir.File("log.txt")),
               Catch::Contains("before the study started; nothing was written"));
  }
}

TEST_CASE("status, report, verify and replay work on a study on read-only media", "[study][cli]") {
  if (Run("unshare -rm true").exit_code != 0)
    testutil::Skip("no user and mount namespace here (unshare -rm) for a read-only mount");
  testutil::TempDir dir;
  fs::create_directory(dir.File("ro"));
  const std::string db = CompleteStudy(dir, "ro/s.sqlite");
  const std::string report = Report(db);
  for (const char* f : {"-wal", "-shm"}) fs::remove(db + f);  // as a clean close leaves it
  const std::string ro = dir.File("ro");
  // Inside a mount namespace of its own: the folder bound read-only onto itself.
  auto inside = [&](const std::string& cmd) {
    return Run("unshare -rm sh -c 'mount --bind " + ro + " " + ro +
               " && mount -o remount,bind,ro " + ro + " " + ro + " && " + cmd + "'");
  };
  REQUIRE(inside("touch " + ro + "/probe").exit_code != 0);  // really read-only
  Expect(inside(Exe() + " study status --db " + db), 0, "state: complete");
  Expect(inside(Exe() + " study verify --db " + db), 0, "sound");
  CHECK(inside(Exe() + " study report --db " + db + " --json 2>/dev/null").out == report);
  Expect(inside(Exe() + " study replay --db " + db + " --cell 1 --sample 2"), 0,
         "the stored numbers, bit for bit");
  // An output that cannot be written there is a file error (exit 3), refused before the run.
  Expect(inside(Exe() + " simulate " + Paper() + " --history " + ro + "/h.csv"), 3,
         "--history: cannot write");
  CHECK_FALSE(Exists(db + "-shm"));
  // A -wal of commits beside it, but no -shm to read it with: refused, with what to do.
  {
    const pid_t pid = StartLongStudy(dir, ro + "/live.sqlite");
    Stop(pid);
  }
  fs::remove(ro + "/live.sqlite-shm");
  Expect(inside(Exe() + " study status --db " + ro + "/live.sqlite"), 3,
         "holds commits that are not in the file yet");
}

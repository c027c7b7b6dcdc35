// Hostile and careless input (issue 8): every case that once crashed, hung, printed nonsense with
// exit 0 or destroyed a file is here, and must now end with a clear message, the documented exit
// code (2 bad input, 3 the file, 4 held by another process) and nothing written. The sweep at the
// end substitutes hostile values into every numeric field of the paper's case.
#include <sys/stat.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <regex>
#include <thread>

#include "bridgemc/case_runner.hpp"
#include "bridgemc/limits.hpp"
#include "hostile_helpers.hpp"
#include "run_lock.hpp"
#include "study_helpers.hpp"
#include "study_runner.hpp"
#include "study_store.hpp"

using nlohmann::json;
using testutil::Exe;
using testutil::Run;

namespace {

using hostile::Case;
using hostile::Exists;
using hostile::Expect;
using hostile::Paper;
using hostile::Study;

double Seconds(const std::function<void()>& f) {
  const auto t0 = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Appended piece by piece: GCC 12 warns falsely (-Wrestrict) on "p" + std::string&&.
std::string Label(const char* prefix, int i) {
  std::string s = prefix;
  s += std::to_string(i);
  return s;
}

}  // namespace

TEST_CASE("positions of 1e308 and absurd road sizes are refused, not crashed on", "[cli]") {
  testutil::TempDir dir;
  Expect(Run(Case(dir, [](json& j) { j["solver"]["approach"] = 1e308; })), 2,
         "solver.approach: must be <= 2000 m");
  Expect(Run(Case(dir, [](json& j) { j["vehicle"]["axles"][0]["x"] = 1e308; })), 2,
         "vehicle.axles[0].x: must be <= 50 m");
  Expect(Run(Case(dir, [](json& j) { j["road"]["terms"] = 100000000; })), 2,
         "road.terms: must be <= 32768");
  Expect(Run(Case(dir, [](json& j) { j["road"]["terms"] = 130000000; })), 2,
         "road.terms: must be <= 32768");
  Expect(Run(Case(dir,
                  [](json& j) {
                    j["road"]["n_max"] = 50.0;
                    j["road"]["period"] = 2000.0;
                  })),
         2, "road.n_max: n_max x period = 100000 terms, must be <= 32768");
}

TEST_CASE("a JSON tree nested 100 000 levels deep is refused while it is read", "[cli]") {
  testutil::TempDir dir;
  const std::string deep = std::string(100000, '[') + std::string(100000, ']');
  std::ofstream(dir.File("deep.json")) << deep;
  Expect(Run(Exe() + " simulate " + dir.File("deep.json")), 2, "nested deeper than 64 levels");
  std::ofstream(dir.File("study.json"))
      << "{\"name\": \"x\", \"base\": \"" << Paper()
      << "\", \"grid\": {\"road_classes\": [\"C\"], \"speeds_kmh\": [100]}, "
         "\"samples_per_cell\": 2, \"deep\": "
      << deep << "}";
  Expect(Run(Exe() + " study run " + dir.File("study.json") + " --db " + dir.File("x.sqlite")), 2,
         "deep[0][0]");
  CHECK_FALSE(Exists(dir.File("x.sqlite")));
}

TEST_CASE("numbers beyond a double, duplicate keys, huge files: refused with the field", "[cli]") {
  testutil::TempDir dir;
  std::ifstream in(Paper());
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto with = [&](const std::string& from, const std::string& to) {
    std::string t = text;
    t.replace(t.find(from), from.size(), to);
    std::ofstream(dir.File("edited.json")) << t;
    return Run(Exe() + " simulate " + dir.File("edited.json"));
  };
  Expect(with("\"D_x\": 2.41e9", "\"D_x\": 1e999"), 2,
         "deck.D_x: the number 1e999 does not fit a double");
  Expect(with("\"k_tyre\": 2.0e6", "\"k_tyre\": -1e999"), 2,
         "vehicle.axles[0].k_tyre: the number -1e999 does not fit a double");
  Expect(with("\"nu_xy\": 0.3", "\"nu_xy\": 0.3, \"nu_xy\": 0.2"), 2,
         "deck.nu_xy: the key is given twice in one object");
  Expect(with("\"spans\": [24.0, 30.0, 24.0]", "\"spans\": [24.0, 1e999, 24.0]"), 2,
         "deck.spans[1]: the number 1e999");
  Expect(Run(Exe() + " simulate /dev/zero"), 2,
         "/dev/zero: is a character device, not a regular file");
  Expect(Run(Exe() + " modes " + dir.File("none.json")), 2, "cannot open file");
}

TEST_CASE("a run that cannot mean anything is refused, a legitimate one is not", "[cli]") {
  testutil::TempDir dir;
  Expect(Run(Case(dir, [](json& j) { j["solver"]["dt"] = 1e-300; })), 2,
         "solver.dt: must be >= 1e-06 s");
  Expect(Run(Exe() + " simulate " + Paper() + " --speed 1e-300"), 2, "time steps, must be <=");
  Expect(Run(Case(dir, [](json& j) { j["solver"]["static_step"] = 1e308; })), 2,
         "solver.static_step: must be <= 1 m");
  Expect(Run(Case(dir, [](json& j) { j["vehicle"]["body"]["mass"] = 1e308; })), 2,
         "vehicle.body.mass: must be <= 1e+06 kg");
  Expect(Run(Case(dir, [](json& j) { j["vehicle"]["gravity"] = 1e308; })), 2,
         "vehicle.gravity: must be <= 100 m/s^2");
  Expect(Run(Case(dir, [](json& j) { j["contact"]["patch_length"] = 1e308; })), 2,
         "contact.patch_length: must be <= 1 m");
  Expect(Run(Exe() + " simulate " + Paper() + " --speed 100000"), 2,
         "must be <= 400 km/h (beyond any road vehicle)");
  Expect(Run(Exe() + " simulate " + Paper() + " --dt 0.05"), 2,
         "steps per period of the highest kept deck mode");
  // Legal but suspicious: run, with a warning that says why.
  const auto coarse = Run(Exe() + " simulate " + Paper() + " --dt 0.005");
  CHECK(coarse.exit_code == 0);
  CHECK_THAT(coarse.out, Catch::Contains("warning: solver.dt: 0.005 s is only"));
  // A point 1 cm from the entrance support deflects little, legitimately: it is no divergence.
  // (Its default moment_x there is within the static basis's error at the end support, where
  // moment_x is zero: warned about on stderr, case_runner.cpp.)
  const auto near = Run("(" +
                        Case(dir,
                             [](json& j) {
                               j["points"] = {{{"label", "near"}, {"x", 0.01}, {"y", 6.0}}};
                               j["road"] = {{"A_r", 0}};
                             }) +
                        " --json 2>/dev/null)");
  REQUIRE(near.exit_code == 0);
  const json r = json::parse(near.std_out);
  CHECK(r["ok"] == true);
  CHECK(r["points"][0]["daf"].get<double>() == Approx(1.0).margin(0.1));
  CHECK(r["points"][0]["w_sta_max_abs"].get<double>() > 0);
}

TEST_CASE("sizes without bounds are refused in seconds, not run for days", "[cli]") {
  testutil::TempDir dir;
  const double t = Seconds([&] {
    Expect(Run(Case(dir, [](json& j) { j["deck"]["spans"] = std::vector<double>(100, 24.0); })), 2,
           "deck.spans: must be <= 20 spans");
    Expect(Run(Case(dir, [](json& j) { j["deck"]["basis"]["transverse_terms"] = 2000; })), 2,
           "deck.basis.transverse_terms: must be <= 40");
    Expect(Run(Case(dir,
                    [](json& j) {
                      j["deck"]["basis"] = {
                          {"beam_modes", 200}, {"transverse_terms", 40}, {"elements_per_span", 40}};
                    })),
           2, "beam_modes x transverse_terms = 8000 must be <= 1500");
    Expect(Run(Case(dir, [](json& j) { j["deck"]["basis"]["elements_per_span"] = 401; })), 2,
           "deck.basis.elements_per_span: must be <= 400");
    Expect(Run(Case(dir,
                    [](json& j) {
                      j["deck"]["basis"].erase("static_transverse_terms");
                      j["deck"]["basis"]["static_elements_across"] = 100000;
                    })),
           2, "deck.basis.static_elements_across: must be <= 200");
    // A run-up rule with a stated approach would be ignored: refused; a rule out of range too.
    Expect(Run(Case(dir,
                    [](json& j) {
                      j["solver"]["run_up"] = {{"decay", 0.01}};
                    })),
           2, "solver.run_up: sets the rule of an \"auto\" approach");
    Expect(Run(Case(dir,
                    [](json& j) {
                      j["solver"]["approach"] = "auto";
                      j["solver"]["run_up"] = {{"decay", 2.0}};
                    })),
           2, "solver.run_up.decay: must be in [1e-9, 0.5]");
    Expect(Run(Case(dir,
                    [](json& j) {
                      j["solver"]["approach"] = "auto";
                      j["solver"]["run_up"] = {{"modes", "some"}};
                    })),
           2, "solver.run_up.modes: must be \"excited\" or \"all\"");
    // Both ways of choosing the static basis at once: refused, naming both.
    Expect(Run(Case(dir, [](json& j) { j["deck"]["basis"]["static_elements_across"] = 40; })), 2,
           "basis.static_elements_across: 40 and basis.static_transverse_terms: 20 both choose");
    Expect(Run(Exe() + " simulate " + Paper() + " --dt 1e-9"), 2, "solver.dt: must be >= 1e-06 s");
    Expect(Run(Exe() + " simulate " + Paper() + " --speed 0.001"), 2, "must be <= 4e+06");
  });
  CHECK(t < 20.0);
  // 10^6 points make a 40 MB file: refused by its size before it is parsed; 5000 by their count.
  auto points = [](int n) {
    json many = json::array();
    for (int i = 0; i < n; ++i) many.push_back({{"label", Label("p", i)}, {"x", 1.0}, {"y", 1.0}});
    return many;
  };
  Expect(Run(Case(dir, [&](json& j) { j["points"] = points(1000000); })), 2,
         "is larger than 16 MiB");
  Expect(Run(Case(dir, [&](json& j) { j["points"] = points(5000); })), 2,
         "points: 5000 points, must be <= 1000");
  // At the bound, labels must still be checked for duplicates fast (a hash set).
  bridgemc::CaseConfig c = bridgemc::LoadCaseConfig(Paper());
  c.points.clear();
  for (int i = 0; i < bridgemc::limits::kMaxPoints; ++i)
    c.points.push_back({Label("p", i), 10.0, 1.0 + (i % 10)});
  c.points.back().label = "p0";
  std::string why;
  CHECK_FALSE(c.IsValid(&why));
  CHECK_THAT(why, Catch::Contains("\"p0\" is used twice"));
}

TEST_CASE("command-line values that were silently taken are refused or warned about", "[cli]") {
  testutil::TempDir dir;
  Expect(Run(Exe() + " simulate " + Paper() + " --seed -1"), 2,
         "--seed: must be an integer from 0 to 18446744073709551615");
  Expect(Run(Exe() + " simulate " + Paper() + " --seed 18446744073709551616"), 2, "--seed");
  Expect(Run(Exe() + " simulate " + Paper() + " --road-class \"\""), 2,
         "--road-class: must be one of A..H");
  Expect(Run(Case(dir, [](json& j) { j["points"] = json::array(); })), 2,
         "points: must hold at least one point");
  Expect(Run(Case(dir, [](json& j) { j["load_paths"] = json::array(); })), 2,
         "load_paths: must hold at least one path");
  Expect(Run(Exe() + " bench --threads 100000"), 2, "--threads: must be <= 1024");
  // --history to a path that cannot be written: refused before the run, not after it, as a file
  // that cannot be written (exit 3, study/output_file.hpp invariant 3).
  const auto r = Run(Exe() + " simulate " + Paper() + " --history " + dir.File("no/such/h.csv"));
  Expect(r, 3, "--history: cannot write");
  CHECK_THAT(r.out, !Catch::Contains("max DAF"));
}

TEST_CASE("an invalid study writes nothing, whatever part of it is invalid", "[study][cli]") {
  testutil::TempDir dir;
  const std::string db = dir.File("x.sqlite");
  auto refused = [&](const std::function<void(json&)>& edit, const std::string& message) {
    const auto r = Run(Exe() + " study run " + Study(dir, edit) + " --db " + db);
    Expect(r, 2, message);
    CHECK_FALSE(Exists(db));
    CHECK_FALSE(Exists(db + ".creating"));
  };
  refused([](json& j) { j["grid"]["vehicle_masses_kg"] = {1e308}; },
          "grid.vehicle_masses_kg[0]: must be <= 1e+06 kg");
  refused([](json& j) { j["samples_per_cell"] = 2000000000; },
          "samples_per_cell: must be <= 1e+07");
  refused(
      [](json& j) {
        j["grid"].erase("road_classes");
        j["grid"]["A_r"] = {1e-4};
        j["roughness"] = "log_uniform";
      },
      "roughness: log_uniform draws A_r within an ISO class");
  refused(
      [](json& j) {
        j["grid"]["speeds_kmh"] = {100, 1e-300};
      },
      "grid.speeds_kmh[1]: 1e-300 km/h");
  refused(
      [](json& j) {
        j["grid"]["vehicle_masses_kg"] = {24800, 0.01};
      },
      "grid.vehicle_masses_kg[1]: gives an invalid vehicle: vehicle.body.mass: must be >= 1 kg");
  // Legal but suspicious: a 1 kg body on the truck's springs bounces at ~380 Hz; the study runs,
  // and the warning names the grid value that causes it.
  const auto light =
      Run(Exe() + " study run " +
          Study(dir,
                [](json& j) {
                  j["grid"]["vehicle_masses_kg"] = {24800, 1.0};
                  j["base_overrides"] = {{"vehicle", {{"scale_inertia_with_mass", false}}}};
                }) +
          " --db " + dir.File("light.sqlite"));
  Expect(light, 0, "warning: grid.vehicle_masses_kg[1]: solver.dt: 0.001 s is only");
  refused(
      [](json& j) {
        j["base_overrides"] = {{"solver", {{"dt", 0.04}}}};
      },
      "steps per period of the highest kept deck mode");
}

TEST_CASE("a lock that cannot be created is a file error, not another runner", "[study][cli]") {
  testutil::TempDir dir;
  const std::string study = Study(dir, [](json&) {});
  Expect(Run(Exe() + " study run " + study + " --db " + dir.File("missing/x.sqlite")), 3,
         "cannot create the lock file");
  Expect(Run(Exe() + " study run " + study + " --db " + dir.File(std::string(300, 'a'))), 3,
         "File name too long");
  if (geteuid() != 0) {  // root writes into a read-only folder anyway
    std::filesystem::create_directories(dir.File("ro"));
    chmod(dir.File("ro").c_str(), 0555);
    Expect(Run(Exe() + " study run " + study + " --db " + dir.File("ro/x.sqlite")), 3,
           "cannot create the lock file");
  }
}

TEST_CASE("a lock that is a symbolic link is refused and its target untouched", "[study][cli]") {
  testutil::TempDir dir;
  std::ofstream(dir.File("precious.txt")) << "somebody's data";
  std::filesystem::create_symlink(dir.File("precious.txt"), dir.File("s.sqlite.lock"));
  Expect(Run(Exe() + " study run " + Study(dir, [](json&) {}) + " --db " + dir.File("s.sqlite")), 3,
         "is a symbolic link; bridgemc does not follow it");
  std::ifstream in(dir.File("precious.txt"));
  std::string content;
  std::getline(in, content);
  CHECK(content == "somebody's data");
  CHECK_FALSE(Exists(dir.File("s.sqlite")));
}

TEST_CASE("a study reached through a symbolic link is the same study, locked once",
          "[study][cli]") {
  testutil::TempDir dir;
  const std::string real = dir.File("real.sqlite"), alias = dir.File("alias.sqlite");
  json big;
  const std::string study = Study(
      dir, [](json& j) { j["samples_per_cell"] = 4000; }, "big.json");
  const std::string small = Study(
      dir, [](json&) {}, "small.json");
  std::filesystem::create_symlink(real, alias);
  // A run through the link works on its target; the link stays a link.
  REQUIRE(Run(Exe() + " study run " + small + " --db " + alias).exit_code == 0);
  CHECK(std::filesystem::is_symlink(alias));
  CHECK(std::filesystem::is_regular_file(real));
  CHECK(Run(Exe() + " study verify --db " + alias).exit_code == 0);
  // While a long run holds the real path, neither a run through the link (--replace) nor a
  // resume through it may touch the study.
  const pid_t pid =
      testutil::Spawn({"study", "run", study, "--db", real, "--replace"}, dir.File("log.txt"));
  bool running = false;
  for (int i = 0; i < 200 && !running; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    running = bridgemc::study::RunLock::IsHeld(real) && Exists(real);
  }
  REQUIRE(running);
  Expect(Run(Exe() + " study run " + small + " --db " + alias + " --replace"), 4,
         "is being run already");
  Expect(Run(Exe() + " study resume --db " + alias), 4, "is being run already");
  CHECK(Exists(real));
  kill(pid, SIGTERM);
  CHECK(testutil::Wait(pid) == 130);
  CHECK(Run(Exe() + " study verify --db " + real).exit_code == 0);
}

TEST_CASE("a study file removed while it runs is reported, not called complete", "[study][cli]") {
  testutil::TempDir dir;
  const std::string db = dir.File("gone.sqlite");
  const std::string study = Study(dir, [](json& j) { j["samples_per_cell"] = 6000; });
  const pid_t pid = testutil::Spawn({"study", "run", study, "--db", db}, dir.File("log.txt"));
  // Running: samples committed (the file exists from its creation on, before the run starts).
  bool running = false;
  for (int i = 0; i < 200 && !running; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    try {
      running = bridgemc::study::RunLock::IsHeld(db) && Exists(db) &&
                bridgemc::storage::StudyStore::Open(db, true)->reader().SamplesDone() > 0;
    } catch (const bridgemc::storage::SqliteError&) {
    }
  }
  REQUIRE(running);
  std::filesystem::remove(db);
  CHECK(testutil::Wait(pid) == 3);
  std::ifstream in(dir.File("log.txt"));
  const std::string log((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  CHECK_THAT(log, Catch::Contains("was removed or replaced while this run had it open"));
}

TEST_CASE("edited or damaged study files are exit 3 with what is wrong, never a crash",
          "[study][cli]") {
  testutil::TempDir dir;
  const std::string db = hostile::CompleteStudy(dir, "e.sqlite");
  auto edited = [&](const std::string& sql) {
    const std::string f = dir.File("f.sqlite");
    std::filesystem::copy_file(db, f, std::filesystem::copy_options::overwrite_existing);
    bridgemc::storage::Database d(f, bridgemc::storage::Database::Mode::kReadWrite);
    d.Exec("PRAGMA foreign_keys = OFF");
    d.Exec(sql);
    d.Exec("UPDATE studies SET state = 'interrupted'");
    return f;
  };
  struct Edit {
    std::string sql, message;
  } edits[] = {
      {"DELETE FROM cells WHERE cell_index = 1", "is not the sum of the cells' budgets"},
      {"DELETE FROM cells WHERE cell_index = 0; UPDATE studies SET samples_budget = 4",
       "cells.cell_index must number them 0..0"},
      {"UPDATE samples SET sample_index = -1 WHERE id = 3", "a sample index outside 0..3"},
      {"UPDATE samples SET sample_index = 99 WHERE id = 3", "a sample index outside 0..3"},
      {"UPDATE studies SET config_json = '{bad'", "its stored configuration is damaged"},
      {"UPDATE sample_results SET daf_2 = NULL, dyn_max_2 = NULL, dyn_min_2 = NULL, sta_max_2 = "
       "NULL, sta_min_2 = NULL WHERE sample_id = 2",
       "has 57 effects' results, not 58"},
      {"DELETE FROM sample_results WHERE sample_id = 2", "has 0 effects' results, not 58"},
      {"ALTER TABLE sample_results RENAME COLUMN sta_min_57 TO sta_min_99",
       "sample_results lacks the columns of 58 effects"},
      {"ALTER TABLE sample_results ADD COLUMN note TEXT", "sample_results has 293 columns"},
      {"PRAGMA ignore_check_constraints = ON; UPDATE effects SET kind = 'torque' WHERE "
       "effect_index = 40",
       "not a kind"},
      {"UPDATE cells SET n_used = 2 WHERE cell_index = 0", "n_used must be set exactly when"},
      {"DROP VIEW daf_stats", "it lacks the view \"daf_stats\""},
      {"INSERT INTO studies (name, config_json, master_seed, program_version, state, "
       "samples_budget, created_at, config_digest) SELECT name, config_json, master_seed, "
       "program_version, state, samples_budget, created_at, config_digest FROM studies",
       "it holds 2 studies, not one"},
  };
  for (const Edit& e : edits) {
    INFO(e.sql);
    const std::string f = edited(e.sql);
    Expect(Run(Exe() + " study resume --db " + f), 3, e.message);
    const auto v = Run(Exe() + " study verify --db " + f);
    Expect(v, 3, e.message);
    CHECK(Run(Exe() + " study report --db " + f).exit_code != 1);
  }
}

TEST_CASE("study verify recomputes everything and finds a flipped bit", "[study][cli]") {
  testutil::TempDir dir;
  const std::string db = dir.File("v.sqlite");
  REQUIRE(Run(Exe() + " study run " + Study(dir, [](json&) {}) + " --db " + db).exit_code == 0);
  const auto ok = Run(Exe() + " study verify --db " + db);
  Expect(ok, 0, "statistics recomputed from the samples: identical to the last bit");
  // A bit flipped in the statistics page: the file is valid SQLite, the numbers are wrong.
  double p95 = 0;
  {
    auto store = bridgemc::storage::StudyStore::Open(db, true);
    auto s = store->Query("SELECT p95 FROM cell_point_stats LIMIT 1 OFFSET 7");
    REQUIRE(s.Step());
    p95 = s.Double(0);
  }
  REQUIRE(hostile::FlipStoredBit(db, p95));
  Expect(Run(Exe() + " study verify --db " + db), 3, "differ from those its samples give");
  // A result edited by hand: its DAF is no longer the rule applied to its extremes, for a
  // deflection and for a moment (a different rule).
  for (const char* kind : {"deflection", "section_moment"}) {
    std::string daf;  // the column of the first effect of the kind
    {
      bridgemc::storage::Database d(db, bridgemc::storage::Database::Mode::kReadWrite);
      const auto index = d.QueryInt(
          std::string("SELECT MIN(effect_index) FROM effects WHERE kind = '") + kind + "'");
      REQUIRE(index);
      daf = "daf_" + std::to_string(*index);
      d.Exec("UPDATE sample_results SET " + daf + " = " + daf + " * 1.0000001 WHERE sample_id = 2");
    }
    INFO(kind);
    Expect(Run(Exe() + " study verify --db " + db), 3,
           "whose DAF is not the DAF rule applied to the stored extremes");
    bridgemc::storage::Database d(db, bridgemc::storage::Database::Mode::kReadWrite);
    d.Exec("UPDATE sample_results SET " + daf + " = " + daf + " / 1.0000001 WHERE sample_id = 2");
  }
  // An extreme stored as text where a number belongs: not a finite REAL.
  {
    bridgemc::storage::Database d(db, bridgemc::storage::Database::Mode::kReadWrite);
    d.Exec("UPDATE sample_results SET dyn_min_4 = 'large' WHERE sample_id = 3");
  }
  Expect(Run(Exe() + " study verify --db " + db), 3, "1 results that are not finite numbers");
}

TEST_CASE("a file that is not a study is exit 3 in every command", "[study][cli]") {
  testutil::TempDir dir;
  std::ofstream(dir.File("notes.sqlite")) << "somebody's notes, not a database";
  const std::string db = " --db " + dir.File("notes.sqlite");
  const std::string study = Study(dir, [](json&) {});
  for (const std::string& cmd :
       {"study run " + study + db, "study run " + study + db + " --replace", "study resume" + db,
        "study status" + db, "study report" + db, "study verify" + db}) {
    INFO(cmd);
    CHECK(Run(Exe() + " " + cmd).exit_code == 3);
  }
  CHECK(std::filesystem::file_size(dir.File("notes.sqlite")) > 0);
}

TEST_CASE("a malformed record cannot reach the file", "[study]") {
  testutil::TempDir dir;
  const json s = studytest::Study(4);
  const auto config = bridgemc::study::ParseStudyConfig(s);
  auto store = bridgemc::storage::StudyStore::Create(
      dir.File("m.sqlite"), bridgemc::study::DescribeNewStudy(config, s.dump()));
  bridgemc::storage::SampleRecord r;
  r.cell_index = 7;  // there is one cell
  CHECK_THROWS_AS(store->writer().CommitBatch({r}, {}), bridgemc::storage::SqliteError);
  r.cell_index = 0;
  r.sample_index = 1;
  r.daf = {1.0};  // 58 effects
  r.dyn_max = r.dyn_min = r.sta_max = r.sta_min = {1.0};
  CHECK_THROWS_AS(store->writer().CommitBatch({r}, {}), bridgemc::storage::SqliteError);
  CHECK(store->reader().SamplesDone() == 0);
}

TEST_CASE("the samples a run reports are the samples status counts", "[study][cli]") {
  testutil::TempDir dir;
  const std::string db = dir.File("stop.sqlite");
  const auto r = Run(
      Exe() + " study run " +
      Study(dir,
            [](json& j) {
              j["grid"]["road_classes"] = {"A", "B"};
              j["samples_per_cell"] = 200;
              j["stopping"] = {{"ci95_half_width", 0.05}, {"min_samples", 8}, {"check_every", 4}};
            }) +
      " --db " + db + " --threads 2");
  REQUIRE(r.exit_code == 0);
  const json status = json::parse(Run(Exe() + " study status --json --db " + db).std_out);
  CHECK(status["cells_stopped"].get<long>() >= 1);
  CHECK_THAT(r.out, Catch::Contains(
                        "study complete: " + std::to_string(status["samples_done"].get<long>()) +
                        " samples stored"));
}

// The sweep: every numeric value of the paper's case replaced by each hostile value, read in
// process. Each must be refused with a message that names the field, or run to a finite DAF, or
// fail with its reason; nothing may crash, hang or come back as DAF 0.
TEST_CASE("every numeric field of a case at -1, 0, 1e308, 1e-300, 1e999 and a string",
          "[hostile]") {
  const json paper = testutil::PaperJson();
  std::vector<std::pair<json::json_pointer, std::string>> fields;
  std::function<void(const json&, const json::json_pointer&, const std::string&)> walk =
      [&](const json& j, const json::json_pointer& at, const std::string& name) {
        if (j.is_object()) {
          for (auto it = j.begin(); it != j.end(); ++it) walk(it.value(), at / it.key(), it.key());
        } else if (j.is_array()) {
          for (std::size_t i = 0; i < j.size(); ++i) walk(j[i], at / i, name);
        } else if (j.is_number()) {
          fields.emplace_back(at, name);
        }
      };
  walk(paper, json::json_pointer(), "");
  const char* values[] = {"-1", "0", "1e308", "1e-300", "1e999", "\"x\""};
  long tried = 0, refused = 0, ran = 0, failed = 0;
  for (const auto& [at, name] : fields) {
    for (const char* v : values) {
      ++tried;
      json j = paper;
      j[at] = "@@VALUE@@";
      std::string text = j.dump();
      text.replace(text.find("\"@@VALUE@@\""), 11, v);
      INFO(at.to_string() << " = " << v);
      try {
        bridgemc::CaseConfig c =
            bridgemc::ReadCaseConfig(bridgemc::ParseJsonText(text, "sweep.json"));
        bridgemc::CaseRunner runner(c);
        (void)runner.CheckSpeed(c.run.speed_kmh, c.road.EffectiveAr() > 0, "run.speed_kmh");
        const auto crossing = runner.MakeCrossingFor(0, c.load_paths[c.run.load_case - 1].y);
        bridgemc::RunWorkspace ws;
        const auto road = bridgemc::DrawRoadSample(c.road, runner.terms(), c.road.EffectiveAr(),
                                                   bridgemc::SampleRandom(1, 0, 0));
        const bridgemc::RunSummary s = runner.Run(*crossing, c.run.speed_kmh, road, &ws);
        if (s.ok) {
          ++ran;
          for (const auto& p : s.points) {
            CHECK(std::isfinite(p.daf));
            CHECK(p.daf > 0);
          }
        } else {
          ++failed;
          CHECK_FALSE(s.error.empty());
        }
      } catch (const bridgemc::ConfigError& e) {
        ++refused;
        // The message names the field: its key, or (for a whole-array value) its parent's.
        const std::string msg = e.what();
        const bool named = msg.find(name) != std::string::npos ||
                           msg.find(at.parent_pointer().back()) != std::string::npos;
        if (!named) FAIL_CHECK(msg);
      }
    }
  }
  std::printf(
      "hostile sweep: %ld inputs, %ld refused with the field named, %ld ran, %ld failed "
      "with a reason\n",
      tried, refused, ran, failed);
  CHECK(tried == refused + ran + failed);
}

TEST_CASE("the README's table of limits is limits.hpp", "[unit]") {
  std::ifstream h(testutil::Source("engine/include/bridgemc/limits.hpp")),
      r(testutil::Source("README.md"));
  const std::string header((std::istreambuf_iterator<char>(h)), std::istreambuf_iterator<char>());
  std::vector<std::string> rows;
  for (std::string line; std::getline(r, line);) {
    if (line.rfind("| ", 0) == 0 && line.find("`k") != std::string::npos) rows.push_back(line);
  }
  REQUIRE(rows.size() > 20);
  const std::regex constant(R"((k[A-Z][A-Za-z]+) = ([^,;]+))");
  int checked = 0;
  for (auto it = std::sregex_iterator(header.begin(), header.end(), constant);
       it != std::sregex_iterator(); ++it) {
    const std::string name = (*it)[1], value = (*it)[2];
    INFO(name << " = " << value);
    const auto row = std::find_if(rows.begin(), rows.end(), [&](const std::string& l) {
      return l.find("`" + name + "`") != std::string::npos;
    });
    REQUIRE(row != rows.end());
    std::string expected;
    if (name == "kMaxJsonBytes") {
      expected = "16 MiB";
    } else if (name == "kMaxMemoryBytes") {
      expected = "8 GiB";
    } else {
      char buf[32];
      std::snprintf(buf, sizeof buf, "%g", std::stod(value));
      expected = buf;
    }
    CHECK_THAT(*row, Catch::Contains(expected));
    ++checked;
  }
  CHECK(checked > 60);
}

// The same sweep over a study's own numbers: each hostile value is refused naming its field, or
// the study plans (its engine builds) without a crash.
TEST_CASE("every numeric field of a study at -1, 0, 1e308, 1e-300, 1e999 and a string", "[unit]") {
  json study;
  study["name"] = "sweep";
  study["base"] = testutil::PaperJson();
  study["grid"] = {{"road_classes", {"C"}},
                   {"speeds_kmh", {80, 100}},
                   {"load_cases", {1, 3}},
                   {"vehicle_masses_kg", {24800}}};
  study["samples_per_cell"] = 8;
  study["master_seed"] = 3;
  study["stopping"] = {{"ci95_half_width", 0.02}, {"min_samples", 4}, {"check_every", 2}};
  study["writer"] = {{"batch_samples", 8}, {"batch_seconds", 0.5}};
  std::vector<json::json_pointer> fields = {json::json_pointer("/grid/speeds_kmh/1"),
                                            json::json_pointer("/grid/load_cases/0"),
                                            json::json_pointer("/grid/vehicle_masses_kg/0"),
                                            json::json_pointer("/samples_per_cell"),
                                            json::json_pointer("/master_seed"),
                                            json::json_pointer("/stopping/ci95_half_width"),
                                            json::json_pointer("/stopping/min_samples"),
                                            json::json_pointer("/stopping/check_every"),
                                            json::json_pointer("/writer/batch_samples"),
                                            json::json_pointer("/writer/batch_seconds")};
  const char* values[] = {"-1", "0", "1e308", "1e-300", "1e999", "\"x\""};
  long tried = 0, refused = 0, planned = 0;
  for (const auto& at : fields) {
    for (const char* v : values) {
      ++tried;
      json j = study;
      j[at] = "@@VALUE@@";
      std::string text = j.dump();
      text.replace(text.find("\"@@VALUE@@\""), 11, v);
      INFO(at.to_string() << " = " << v);
      try {
        const auto config = bridgemc::study::ParseStudyConfig(
            bridgemc::study::ResolveStudyJson(bridgemc::ParseJsonText(text, "s.json"), "."));
        const bridgemc::study::StudyPlan plan(config);
        CHECK(plan.cells().size() == 4);
        ++planned;
      } catch (const bridgemc::ConfigError& e) {
        ++refused;
        const std::string key =
            at.back() == "0" || at.back() == "1" ? at.parent_pointer().back() : at.back();
        if (std::string(e.what()).find(key) == std::string::npos) FAIL_CHECK(e.what());
      }
    }
  }
  std::printf("hostile study sweep: %ld inputs, %ld refused with the field named, %ld planned\n",
              tried, refused, planned);
  CHECK(tried == refused + planned);
}

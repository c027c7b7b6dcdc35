// A study on MPI (cluster_runner.hpp), run as a user runs it: `mpirun -np N bridgemc study run`.
// Its file must hold what a one-process run of the study holds, bit for bit, whatever the ranks,
// threads and batches; a rank killed, or mpirun interrupted, leaves every committed sample
// intact and `study resume` on any number of ranks completes it to the same bits; a worker that
// sends what it must not cannot corrupt the file. Label "mpi"; built when CMake found MPI.
#if BRIDGEMC_HAVE_MPI

#include <signal.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include "study_helpers.hpp"
#include "test_util.hpp"

namespace {

using testutil::Exe;
using testutil::Run;

// mpirun's options for a test: more ranks than cores, as root in a CI container, and no
// cross-memory attach (a container may forbid ptrace; the copy-in/copy-out path is the same
// protocol).
std::vector<std::string> MpirunArgs(int ranks) {
  std::vector<std::string> a = {"--oversubscribe", "--mca", "btl_vader_single_copy_mechanism",
                                "none"};
  if (geteuid() == 0) a.push_back("--allow-run-as-root");
  a.push_back("-np");
  a.push_back(std::to_string(ranks));
  return a;
}

std::string Mpirun(int ranks, const std::string& rest) {
  std::string cmd = "mpirun";
  for (const auto& a : MpirunArgs(ranks)) cmd += " " + a;
  return cmd + " " + rest;
}

// Every number the file stores for its samples and statistics, keyed, with 17 significant
// digits (which give a double back exactly); timings and dates left out. Equal dumps: equal
// bits.
std::string Dump(const std::string& db) {
  const std::string sql =
      "SELECT c.cell_index, s.sample_index, printf('%!.17g', s.A_r), s.status, s.error, "
      "s.lift_off_steps, printf('%!.17g %!.17g', s.max_contact_N, s.w_max_abs_deck), s.steps "
      "FROM samples s JOIN cells c ON c.id = s.cell_id ORDER BY 1, 2; "
      "SELECT c.cell_index, s.sample_index, e.effect_id, printf('%!.17g %!.17g %!.17g %!.17g "
      "%!.17g', e.daf, e.dyn_max, e.dyn_min, e.sta_max, e.sta_min) FROM sample_effects e JOIN "
      "samples s ON s.id = e.sample_id JOIN cells c ON c.id = s.cell_id ORDER BY 1, 2, 3; "
      "SELECT c.cell_index, s.sample_index, p.point_id, printf('%!.17g %!.17g %!.17g', p.daf, "
      "p.w_dyn_max_abs, p.w_sta_max_abs) FROM sample_points p JOIN samples s ON s.id = "
      "p.sample_id JOIN cells c ON c.id = s.cell_id ORDER BY 1, 2, 3; "
      "SELECT c.cell_index, s.sample_index, v.parameter_id, printf('%!.17g', v.value) FROM "
      "sample_parameters v JOIN samples s ON s.id = v.sample_id JOIN cells c ON c.id = "
      "s.cell_id ORDER BY 1, 2, 3; "
      "SELECT cell_index, state, n_used FROM cells ORDER BY 1; "
      "SELECT cell_index, effect_index, n, printf('%!.17g %!.17g %!.17g %!.17g %!.17g %!.17g "
      "%!.17g %!.17g %!.17g %!.17g %!.17g %!.17g %!.17g %!.17g %!.17g %!.17g', mean, std, "
      "ci95_low, ci95_high, p50, p90, p95, p99, max, p95_ci_low, p95_ci_high, p95_upper95, "
      "gumbel_loc, gumbel_scale, gumbel_ad, gumbel_p999) FROM daf_stats ORDER BY 1, 2;";
  const auto r = Run("sqlite3 -batch " + db + " \"" + sql + "\"");
  REQUIRE(r.exit_code == 0);
  return r.out;
}

std::string State(const std::string& db) {
  return Run("sqlite3 -batch " + db + " \"SELECT state FROM studies\"").out;
}

long Samples(const std::string& db) {
  const auto r = Run("sqlite3 -batch " + db + " \"SELECT COUNT(*) FROM samples\" 2>/dev/null");
  return r.exit_code == 0 ? std::atol(r.out.c_str()) : 0;
}

// The processes mpirun started (its children), and rank 0 among them (the study's runner_pid).
std::vector<pid_t> Ranks(pid_t mpirun) {
  std::vector<pid_t> pids;
  for (const auto& e : std::filesystem::directory_iterator("/proc")) {
    const std::string name = e.path().filename();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream stat(e.path() / "stat");
    std::string line;
    std::getline(stat, line);
    const auto close = line.rfind(')');
    if (close == std::string::npos) continue;
    std::istringstream rest(line.substr(close + 2));
    char state;
    pid_t ppid;
    rest >> state >> ppid;
    if (ppid == mpirun && state != 'Z') pids.push_back(std::stoi(name));
  }
  return pids;
}

// After mpirun ended a job with SIGTERM to every rank and SIGKILL one second later (Open MPI's
// default odls_base_sigkill_timeout): rank 0 commits and marks the study interrupted first.
// Its writer's last commit carries the mark (one fsync, synchronous = FULL), which on a busy disk
// can miss that second (seen under ctest -j2 while the mark was a second fsync, and with a dd
// writing beside it since): the file then says "running" with nobody holding its lock, which
// status shows as stale and resume takes up as it takes up "interrupted". Either is a file that
// lost nothing; "complete" or any other state is not.
bool EndedAsInterrupted(const std::string& db) {
  const std::string state = State(db);
  if (state == "interrupted\n")
    return Run("sqlite3 -batch " + db + " \"SELECT last_error FROM studies\"")
               .out.find("stopped by signal 15") != std::string::npos;
  return state == "running\n" &&
         Run(Exe() + " study status --db " + db).out.find("stale") != std::string::npos;
}

pid_t RunnerPid(const std::string& db) {
  return std::atoi(Run("sqlite3 -batch " + db + " \"SELECT runner_pid FROM studies\"").out.c_str());
}

// Waits until the file holds at least `n` samples (or 60 s).
void AwaitSamples(const std::string& db, long n) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (Samples(db) < n && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  REQUIRE(Samples(db) >= n);
}

// The study the fault tests kill: long enough on three oversubscribed ranks to be caught
// mid-run (~4 s), small enough for CI.
nlohmann::json LongStudy() { return studytest::Study(400, {"A", "C"}, {60, 100, 140}); }

std::vector<std::string> StudyRun(const std::string& study, const std::string& db,
                                  const std::vector<std::string>& extra = {}) {
  std::vector<std::string> a = {Exe(), "study", "run", study, "--db", db};
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

pid_t SpawnMpirun(int ranks, const std::vector<std::string>& command, const std::string& log) {
  std::vector<std::string> a = MpirunArgs(ranks);
  a.insert(a.end(), command.begin(), command.end());
  return testutil::SpawnProgram("mpirun", a, log);
}

// The long study written into `dir` and run on one process (its dump: the reference), then
// started on 3 ranks in the background; returns once that file holds 300 samples.
struct Started {
  std::string json, db, reference;
  pid_t mpirun = -1;
};
Started StartLongStudy(const testutil::TempDir& dir) {
  Started s;
  s.json = dir.File("long.json");
  testutil::WriteJson(s.json, LongStudy());
  const std::string one = dir.File("one.sqlite");
  REQUIRE(Run(Exe() + " study run " + s.json + " --db " + one + " --threads 2").exit_code == 0);
  s.reference = Dump(one);
  s.db = dir.File("on_ranks.sqlite");
  s.mpirun = SpawnMpirun(3, StudyRun(s.json, s.db, {"--threads", "1"}), dir.File("log"));
  AwaitSamples(s.db, 300);
  return s;
}

}  // namespace

TEST_CASE("mpi: on 2 and 3 ranks a study's file holds the bits of a one-process run", "[mpi]") {
  testutil::TempDir dir;
  // A grid with the stopping rule closing cells, and a study of drawn vehicles (their factors
  // and speeds travel in the records).
  nlohmann::json stopping = studytest::Study(48, {"A", "C"}, {80, 120});
  stopping["stopping"] = {{"ci95_half_width", 0.04}, {"min_samples", 8}, {"check_every", 4}};
  nlohmann::json drawn = studytest::Study(24, {"C"}, {100});
  drawn["grid"].erase("speeds_kmh");
  drawn["vehicle_parameters"] = {
      {"body_mass", {{"distribution", "uniform"}, {"min", 0.6}, {"max", 1.2}}},
      {"suspension_stiffness", {{"distribution", "lognormal"}, {"mean", 1.0}, {"std", 0.15}}},
      {"speed_kmh", {{"distribution", "uniform"}, {"min", 70}, {"max", 110}}}};
  for (const auto& [name, study] : {std::pair{"stopping", stopping}, std::pair{"drawn", drawn}}) {
    INFO(name);
    const std::string json = dir.File(std::string(name) + ".json");
    testutil::WriteJson(json, study);
    const std::string one = dir.File(std::string(name) + "_one.sqlite");
    REQUIRE(Run(Exe() + " study run " + json + " --db " + one + " --threads 1").exit_code == 0);
    const std::string reference = Dump(one);
    CHECK(reference.size() > 1000);
    for (const auto& [ranks, options] :
         {std::pair{3, std::string("--threads 1")},
          std::pair{2, std::string("--threads 2 --batch 5 --rank0-threads 0")}}) {
      const std::string db = dir.File(std::string(name) + "_" + std::to_string(ranks) + ".sqlite");
      const auto r =
          Run(Mpirun(ranks, Exe() + " study run " + json + " --db " + db + " " + options));
      INFO(r.out);
      REQUIRE(r.exit_code == 0);
      CHECK_THAT(r.out, Catch::Contains("on " + std::to_string(ranks) + " ranks"));
      CHECK(State(db) == "complete\n");
      CHECK(Dump(db) == reference);
    }
  }
  // The stopping rule did close cells early (else the check above would not cover it).
  CHECK_THAT(Run("sqlite3 -batch " + dir.File("stopping_one.sqlite") +
                 " \"SELECT COUNT(*) FROM cells WHERE n_used < samples_budget\"")
                 .out,
             !Catch::Equals("0\n"));
}

TEST_CASE(
    "mpi: a worker rank killed mid-run leaves every committed sample, and resume on 1 rank "
    "completes to the same bits",
    "[mpi]") {
  testutil::TempDir dir;
  const Started run = StartLongStudy(dir);
  const std::string& db = run.db;
  const pid_t mpirun = run.mpirun;
  const pid_t rank0 = RunnerPid(db);
  std::vector<pid_t> workers;
  for (pid_t p : Ranks(mpirun))
    if (p != rank0) workers.push_back(p);
  REQUIRE(workers.size() == 2);
  kill(workers[0], SIGKILL);
  CHECK(testutil::Wait(mpirun) != 0);
  const long kept = Samples(db);
  INFO("samples kept: " << kept);
  CHECK(kept >= 300);
  CHECK(kept < 2400);
  // mpirun ended rank 0 with SIGTERM: it marked the study interrupted (or lost the race).
  CHECK(EndedAsInterrupted(db));
  CHECK(Run(Exe() + " study verify --db " + db).exit_code == 0);
  const auto resumed = Run(Exe() + " study resume --db " + db + " --threads 2");
  INFO(resumed.out);
  REQUIRE(resumed.exit_code == 0);
  CHECK(Dump(db) == run.reference);
}

TEST_CASE("mpi: rank 0 killed mid-run, then resume on 2 ranks completes to the same bits",
          "[mpi]") {
  testutil::TempDir dir;
  const Started run = StartLongStudy(dir);
  const std::string& db = run.db;
  const pid_t mpirun = run.mpirun;
  kill(RunnerPid(db), SIGKILL);
  CHECK(testutil::Wait(mpirun) != 0);
  // Nobody marked it: "running" with no lock holder, which status and resume read as
  // interrupted (lifecycle.hpp).
  CHECK(State(db) == "running\n");
  CHECK_THAT(Run(Exe() + " study status --db " + db).out, Catch::Contains("stale"));
  CHECK(Run(Exe() + " study verify --db " + db).exit_code == 0);
  const auto resumed = Run(Mpirun(2, Exe() + " study resume --db " + db + " --threads 1"));
  INFO(resumed.out);
  REQUIRE(resumed.exit_code == 0);
  CHECK(Dump(db) == run.reference);
}

TEST_CASE(
    "mpi: SIGINT to mpirun marks the study interrupted, and a study begun on 1 process "
    "resumes on 3 ranks, and the other way, to the same bits",
    "[mpi]") {
  testutil::TempDir dir;
  // Begun on 3 ranks, interrupted, finished on one process.
  const Started run = StartLongStudy(dir);
  const std::string &db = run.db, &json = run.json, &reference = run.reference;
  const pid_t mpirun = run.mpirun;
  kill(mpirun, SIGINT);
  CHECK(testutil::Wait(mpirun) != 0);
  // mpirun forwarded SIGTERM to every rank (and SIGKILL a second later: rank 0's last line may
  // be cut, the file is marked first).
  CHECK(EndedAsInterrupted(db));
  REQUIRE(Run(Exe() + " study resume --db " + db + " --threads 1").exit_code == 0);
  CHECK(Dump(db) == reference);

  // Begun on one process, interrupted, finished on 3 ranks.
  const std::string db2 = dir.File("begun_alone.sqlite");
  const pid_t alone = testutil::Spawn({"study", "run", json, "--db", db2}, dir.File("log2"));
  AwaitSamples(db2, 300);
  kill(alone, SIGINT);
  CHECK(testutil::Wait(alone) == 130);
  REQUIRE(Samples(db2) < 2400);
  const auto r = Run(Mpirun(3, Exe() + " study resume --db " + db2 + " --threads 1"));
  INFO(r.out);
  REQUIRE(r.exit_code == 0);
  CHECK(Dump(db2) == reference);
}

TEST_CASE(
    "mpi: a worker that sends a duplicate, foreign, wrong-sized, NaN or garbled record, "
    "or runs another build, cannot corrupt the file",
    "[mpi]") {
  testutil::TempDir dir;
  const nlohmann::json study = studytest::Study(48, {"C"}, {80, 120});
  const std::string json = dir.File("s.json");
  testutil::WriteJson(json, study);
  const std::string one = dir.File("one.sqlite");
  REQUIRE(Run(Exe() + " study run " + json + " --db " + one).exit_code == 0);
  const std::string reference = Dump(one);
  const struct {
    const char* mode;
    const char* says;
  } cases[] = {{"duplicate", "not out at any rank"},
               {"foreign", "not out at any rank"},
               {"wrong_size", "where the study has"},
               {"bad_cell", "no such cell"},
               {"nan", "non-finite"},
               {"garbage", "rank 1"},
               {"build", "another build"}};
  for (const auto& c : cases) {
    INFO(c.mode);
    const std::string db = dir.File(std::string(c.mode) + ".sqlite");
    // Rank 0 only writes (--rank0-threads 0): the rogue is given all the work.
    const auto r = Run(
        Mpirun(1, Exe() + " study run " + json + " --db " + db + " --batch 4 --rank0-threads 0") +
        " : -np 1 " + BRIDGEMC_ROGUE_WORKER + " " + c.mode + " 1");
    INFO(r.out);
    CHECK(r.exit_code != 0);
    CHECK_THAT(r.out, Catch::Contains(c.says));
    CHECK(State(db) == "interrupted\n");
    CHECK_THAT(Run("sqlite3 -batch " + db + " \"SELECT last_error FROM studies\"").out,
               Catch::Contains(c.says));
    // What it committed is exactly what a one-process run holds for those samples: verify
    // finds nothing wrong, and the resume ends with the reference's bits.
    CHECK(Run(Exe() + " study verify --db " + db).exit_code == 0);
    REQUIRE(Run(Exe() + " study resume --db " + db).exit_code == 0);
    CHECK(Dump(db) == reference);
  }
}

TEST_CASE(
    "mpi: a refused study writes nothing and ends every rank, and other commands refuse to run "
    "on several ranks",
    "[mpi]") {
  testutil::TempDir dir;
  nlohmann::json bad = studytest::Study(8);
  bad["samples_per_cell"] = -1;
  const std::string json = dir.File("bad.json");
  testutil::WriteJson(json, bad);
  const std::string db = dir.File("bad.sqlite");
  const auto r = Run(Mpirun(3, Exe() + " study run " + json + " --db " + db));
  CHECK(r.exit_code != 0);
  CHECK_THAT(r.out, Catch::Contains("samples_per_cell"));
  CHECK_FALSE(std::filesystem::exists(db));
  const auto status = Run(Mpirun(2, Exe() + " study status --db " + db));
  CHECK(status.exit_code != 0);
  CHECK_THAT(status.out, Catch::Contains("only `study run` and `study resume`"));
}

#endif  // BRIDGEMC_HAVE_MPI

// bridgemc study run STUDY.json --db FILE [--threads N] [--replace]
// bridgemc study resume --db FILE [--threads N]
// bridgemc study status --db FILE [--json]
// bridgemc study report --db FILE [--csv]
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <sstream>

#include "cli_common.hpp"
#include "lifecycle.hpp"
#include "run_lock.hpp"
#include "study_runner.hpp"

namespace bridgemc::cli {

namespace {

using storage::SqliteError;
using storage::StudyStore;

const char* kStudyUsage =
    "usage:\n"
    "  bridgemc study run STUDY.json --db FILE [--threads N] [--replace]\n"
    "  bridgemc study resume --db FILE [--threads N]\n"
    "  bridgemc study status --db FILE [--json]\n"
    "  bridgemc study report --db FILE [--csv]";

// A storage failure: exit 3 with the file's message.
int StorageFailure(const std::string& what) {
  std::cerr << "bridgemc study: " << what << std::endl;
  return kIoError;
}

int Execute(StudyStore& store, const study::StudyConfig& config, const std::string& db,
            int threads) {
  study::RunOptions opt;
  opt.threads = threads;
  opt.tty = isatty(STDERR_FILENO);
  opt.out = &std::cerr;
  opt.resume_command = "bridgemc study resume --db " + db;
  store.MarkRunning(getpid(), study::HostName());
  const study::RunReport r = study::RunStudy(store, config, opt);
  switch (r.outcome) {
    case study::RunReport::kComplete:
      std::cout << r.message << "\nreport: bridgemc study report --db " << db << std::endl;
      return kOk;
    case study::RunReport::kInterrupted:
      std::cerr << r.message << std::endl;
      return kInterrupted;
    case study::RunReport::kStorageError:
      std::cerr << "bridgemc study: " << r.message << std::endl;
      return kIoError;
  }
  return kFailed;
}

std::optional<study::RunLock> Lock(const std::string& db) {
  std::string holder;
  auto lock = study::RunLock::TryAcquire(db, &holder);
  if (!lock)
    std::cerr << "bridgemc study: " << db << " is being run already (" << holder
              << "); not starting a second run" << std::endl;
  return lock;
}

int Run(const std::vector<std::string>& args) {
  po::options_description o("study run options");
  o.add_options()("study", po::value<std::string>()->required(), "study file (JSON)")(
      "db", po::value<std::string>()->required(), "SQLite study file to create")(
      "threads", po::value<int>()->default_value(1), "worker threads")(
      "replace", "replace a study file that exists already");
  po::positional_options_description pos;
  pos.add("study", 1);
  po::variables_map vm;
  if (!Parse(args, o, pos, "bridgemc study run STUDY.json --db FILE [--threads N] [--replace]",
             &vm))
    return kOk;
  const std::string db = vm["db"].as<std::string>();
  const int threads = vm["threads"].as<int>();
  if (threads < 1) throw UsageError("--threads: must be >= 1");

  // Everything is checked before the file is touched: an invalid study writes nothing.
  Json resolved;
  const study::StudyConfig config =
      study::LoadStudyConfig(vm["study"].as<std::string>(), &resolved);
  {
    const CaseRunner check(config.base);  // the base case builds: deck, vehicle, paths
    for (int lc : config.load_cases) check.MakeCrossingFor(0, config.base.load_paths[lc - 1].y);
  }
  std::error_code ec;
  if (std::filesystem::exists(db, ec) && std::filesystem::file_size(db, ec) > 0) {
    std::string what;
    try {
      what = "holds study \"" + StudyStore::Open(db, true)->Study().name + "\"";
    } catch (const SqliteError& e) {
      throw UsageError(std::string(e.what()) + "; not overwriting it");
    }
    if (!vm.count("replace"))
      throw UsageError(db + " " + what + " already; resume it with bridgemc study resume --db " +
                       db + ", or pass --replace to start afresh");
  }
  auto lock = Lock(db);
  if (!lock) return kBusy;
  try {
    if (vm.count("replace")) {
      for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(db + suffix, ec);
    }
    auto store = StudyStore::Create(db, study::DescribeNewStudy(config, resolved.dump()));
    return Execute(*store, config, db, threads);
  } catch (const SqliteError& e) {
    return StorageFailure(e.what());
  }
}

int Resume(const std::vector<std::string>& args) {
  po::options_description o("study resume options");
  o.add_options()("db", po::value<std::string>()->required(), "SQLite study file")(
      "threads", po::value<int>()->default_value(1), "worker threads");
  po::variables_map vm;
  if (!Parse(args, o, {}, "bridgemc study resume --db FILE [--threads N]", &vm)) return kOk;
  const std::string db = vm["db"].as<std::string>();
  const int threads = vm["threads"].as<int>();
  if (threads < 1) throw UsageError("--threads: must be >= 1");
  auto lock = Lock(db);
  if (!lock) return kBusy;
  try {
    auto store = StudyStore::Open(db, false);
    const storage::StudyRow row = store->Study();
    if (row.state == "complete") {
      std::cout << "study \"" << row.name << "\" is complete already; nothing to resume"
                << std::endl;
      return kOk;
    }
    const study::StudyConfig config = study::ParseStudyConfig(Json::parse(row.config_json));
    return Execute(*store, config, db, threads);
  } catch (const SqliteError& e) {
    return StorageFailure(e.what());
  }
}

struct Progress {
  long done = 0, needed = 0, failed = 0, stopped_cells = 0, cells = 0;
  double rate = 0;  // samples/s over the last commits, 0 when unknown
};

Progress ReadProgress(StudyStore& store) {
  Progress p;
  for (const auto& c : store.Cells()) {
    ++p.cells;
    p.needed += c.n_used >= 0 ? c.n_used : c.samples_budget;
    if (c.n_used >= 0) ++p.stopped_cells;
  }
  auto& db = store.db();
  p.done = store.SamplesDone();
  p.failed = db.QueryInt("SELECT COUNT(*) FROM samples WHERE status = 'failed'").value_or(0);
  // Rate over the commits of the last 30 s (of this run: the log restarts counting at a resume).
  storage::Statement s = db.Prepare(
      "SELECT at_unix, samples_done FROM commits WHERE at_unix >= (SELECT MAX(at_unix) FROM "
      "commits) - 30 "
      "ORDER BY at_unix");
  double t0 = 0, t1 = 0;
  long d0 = 0, d1 = 0;
  bool first = true;
  while (s.Step()) {
    if (first) t0 = s.Double(0), d0 = static_cast<long>(s.Int(1)), first = false;
    t1 = s.Double(0), d1 = static_cast<long>(s.Int(1));
  }
  if (t1 > t0 && d1 > d0) p.rate = (d1 - d0) / (t1 - t0);
  return p;
}

std::string Clock(double s) {
  if (!(s >= 0)) return "unknown";
  char buf[32];
  const long t = static_cast<long>(s + 0.5);
  std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", t / 3600, (t / 60) % 60, t % 60);
  return buf;
}

int Status(const std::vector<std::string>& args) {
  po::options_description o("study status options");
  o.add_options()("db", po::value<std::string>()->required(), "SQLite study file")("json",
                                                                                   "print JSON");
  po::variables_map vm;
  if (!Parse(args, o, {}, "bridgemc study status --db FILE [--json]", &vm)) return kOk;
  const std::string db = vm["db"].as<std::string>();
  try {
    auto store = StudyStore::Open(db, true);
    const storage::StudyRow row = store->Study();
    const bool held = study::RunLock::IsHeld(db);
    const std::string state = study::DisplayedState(study::ParseState(row.state), held);
    const Progress p = ReadProgress(*store);
    const bool running = held;
    const double eta = running && p.rate > 0 ? (p.needed - p.done) / p.rate : -1;
    if (vm.count("json")) {
      Json j = {{"name", row.name},
                {"state", state},
                {"stored_state", row.state},
                {"running", running},
                {"samples_done", p.done},
                {"samples_needed", p.needed},
                {"samples_budget", row.samples_budget},
                {"samples_failed", p.failed},
                {"cells", p.cells},
                {"cells_stopped", p.stopped_cells},
                {"created_at", row.created_at},
                {"started_at", row.started_at},
                {"finished_at", row.finished_at},
                {"program_version", row.program_version}};
      j["rate_sims_per_s"] = p.rate > 0 ? Json(p.rate) : Json(nullptr);
      j["eta_s"] = eta >= 0 ? Json(eta) : Json(nullptr);
      if (!row.last_error.empty()) j["last_error"] = row.last_error;
      PrintJson(j);
      return kOk;
    }
    std::printf("study \"%s\" (bridgemc %s), created %s\n", row.name.c_str(),
                row.program_version.c_str(), row.created_at.c_str());
    std::printf(
        "state: %s%s\n", state.c_str(),
        running ? (" (" + std::to_string(row.runner_pid) + " on " + row.runner_host + ")").c_str()
                : "");
    std::printf("samples: %ld of %ld (%.1f %%), %ld failed; cells stopped early: %ld of %ld\n",
                p.done, p.needed, p.needed ? 100.0 * p.done / p.needed : 100.0, p.failed,
                p.stopped_cells, p.cells);
    if (p.rate > 0)
      std::printf("rate: %.1f sims/s (last commits)%s\n", p.rate,
                  running ? (", ETA " + Clock(eta)).c_str() : "");
    if (!row.last_error.empty()) std::printf("last error: %s\n", row.last_error.c_str());
    if (!running && row.state != "complete")
      std::printf("resume with: bridgemc study resume --db %s\n", db.c_str());
    return kOk;
  } catch (const SqliteError& e) {
    return StorageFailure(e.what());
  }
}

int Report(const std::vector<std::string>& args) {
  po::options_description o("study report options");
  o.add_options()("db", po::value<std::string>()->required(), "SQLite study file")("csv",
                                                                                   "print CSV");
  po::variables_map vm;
  if (!Parse(args, o, {}, "bridgemc study report --db FILE [--csv]", &vm)) return kOk;
  const std::string db = vm["db"].as<std::string>();
  try {
    auto store = StudyStore::Open(db, true);
    auto& sql = store->db();
    const storage::StudyRow row = store->Study();
    storage::Statement env = sql.Prepare(
        "SELECT e.road_class, e.point, e.max_mean, e.speed_at_max_mean, e.max_p95, "
        "e.speed_at_max_p95, e.max_daf, "
        "e.speed_at_max_daf FROM daf_envelope e JOIN points p ON p.label = e.point AND p.study_id "
        "= e.study_id "
        "JOIN (SELECT road_class, MIN(cell_index) AS first FROM cells GROUP BY road_class) r ON "
        "r.road_class = e.road_class "
        "ORDER BY r.first, p.point_index");
    if (vm.count("csv")) {
      std::printf(
          "road_class,point,max_mean,speed_at_max_mean_kmh,max_p95,speed_at_max_p95_kmh,max_daf,"
          "speed_at_max_daf_kmh\n");
      while (env.Step()) {
        std::printf("%s,%s,%.6f,%g,%.6f,%g,%.6f,%g\n", env.Text(0).c_str(), env.Text(1).c_str(),
                    env.Double(2), env.Double(3), env.Double(4), env.Double(5), env.Double(6),
                    env.Double(7));
      }
      return kOk;
    }
    const bool held = study::RunLock::IsHeld(db);
    std::printf("study \"%s\": %s, %ld samples in the file\n", row.name.c_str(),
                study::DisplayedState(study::ParseState(row.state), held).c_str(),
                store->SamplesDone());
    if (row.state != "complete")
      std::printf("(statistics as of the last commit of statistics; the study is not complete)\n");
    std::string current;
    while (env.Step()) {
      const std::string road = env.Text(0);
      if (road != current) {
        current = road;
        storage::Statement info = sql.Prepare(
            "SELECT MIN(A_r_nominal), SUM(samples_ok), SUM(samples_failed), "
            "SUM(lift_off_share * samples_ok) / NULLIF(SUM(samples_ok), 0) FROM cell_summary cs "
            "JOIN cells c ON c.study_id = cs.study_id AND c.cell_index = cs.cell_index WHERE "
            "cs.road_class = ?");
        info.Bind(1, road);
        info.Step();
        std::printf(
            "\nroad %s (A_r = %.3g m^3/cycle): %ld samples, %ld failed, wheel lift-off in %.1f %% "
            "of them\n",
            road.c_str(), info.Double(0), static_cast<long>(info.Int(1)),
            static_cast<long>(info.Int(2)), 100 * info.Double(3));
        storage::Statement speeds = sql.Prepare(
            "SELECT speed_kmh, SUM(lift_off_share * samples_ok) / NULLIF(SUM(samples_ok), 0) FROM "
            "cell_summary "
            "WHERE road_class = ? GROUP BY speed_kmh ORDER BY speed_kmh");
        speeds.Bind(1, road);
        std::printf("  lift-off share by speed:");
        while (speeds.Step())
          std::printf("  %g km/h %.0f %%", speeds.Double(0), 100 * speeds.Double(1));
        std::printf("\n  point     max mean  at km/h    max p95  at km/h    max DAF  at km/h\n");
      }
      std::printf("  %-7s %10.4f %8g %10.4f %8g %10.4f %8g\n", env.Text(1).c_str(), env.Double(2),
                  env.Double(3), env.Double(4), env.Double(5), env.Double(6), env.Double(7));
    }
    if (current.empty()) std::printf("\nno statistics yet\n");
    return kOk;
  } catch (const SqliteError& e) {
    return StorageFailure(e.what());
  }
}

}  // namespace

int RunStudyCommand(const std::vector<std::string>& args) {
  if (args.empty() || args[0] == "--help" || args[0] == "-h") {
    std::cout << kStudyUsage << std::endl;
    return args.empty() ? kBadInput : kOk;
  }
  const std::vector<std::string> rest(args.begin() + 1, args.end());
  if (args[0] == "run") return Run(rest);
  if (args[0] == "resume") return Resume(rest);
  if (args[0] == "status") return Status(rest);
  if (args[0] == "report") return Report(rest);
  throw UsageError("unknown study command '" + args[0] + "'\n" + kStudyUsage);
}

}  // namespace bridgemc::cli

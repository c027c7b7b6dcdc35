#include "study_runner.hpp"

#include <algorithm>
#include <chrono>
#include <map>
#include <set>
#include <sstream>

#include "bridgemc/case_runner.hpp"
#include "bridgemc/config_error.hpp"
#include "cell_statistics.hpp"
#include "daf_statistics.hpp"
#include "interrupt.hpp"
#include "lifecycle.hpp"
#include "progress_display.hpp"
#include "result_writer.hpp"
#include "sample_worker.hpp"

namespace bridgemc::study {

storage::EffectRow DescribeEffect(const EffectConfig& e, int index) {
  storage::EffectRow row;
  const EffectKindInfo& info = Info(e.kind);
  row.effect_index = index;
  row.label = e.label;
  row.kind = e.kind;
  if (info.at_x) row.x = e.x;
  if (info.at_y) row.y = e.y;
  if (info.strip) row.y0 = e.y0, row.y1 = e.y1;
  if (info.at_support) row.support = e.support;
  if (e.kind == EffectKind::kSectionShear) row.side = e.side;
  return row;
}

storage::NewStudy DescribeNewStudy(const StudyConfig& config, const std::string& config_json) {
  const CaseRunner runner(config.base);
  return DescribeNewStudy(config, runner.config().effects, config_json);
}

storage::NewStudy DescribeNewStudy(const StudyConfig& config,
                                   const std::vector<EffectConfig>& effects,
                                   const std::string& config_json) {
  storage::NewStudy s;
  s.name = config.name;
  s.config_json = config_json;
  s.master_seed = static_cast<std::int64_t>(config.master_seed);
  s.program_version = BRIDGEMC_VERSION;
  for (const Cell& c : EnumerateCells(config)) {
    storage::CellRow row;
    row.cell_index = c.index;
    row.road_class = c.road_label;
    row.A_r_nominal = c.A_r_nominal;
    row.speed_kmh = c.speed_kmh;
    row.load_path = c.load_path;
    row.load_path_y = c.load_path_y;
    row.vehicle_mass_kg = c.vehicle_mass_kg;
    row.traffic = c.traffic_label;
    row.samples_budget = CellBudget(config, c);
    s.cells.push_back(row);
  }
  for (std::size_t i = 0; i < effects.size(); ++i)
    s.effects.push_back(DescribeEffect(effects[i], static_cast<int>(i)));
  const auto names = StoredParameters(config.vehicle_parameters, config.TrafficVehicleCount());
  for (std::size_t i = 0; i < names.size(); ++i)
    s.parameters.push_back({0, static_cast<int>(i), names[i].name, names[i].unit});
  return s;
}

RunReport RunStudy(storage::StudyStore& store, const StudyConfig& config,
                   const RunOptions& options) {
  const StudyPlan plan(config);
  return RunStudy(store, config, plan, options);
}

RunReport RunStudy(storage::StudyStore& store, const StudyConfig& config, const StudyPlan& plan,
                   const RunOptions& options) {
  SignalGuard signals;
  RunParts parts(store, config, plan, options);
  const auto start = std::chrono::steady_clock::now();
#pragma omp parallel num_threads(options.threads)
  Compute(config, plan, options, parts, [] { return PendingSignal() != 0; });
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  parts.writer.Finish();
  parts.progress.Finish(parts.writer.submitted());
  return ConcludeRun(
      store, parts.writer, parts.remaining.done_before, wall, "", options.resume_command,
      "on " + std::to_string(options.threads) + " thread" + (options.threads > 1 ? "s" : ""));
}

RunReport ConcludeRun(storage::StudyStore& store, const ResultWriter& writer, long done_before,
                      double wall, const std::string& fault, const std::string& resume_command,
                      const std::string& where) {
  RunReport report;
  report.wall_s = wall;
  std::ostringstream msg;
  const std::string resume = "resume with: " + resume_command;
  if (writer.failed()) {
    report.outcome = Outcome::kFileError;
    report.storage_condition = writer.disk_full_or_read_only();
    msg << "the study file cannot be written: " << writer.error()
        << "\nno committed sample is lost; when the file is writable again, " << resume;
    try {
      store.writer().MarkState(StudyState::kInterrupted, writer.error());
    } catch (const storage::SqliteError&) {
      // The file is not writable: its state stays "running" with no lock holder, which status
      // and resume read as interrupted (lifecycle.hpp).
    }
    report.message = msg.str();
    return report;
  }
  // What this run added to the file, counted in the file: samples a stopped cell dropped are
  // not in it, so this agrees with `study status`. The statistics and the final state are
  // writes too: a storage error there is reported like one during the run (every sample is
  // committed; the next resume recomputes the statistics and completes the study). An ended run
  // is marked before its statistics are computed: under mpirun a process has one second between
  // SIGTERM and SIGKILL (Open MPI's odls_base_sigkill_timeout), and the state must be in the file
  // by then; the statistics of an unfinished study are recomputed by the resume that ends it.
  try {
    report.samples_run = store.reader().SamplesDone() - done_before;
    report.sims_per_s = wall > 0 ? writer.submitted() / wall : 0;
    if (!fault.empty()) {
      report.outcome = Outcome::kWorkerFault;
      store.writer().MarkState(StudyState::kInterrupted, fault);
      UpdateStatistics(store, writer.cells_with_statistics());
      msg << "the run failed: " << fault << "\nno committed sample is lost; " << resume;
    } else if (const int sig = PendingSignal(); sig != 0) {
      report.outcome = Outcome::kInterrupted;
      store.writer().MarkState(StudyState::kInterrupted, SignalReason(sig));
      UpdateStatistics(store, writer.cells_with_statistics());
      msg << "interrupted: " << store.reader().SamplesDone() << " samples are in the file; "
          << resume;
    } else {
      report.outcome = Outcome::kComplete;
      UpdateStatistics(store, writer.cells_with_statistics());
      store.writer().MarkState(StudyState::kComplete);
      msg << "study complete: " << report.samples_run << " samples stored in " << wall << " s ("
          << report.sims_per_s << " sims/s " << where << ")";
    }
  } catch (const storage::SqliteError& e) {
    report.outcome = Outcome::kFileError;
    report.storage_condition = e.disk_full() || e.read_only() || e.io_error();
    msg.str("");
    msg << "the study file cannot be written: " << e.what()
        << "\nno committed sample is lost; when the file is writable again, " << resume;
  }
  report.message = msg.str();
  return report;
}

}  // namespace bridgemc::study

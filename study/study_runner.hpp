// Runs a study (new or resumed) to completion or interruption: plans the samples the file does
// not hold yet, runs them in parallel, hands them to the writer, and moves the study through its
// lifecycle (lifecycle.hpp). The caller holds the run lock.
#pragma once

#include <string>
#include <vector>

#include "bridgemc/case_runner.hpp"
#include "cell_statistics.hpp"
#include "run_options.hpp"
#include "sample_worker.hpp"
#include "study_config.hpp"
#include "study_plan.hpp"
#include "study_store.hpp"

namespace bridgemc::study {

RunReport RunStudy(storage::StudyStore& store, const StudyConfig& config, const StudyPlan& plan,
                   const RunOptions& options);

class ResultWriter;
// The end of a run, for every way a study runs, once its writer has finished: the final state
// (complete; interrupted by a signal, PendingSignal; interrupted by `fault`, non-empty; or a
// storage error), the statistics, and the message. `where`: "on 2 threads", for the message.
RunReport ConcludeRun(storage::StudyStore& store, const ResultWriter& writer, long done_before,
                      double wall, const std::string& fault, const std::string& resume_command,
                      const std::string& where);

// The same, building the plan first.
RunReport RunStudy(storage::StudyStore& store, const StudyConfig& config,
                   const RunOptions& options);

// The statistics: cell_statistics.hpp.

// Cells and effects of a new study file. `effects` as the plan's runner resolved them (a section
// shear's "auto" side decided, CaseRunner::config()); the short form builds a runner for that.
storage::NewStudy DescribeNewStudy(const StudyConfig& config,
                                   const std::vector<EffectConfig>& effects,
                                   const std::string& config_json);
storage::NewStudy DescribeNewStudy(const StudyConfig& config, const std::string& config_json);
// One effect as the study file's `effects` row holds it (locations its kind lacks absent).
storage::EffectRow DescribeEffect(const EffectConfig& effect, int index);

}  // namespace bridgemc::study

// A study's statistics (cell_effect_stats, what daf_stats shows) from the samples in its file:
// per cell and effect the DafSummary of the successful samples below the cell's n_used (all of
// them while it is open), in sample order, so bit-identical however and whenever they were
// produced. The writer writes a cell's rows as soon as the cell closes (it stopped, or every
// sample of its budget is in: ResultWriter), the end of a run those of every other cell; verify
// recomputes them all and compares.
#pragma once

#include <vector>

#include "study_store.hpp"

namespace bridgemc::study {

// Every cell's rows (an n = 0 row per effect for a cell without samples), or only those of
// `cells` (cell indexes), in cell order.
std::vector<storage::StatsRow> ComputeStatistics(storage::StudyStore& store,
                                                 const std::vector<int>* cells = nullptr);
// Recomputes cell_effect_stats from the samples in the file: every cell's, or every cell's but
// those in `skip` (cells whose rows this run already wrote from the same samples).
void UpdateStatistics(storage::StudyStore& store, const std::vector<int>& skip = {});

}  // namespace bridgemc::study

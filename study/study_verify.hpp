// Checks of a study file against itself: the storage invariants (StoreChecks::CheckInvariants), its
// stored configuration against its cells and points, and its statistics recomputed from its
// samples against the stored ones, bit for bit. `study verify` prints them; `study resume` refuses
// a file whose configuration does not describe its cells.
#pragma once

#include <string>
#include <vector>

#include "study_config.hpp"
#include "study_store.hpp"

namespace bridgemc::study {

// The stored configuration (studies.config_json) read back; a damaged one is a SqliteError
// (SQLITE_CORRUPT) naming what is wrong, so the command line maps it to exit code 3.
StudyConfig StoredStudyConfig(storage::StudyStore& store);
// The same number to the last bit (any NaN equals any NaN): how verify and replay compare.
bool SameBits(double a, double b);

// Problems (one line each) of a file whose cells and points are not those of `config`.
std::vector<std::string> CompareWithConfig(storage::StudyStore& store, const StudyConfig& config);

// Problems of a file whose cells are not stopped where its stopping rule stops them on their
// stored samples (schema.hpp, invariant 7).
std::vector<std::string> CompareStops(storage::StudyStore& store, const StudyConfig& config);

struct VerifyReport {
  std::vector<std::string> problems;  // empty: the file is sound
  std::vector<std::string> notes;     // what was checked, or not and why
};
VerifyReport VerifyStudy(storage::StudyStore& store);

}  // namespace bridgemc::study

// Reading a study file's rows: the study, its cells, effects and parameters, and its samples
// with their packed results (schema.hpp, invariant 11: a row per sample and part) as records.
// Every row it reads is checked: an edited or damaged file is refused (SqliteError,
// SQLITE_CORRUPT) with what is wrong, never read into a crash.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "sample_record.hpp"
#include "study_context.hpp"
#include "study_rows.hpp"

namespace bridgemc::storage {

class StudyReader {
 public:
  explicit StudyReader(StudyContext& context) : c_(context) {}

  StudyRow Study();
  std::vector<CellRow> Cells();
  std::vector<EffectRow> Effects();
  std::vector<ParameterRow> Parameters();

  // Every stored sample, per cell index, in sample order: index, success and DAF per effect.
  struct StoredSample {
    int index = 0;
    bool ok = true;
    std::vector<double> daf;  // per effect index; empty for a failed sample
  };
  // Every stored sample, cell by cell in cell_index order (cells without samples skipped), each
  // cell's in sample_index order: one cell is in memory at a time (a study of 10^6 samples holds
  // one cell's, not the study's). Throws SqliteError (SQLITE_CORRUPT) on a damaged row.
  // With `only`, that cell's alone (through the samples' index on their cell).
  void ForEachCellSamples(const std::function<void(int, const std::vector<StoredSample>&)>& visit,
                          std::optional<int> only = std::nullopt);
  // One stored sample as its record (effects in effect order, drawn parameters in parameter
  // order; wall_s as stored), or nothing if the file does not hold it.
  std::optional<SampleRecord> LoadSample(int cell_index, int sample_index);
  long SamplesDone();

  // A stored sample as its rows give it, for the checks: its record (NaN for a value stored as
  // NULL or absent), and what is odd about its rows.
  struct StoredRows {
    std::int64_t id = -1;
    SampleRecord record;
    std::string status, a_r_type;
    std::optional<std::int64_t> checksum;  // NULL, or a file of version < 6: none
    long results = 0;                      // effects with a result
    long wrong = 0;                        // of them, with a value that is not a finite REAL
    long misplaced = 0;                    // result rows or values where it has none
    std::vector<char> present;  // per effect: 0 no result, 1 five finite REALs, 2 other values
    std::vector<bool> part_seen;
  };
  // Every stored sample in (cell_index, sample_index) order, with its parameters: one ordered
  // pass over samples and their results, merged with one over their parameters.
  void ForEachStoredSample(const std::function<void(const StoredRows&)>& visit);

  // The kind a row names; SQLITE_CORRUPT naming the effect if it names none.
  EffectKind KindOf(const std::string& text, const std::string& label) const;

 private:
  StudyContext& c_;
};

}  // namespace bridgemc::storage

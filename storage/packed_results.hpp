// The packed layout of a sample's results (schema.hpp, invariant 3), the one place that knows
// it: a study of n effects stores a successful sample's results in ResultParts(n) rows of
// sample_results, row `part` holding effects part K .. part K + K - 1 (K = ResultColumns(n)),
// after its (sample_id, part) five values an effect, ResultQuantities()'s daf, dyn_max, dyn_min,
// sta_max, sta_min; the slots past the last effect stay NULL. The writer binds a record through
// it (study_writer.cpp), the migration packs an old file's rows through it (migrations.cpp), and
// the readers read a part through it (study_reader.cpp).
#pragma once

#include <algorithm>

#include "schema.hpp"

namespace bridgemc::storage {

class PackedLayout {
 public:
  explicit PackedLayout(int effects) : effects_(effects), per_part_(ResultColumns(effects)) {}

  int effects() const { return effects_; }
  // K: the effects a row holds, and the rows a sample has.
  int per_part() const { return per_part_; }
  int parts() const { return ResultParts(effects_); }
  // The effects of row `part`: [First(part), End(part)); a part past the last holds none.
  int First(int part) const { return part * per_part_; }
  int End(int part) const { return std::min(effects_, (part + 1) * per_part_); }
  // Effect e's slot in its row, counted from the row's first value: quantity q (0..4) of the
  // effect is value 5 Slot(e) + q, its DAF alone (a reader of the DAFs only) value Slot(e).
  int Slot(int e) const { return e % per_part_; }

 private:
  int effects_, per_part_;
};

}  // namespace bridgemc::storage

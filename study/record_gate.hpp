// Rank 0's check of what a worker rank sends, before anything reaches the writer: a record must
// be of a sample handed to that very rank and not returned yet, with the study's sizes and finite
// numbers when it succeeded. A worker with a bug, another build or a damaged message can then
// neither add a sample nobody asked for, nor store one twice, nor write a wrong-sized or NaN row.
//
// Invariants: the samples out at a rank are exactly those handed to it (Handed) and not yet
// accepted; a refused record changes nothing; memory is bounded by the work in flight (ranks x
// the items each holds), never by the study's size.
#pragma once

#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include "sample_record.hpp"
#include "sample_worker.hpp"

namespace bridgemc::study {

class RecordGate {
 public:
  RecordGate(int cells, int effects, int parameters)
      : cells_(cells), effects_(effects), parameters_(parameters) {}

  // `item` went to `rank`.
  void Handed(int rank, const WorkItem& item);
  // Whether `record` from `rank` may be written; if not, `why` says what is wrong with it.
  // Accepting it takes its sample off the rank's work in flight.
  bool Accept(int rank, const storage::SampleRecord& record, std::string* why);
  // Samples handed to `rank` and not yet returned.
  long OutAt(int rank) const;

 private:
  static std::uint64_t Key(int cell, int sample) {
    return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(cell)) << 32) |
           static_cast<std::uint32_t>(sample);
  }
  int cells_, effects_, parameters_;
  std::unordered_map<std::uint64_t, int> out_;  // (cell, sample) -> the rank holding it
  std::unordered_map<int, long> out_at_;
};

}  // namespace bridgemc::study

// Fuzz target: the study file opener. Any bytes become a file that is opened as a study, checked
// in full (integrity, foreign keys, every invariant), and, if it passes, read as `status`,
// `report`, `verify` and `resume` read it. The only acceptable failure is a SqliteError (exit 3
// in the program): a damaged or edited file must never crash it.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

#include "study_runner.hpp"
#include "study_store.hpp"
#include "study_verify.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = "/tmp/bridgemc-fuzz-" + std::to_string(getpid()) + ".sqlite";
  for (const char* suffix : {"", "-wal", "-shm", "-journal"}) std::remove((path + suffix).c_str());
  if (std::FILE* f = std::fopen(path.c_str(), "wb")) {
    std::fwrite(data, 1, size, f);
    std::fclose(f);
  }
  using bridgemc::storage::SqliteError;
  using bridgemc::storage::StudyStore;
  try {
    auto unchecked = StudyStore::Open(path, true, nullptr, /*check=*/false);
    if (unchecked->checks().CheckInvariants().empty()) {
      (void)bridgemc::study::VerifyStudy(*unchecked);
      auto store = StudyStore::Open(path, true);
      (void)store->reader().Study();
      (void)store->queries().Progress();
      (void)store->queries().Envelope(store->queries().CellStatistics());
      for (const auto& c : store->reader().Cells())
        (void)store->queries().RoadSummary(c.road_class);
      store->reader().ForEachCellSamples([](int, const auto&) {});
      (void)bridgemc::study::ComputeStatistics(*store);
    }
  } catch (const SqliteError&) {
  }
  return 0;
}

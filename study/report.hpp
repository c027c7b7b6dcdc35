// What `bridgemc study report` shows of a study file, rendered apart from the command line: the
// DAF envelope of every road class with what the report says of the class (text, CSV), every
// cell's statistics (text or CSV with `cells`), or one JSON object with both. Everything is read
// from the file: its rows (StudyStore) and, for the design allowances, its own configuration.
#pragma once

#include <string>

#include "study_store.hpp"

namespace bridgemc::study {

enum class ReportFormat { kText, kCsv, kJson };

struct ReportRequest {
  ReportFormat format = ReportFormat::kText;
  bool cells = false;  // every cell's statistics instead of the envelope (text or CSV)
  bool held = false;   // a runner holds the study's lock (the state shown: lifecycle.hpp)
};

// The report, as the command prints it (JSON: two-space indents and a final newline).
std::string RenderReport(storage::StudyStore& store, const ReportRequest& request);

}  // namespace bridgemc::study

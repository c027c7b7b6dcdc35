// The checks of a study file against the invariants of schema.hpp (cited there by number): the
// structure and the cheap invariants that every open makes (CheckStructure, CheckResultsTable),
// and the full pass of `study verify` (CheckInvariants: SQLite's integrity check, foreign keys,
// and every invariant over every row).
#pragma once

#include <string>
#include <vector>

#include "study_context.hpp"
#include "study_reader.hpp"

namespace bridgemc::storage {

class StoreChecks {
 public:
  StoreChecks(StudyContext& context, StudyReader& reader) : c_(context), reader_(reader) {}

  // The structure and the cheap invariants; problems are appended to *problems.
  void CheckStructure(std::vector<std::string>* problems);
  // sample_results with the columns of the study's effects (version 5 on).
  void CheckResultsTable(std::vector<std::string>* problems);
  // The full check of `study verify`: one line per problem found; empty when none.
  std::vector<std::string> CheckInvariants();

 private:
  // CheckStructure's parts, in its order: each appends to *problems and says whether the next
  // can be asked of the file.
  bool MakeViews(std::vector<std::string>* problems);
  bool CheckTables(std::vector<std::string>* problems);
  bool CheckStudyRow(std::vector<std::string>* problems);
  bool CheckNumbering(std::vector<std::string>* problems);
  void CheckCells(std::vector<std::string>* problems);
  // CheckInvariants' parts, in its order, each appending to *problems.
  void CheckFile(std::vector<std::string>* problems);
  void CheckDigest(std::vector<std::string>* problems);        // invariant 10
  void CheckSamples(std::vector<std::string>* problems);       // invariants 3, 4, 5, 10
  void CheckParameters(std::vector<std::string>* problems);    // invariant 4
  void CheckCompleteness(std::vector<std::string>* problems);  // invariant 7
  StudyContext& c_;
  StudyReader& reader_;
};

}  // namespace bridgemc::storage

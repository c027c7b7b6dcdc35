// The engine side of a study, planned before its file exists (StudyPlan).
#pragma once

#include <map>
#include <memory>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "bridgemc/case_runner.hpp"
#include "study_config.hpp"

namespace bridgemc::study {

// The engine side of a study, built (and so validated) before its file is created: the deck
// modes, one crossing per (vehicle mass, load path), and the warnings of its settings. Building
// it throws ConfigError for anything the engine refuses: an invalid study writes nothing.
class StudyPlan {
 public:
  explicit StudyPlan(const StudyConfig& config);
  const CaseRunner& runner() const { return runner_; }
  const std::vector<Cell>& cells() const { return cells_; }
  const Crossing& crossing(int cell_index) const { return *crossing_of_[cell_index]; }
  // The descriptions of the vehicles of a cell's crossing, in the traffic's order (what
  // vehicle_parameters' factors apply to).
  const std::vector<VehicleConfig>& vehicles(int cell_index) const {
    return *vehicles_of_cell_[cell_index];
  }
  // Legal but suspicious settings, one sentence each (printed as warnings).
  const std::vector<std::string>& warnings() const { return warnings_; }

 private:
  CaseRunner runner_;
  std::vector<Cell> cells_;
  // The runner of traffic t (grid.traffic), or the base's.
  const CaseRunner& RunnerFor(int traffic) const {
    return traffic_runners_.empty() ? runner_ : *traffic_runners_[traffic];
  }
  std::vector<std::unique_ptr<CaseRunner>> traffic_runners_;
  // By mass, path, speed (speed-dependent traffic) and traffic.
  std::map<std::tuple<int, int, int, int>, std::shared_ptr<Crossing>> crossings_;
  std::vector<const Crossing*> crossing_of_;
  // The vehicles of each distinct (grid mass, traffic), and each cell's (cells in index order).
  std::map<std::pair<int, int>, std::vector<VehicleConfig>> vehicles_;
  std::vector<const std::vector<VehicleConfig>*> vehicles_of_cell_;
  // Refuses drawn vehicles whose extremes are invalid or unresolved by the time step, and a
  // speed distribution with speed-dependent traffic; adds their warnings.
  void CheckVehicleParameters(const StudyConfig& config, std::set<std::string>& seen);
  std::vector<std::string> warnings_;
};

}  // namespace bridgemc::study

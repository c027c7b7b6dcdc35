// Runs crossings of one case: deck modes, one Crossing per (vehicle mass, load path), and the
// per-thread buffers. The glue that `simulate`, `bench` and the study service share.
#pragma once

#include <memory>

#include "case_config.hpp"
#include "crossing.hpp"
#include "road_sample.hpp"

namespace bridgemc {

// One thread's mutable state: the crossing workspace and the two track profiles.
struct RunWorkspace {
  CrossingWorkspace crossing;
  RoadProfile left, right;
  int terms = -1;
  double period = 0, patch = -1;
};

class CaseRunner {
 public:
  // Computes the deck modes of `config`.
  explicit CaseRunner(const CaseConfig& config);
  // Shares modes computed elsewhere (they must belong to config.deck).
  CaseRunner(const CaseConfig& config, std::shared_ptr<const DeckModes> modes);

  const CaseConfig& config() const { return config_; }
  const std::shared_ptr<const DeckModes>& modes() const { return modes_; }
  int terms() const { return terms_; }
  double period() const { return period_; }

  // The crossing for a vehicle mass (kg, <= 0: the configured one) and a path y (m).
  std::shared_ptr<Crossing> MakeCrossingFor(double mass, double path_y) const;
  // One run of `crossing` at speed_kmh on `road`.
  RunSummary Run(const Crossing& crossing, double speed_kmh, const RoadSample& road,
                 RunWorkspace* ws, StepObserver* observer = nullptr) const;

 private:
  CaseConfig config_;
  std::shared_ptr<const DeckModes> modes_;
  int terms_;
  double period_;
};

}  // namespace bridgemc

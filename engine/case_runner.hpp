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
  // Computes the deck modes of `config`, and refuses (ConfigError) a time step that cannot
  // represent the highest kept deck mode or the vehicle's highest mode.
  explicit CaseRunner(const CaseConfig& config);
  // Shares modes computed elsewhere (they must belong to config.deck).
  CaseRunner(const CaseConfig& config, std::shared_ptr<const DeckModes> modes);

  const CaseConfig& config() const { return config_; }
  const std::shared_ptr<const DeckModes>& modes() const { return modes_; }
  int terms() const { return terms_; }
  double period() const { return period_; }

  // Settings that are legal but suspicious (a time step coarse for the highest kept mode, a road
  // shorter than the distance driven): one sentence each, that the command line prints as a
  // warning. Found when the runner is built.
  const std::vector<std::string>& warnings() const { return warnings_; }
  // The checks of a run at speed_kmh on a road that is rough (`rough`) or smooth: refusals throw
  // ConfigError naming `field`, warnings are returned.
  std::vector<std::string> CheckSpeed(double speed_kmh, bool rough, const std::string& field) const;
  // The time step against a vehicle's highest mode (a study's mass grid changes it): refusals
  // throw ConfigError naming `field`, warnings are returned.
  std::vector<std::string> CheckVehicle(const VehicleConfig& vehicle,
                                        const std::string& field) const;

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
  std::vector<std::string> warnings_;
};

// Memory (bytes) a process plans to hold for runs of `config` on `threads` threads, with a
// history of `history_steps` steps (0: none): the basis, the tracks, every thread's road grids.
double PlannedMemoryBytes(const CaseConfig& config, int threads, double history_steps);
// Refuses (ConfigError naming `field`) a plan above limits::kMaxMemoryBytes or half of this
// machine's memory.
void RequireMemory(double bytes, const std::string& field);

}  // namespace bridgemc

// Runs crossings of one case: deck modes, one Crossing per (vehicle mass, load path), and the
// per-thread buffers. The glue that `simulate`, `bench` and the study service share.
#pragma once

#include <memory>
#include <span>

#include "bridgemc/case_config.hpp"
#include "bridgemc/crossing.hpp"
#include "bridgemc/deck.hpp"
#include "bridgemc/road_sample.hpp"

namespace bridgemc {

namespace internal {
struct RunBuffers;  // engine/coupling/case_runner.cpp
}  // namespace internal

// The widths a batch runs at (BatchRun<W>): the smallest of 1, 2, 4, 8, 16 that holds `count`
// runs; 0 beyond kMaxBatch.
constexpr int kMaxBatch = 16;
int BatchWidth(int count);

// One thread's mutable state: the batch workspace and the two wheel tracks' road profiles of
// every lane (the engine's: internal::RunBuffers). Movable, not copyable; one per thread.
class RunWorkspace {
 public:
  RunWorkspace();
  ~RunWorkspace();
  RunWorkspace(RunWorkspace&&) noexcept;
  RunWorkspace& operator=(RunWorkspace&&) noexcept;
  internal::RunBuffers& buffers() { return *buffers_; }

 private:
  std::unique_ptr<internal::RunBuffers> buffers_;
};

class CaseRunner {
 public:
  // Chooses the modes and the time step `config` leaves to its DAF tolerance (accuracy.hpp),
  // computes the deck modes, warns of stated settings coarser than the tolerance needs, and
  // refuses (ConfigError) a time step that cannot represent the highest kept deck mode or the
  // vehicle's highest mode.
  explicit CaseRunner(const CaseConfig& config);
  // Shares modes computed elsewhere (they must belong to config.deck, which then leaves no
  // setting to the tolerance; null: computed here), and judges the settings by `needs` when
  // given (a study's, chosen for its grid: StudyConfig::accuracy).
  CaseRunner(const CaseConfig& config, std::shared_ptr<const Deck> modes,
             const AccuracyChoice* needs = nullptr);

  // The case, with every section shear's "auto" side resolved.
  const CaseConfig& config() const { return config_; }
  const std::shared_ptr<const Deck>& modes() const { return modes_; }
  int terms() const { return terms_; }
  double period() const { return period_; }
  // The settings the tolerance needs and which of them were chosen.
  const AccuracyChoice& accuracy() const { return accuracy_; }
  // The road of one run: DrawRoadSample of the case's road with this runner's terms and period
  // (and its coherent tracks' half-widths), A_r given, for `lanes` traffic lanes.
  // A measured road is the same in every run: no phases, A_r its estimate (the first track's).
  RoadSample DrawRoad(double A_r, const SampleRandom& random, int lanes = 1) const {
    if (config_.road.measured()) return RoadSample{roughness_[0].A_r, {}, {}, {}, {}};
    return DrawRoadSample(config_.road, terms_, A_r, random, lanes, &coherence_);
  }
  const TrackCoherence& coherence() const { return coherence_; }
  // A measured road's series and each track's roughness (EstimateRoughness), empty otherwise.
  const MeasuredSpectrum& measured() const { return measured_; }
  const ProfileRoughness& roughness(int track) const { return roughness_[track]; }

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
  // With speed-dependent traffic (time gaps, own speeds) the crossing is for speed_kmh only
  // (<= 0: run.speed_kmh); TrafficDependsOnSpeed says whether it is.
  std::shared_ptr<Crossing> MakeCrossingFor(double mass, double path_y, double speed_kmh = 0) const;
  bool TrafficDependsOnSpeed() const;
  // The descriptions of the vehicles MakeCrossingFor(mass, ...) places, in the traffic's order
  // (the case's vehicle with that mass where a traffic entry has none of its own).
  std::vector<VehicleConfig> VehiclesFor(double mass) const;
  // One run of `crossing` at speed_kmh on `road`: a batch of one.
  RunSummary Run(const Crossing& crossing, double speed_kmh, const RoadSample& road,
                 RunWorkspace* ws, StepObserver* observer = nullptr,
                 const VehicleVariant* variant = nullptr) const;
  // roads.size() (1..kMaxBatch) runs of `crossing` at speed_kmh in lockstep, run i on roads[i]
  // (and, if given, with the vehicles variants[i]: Crossing::MakeVariant), summaries into out
  // (as many as roads). Each run's numbers are those it has alone, bit for bit.
  void RunBatch(const Crossing& crossing, double speed_kmh, std::span<const RoadSample> roads,
                RunWorkspace* ws, std::span<RunSummary> out,
                std::span<const VehicleVariant* const> variants = {}) const;

  // The tracks of `width` lanes for `crossing`, built from roads (flat beyond): what
  // Crossing::RunBatch takes (bench times it alone). (A measured road's from its series: the same
  // in every run.)
  std::vector<const internal::RoadBatch*> BuildRoads(const Crossing& crossing,
                                                     std::span<const RoadSample> roads, int width,
                                                     RunWorkspace* ws) const;

 private:
  void ResolveShearSides();
  // Refuses a moment per width where the boundary conditions make it zero, warns of one within
  // 3 times the static basis's error there (engine/coupling/case_runner.cpp).
  void CheckMomentResolution();
  // The largest |quasi-static value| of each effect under the case's vehicle along each path
  // (m), the vehicle moved by `step` (m): [path][effect].
  std::vector<std::vector<double>> QuasiStaticPeaks(const std::vector<EffectConfig>& effects,
                                                    const std::vector<double>& paths_y,
                                                    double step) const;
  CaseConfig config_;
  AccuracyChoice accuracy_;
  std::shared_ptr<const Deck> modes_;
  int terms_;
  double period_;
  TrackCoherence coherence_;
  MeasuredSpectrum measured_;
  ProfileRoughness roughness_[2];
  std::vector<std::string> warnings_;
};

// Memory (bytes) a process plans to hold for runs of `config` on `threads` threads, with a
// history of `history_steps` steps (0: none): the basis, the tracks, every thread's road grids.
double PlannedMemoryBytes(const CaseConfig& config, int threads, double history_steps);
// Refuses (ConfigError naming `field`) a plan above limits::kMaxMemoryBytes or half of this
// machine's memory.
void RequireMemory(double bytes, const std::string& field);

}  // namespace bridgemc

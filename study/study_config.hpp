// A study: a base case, a grid of roads x speeds x load paths x vehicle masses (the cells), a
// number of random samples per cell, a master seed, how a sample's roughness is chosen, vehicle
// parameters drawn per sample, and an optional stopping rule. Read from JSON (README, "Studies");
// every error names its field.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "bridgemc/case_config.hpp"
#include "bridgemc/json_reader.hpp"
#include "vehicle_parameters.hpp"

namespace bridgemc::study {

enum class RoughnessSampling {
  kClassMean,   // every sample of a class uses the class's geometric-mean A_r
  kLogUniform,  // A_r drawn log-uniformly within the class (a factor 2 either side in G_d)
};

// How a sample's random numbers (road phases, a log-uniform A_r, drawn vehicles) are keyed.
enum class RoadSeeding {
  kByCell,    // by (cell, sample): every cell draws its own roads (bridgemc <= 0.2)
  kBySample,  // by sample alone: road k is the same profile (scaled to the cell's A_r) and
              // truck k the same truck in every cell: common random numbers
};
// One table each: JSON name and back (ConfigError at `field` for a name not in it).
std::string RoadSeedingName(RoadSeeding seeding);
RoadSeeding RoadSeedingFromName(const std::string& name, const std::string& field);
std::string RoughnessSamplingName(RoughnessSampling r);
RoughnessSampling RoughnessSamplingFromName(const std::string& name, const std::string& field);

struct StoppingRule {
  // Stop a cell once the 95 % confidence half-width of its mean DAF is below this at every
  // effect; 0: not watched.
  double ci95_half_width = 0.0;
  // ... and (if > 0) once the width p95_ci_high - p95_ci_low of the two-sided 95 % order-statistic
  // interval of its p95 is below this at every effect (it exists from n = 72 on). Both 0: the
  // rule is off (every cell runs its full budget); both given: both must hold.
  double p95_ci_width = 0.0;
  // Samples a cell must have before the rule is first checked.
  int min_samples = 32;
  // After that, the rule is checked every this many samples (on the first n samples of the
  // cell in index order, so the decision does not depend on timing).
  int check_every = 16;

  bool enabled() const { return ci95_half_width > 0 || p95_ci_width > 0; }
  bool IsValid(std::string* error) const;
};

// The fewest samples for which the p95's two-sided 95 % order-statistic interval exists (72).
int MinSamplesForP95Interval();

// Samples of one cell that run in lockstep (a batch): 16, the fastest width measured (README,
// "Performance": 1190 sims/s on one core against 950 at 8 and 180 at 1).
constexpr int kDefaultBatch = 16;

struct WriterConfig {
  // A transaction commits after this many samples ...
  int batch_samples = 64;
  // ... or after this many seconds, whichever comes first.
  double batch_seconds = 1.0;

  bool IsValid(std::string* error) const;
};

struct RoadEntry {
  std::string label;  // "A".."H", "smooth" or "A_r=<value>"
  double A_r = 0;     // nominal: the class's geometric mean, or the given value
  char iso = 0;       // the ISO class, 0 for an explicit A_r
};

// One traffic of a study's traffic axis (grid.traffic): its label and its vehicles, in the
// format of a case's `traffic`.
struct TrafficAlternative {
  std::string label;
  std::vector<TrafficEntry> traffic;
};

struct StudyConfig {
  // A name for reports.
  std::string name = "study";
  // The base case every cell varies; its road section only contributes N, L_c and the tracks.
  // The modes and the time step it leaves out are chosen for the whole study, from the grid's
  // top speed and roughest road (accuracy.hpp): one deck and one step for every cell.
  CaseConfig base;
  AccuracyChoice accuracy;
  // The grid; the cells are its product, in this order: road, speed, load path, mass, traffic.
  std::vector<RoadEntry> roads;
  std::vector<double> speeds_kmh;
  std::vector<int> load_cases;               // 1-based into base.load_paths
  std::vector<double> vehicle_masses_kg;     // empty: the base vehicle's
  std::vector<TrafficAlternative> traffics;  // empty: the base case's traffic (or its vehicle)
  // Random road profiles per cell (the budget when a stopping rule is on).
  int samples_per_cell = 100;
  // The seed of every random number of the study.
  std::uint64_t master_seed = 1;
  RoughnessSampling roughness = RoughnessSampling::kClassMean;
  // A file without the key is by cell (studies of bridgemc <= 0.2); a new study's resolved
  // configuration always holds it, "by_sample" unless it says otherwise (ResolveStudyJson).
  RoadSeeding seeding = RoadSeeding::kByCell;
  // Vehicle parameters (and the speed) drawn per sample; none: the configured vehicles at the
  // grid's speeds (vehicle_parameters.hpp).
  VehicleParameters vehicle_parameters;
  StoppingRule stopping;
  WriterConfig writer;

  bool IsValid(std::string* error) const;
  // The base case with traffic alternative t's vehicles (the base itself without a traffic axis).
  CaseConfig CaseFor(int traffic) const;
  // Vehicles of one crossing: those of the (first) traffic, or 1.
  int TrafficVehicleCount() const;
  int cell_count() const;
  long samples_budget() const;
};

struct Cell {
  int index = 0;
  int road = 0, speed = 0, path = 0, mass = 0;  // indexes into the grid
  int traffic = 0;                              // into grid.traffic (0 without one)
  std::string traffic_label;                    // its label, or ""
  std::string road_label;                       // the road's label ("C", "A_r=0.00015", "smooth")
  double A_r_nominal = 0;                       // m^3/cycle
  double speed_kmh = 0;
  std::string load_path;
  double load_path_y = 0;
  double vehicle_mass_kg = 0;
};

// The cells in their canonical order.
std::vector<Cell> EnumerateCells(const StudyConfig& config);

// Samples a cell needs: samples_per_cell, or 1 for a smooth road (A_r = 0), which is
// deterministic: every sample would be the same run.
int CellBudget(const StudyConfig& config, const Cell& cell);

// The random numbers of sample `sample` of `cell`, keyed as config.seeding says.
SampleRandom RandomFor(const StudyConfig& config, const Cell& cell, std::uint32_t sample);

// The roughness of sample `sample` of `cell`: nominal, or drawn within the ISO class.
double SampleAr(const StudyConfig& config, const Cell& cell, std::uint32_t sample);

// The study JSON with a base case given by path (relative to `base_dir`) read and inlined, and
// `base_overrides` (a JSON merge patch, RFC 7386) applied to it: the full configuration, which
// the study file stores and `study resume` reads back.
Json ResolveStudyJson(const Json& study, const std::string& base_dir);
// Parses a resolved study; every error is a ConfigError naming its field.
StudyConfig ParseStudyConfig(const Json& resolved);
// Reads, resolves and parses a study file; *resolved receives the full configuration.
StudyConfig LoadStudyConfig(const std::string& filename, Json* resolved);
// `resolved` with the settings `config` chose written into its base (deck.modes.fmax_hz,
// solver.dt, accuracy.chosen): the configuration a study file stores.
Json WithChosenSettings(const StudyConfig& config, const Json& resolved);
// A study file's stored configuration (config_json; `what` names it in errors), a file of
// bridgemc 0.7 or older read with the 25 modes and the 1 ms step it ran with where it states
// none.
StudyConfig ParseStoredStudyConfig(const std::string& config_json, const std::string& what);

}  // namespace bridgemc::study

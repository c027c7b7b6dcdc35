// A whole case: deck, vehicle, road, contact, solver, evaluation points, load paths and the run
// that `bridgemc simulate` makes by default. Read from JSON (see README, "Configuration").
#pragma once

#include <string>
#include <vector>

#include "bridgemc/accuracy.hpp"
#include "bridgemc/deck_config.hpp"
#include "bridgemc/effects.hpp"
#include "bridgemc/json_reader.hpp"
#include "bridgemc/road_config.hpp"
#include "bridgemc/solver_config.hpp"
#include "bridgemc/traffic.hpp"
#include "bridgemc/vehicle_config.hpp"

namespace bridgemc {

struct EvalPoint {
  std::string label;  // e.g. "S2G3": span 2, girder 3
  double x = 0;       // m from the entrance support
  double y = 0;       // m from the edge y = 0
};

struct LoadPath {
  std::string name;  // e.g. "case 3"
  double y = 0;      // the vehicle centreline (m)
};

struct RunConfig {
  // Vehicle speed (km/h).
  double speed_kmh = 100.0;
  // Load path: 1-based index into load_paths.
  int load_case = 3;

  bool IsValid(std::string* error) const;
};

struct CaseConfig {
  std::string description;
  DeckConfig deck;
  VehicleConfig vehicle = VehicleConfig::PaperTruck();
  RoadConfig road;
  ContactConfig contact;
  SolverConfig solver;
  // The DAF tolerance that chooses the modes and the time step a case leaves out (accuracy.hpp).
  AccuracyConfig accuracy;
  // Empty means the default: the middle of each span on `girders` girder lines.
  std::vector<EvalPoint> points;
  int girders = 5;
  // What a run computes (effects.hpp). Unless given (effects_given), the default set over
  // `points` and `girders`, derived again whenever defaults are applied; given, it is the whole
  // list, and `points` are its deflections.
  std::vector<EffectConfig> effects;
  bool effects_given = false;
  // Empty means the paper's three load cases: y = b/10, 3b/10, b/2.
  std::vector<LoadPath> load_paths;
  RunConfig run;
  // Several vehicles in one crossing (traffic.hpp); empty: `vehicle` alone on the run's path.
  // An entry without its own vehicle drives `vehicle` (with a study's mass).
  std::vector<TrafficEntry> traffic;

  // The vehicles of a run on path_y at speed_kmh, `base` standing for `vehicle` (a study's mass
  // applied), run-up times computed when solver.approach is "auto". Throws ConfigError.
  Traffic TrafficFor(const VehicleConfig& base, double path_y, double speed_kmh) const;

  // Fills empty points, effects and load paths with their defaults; with effects given, points
  // become their deflections.
  void ApplyDefaults();
  bool IsValid(std::string* error) const;
};

// The middle of each span on `girders` lines y_g = (g - 0.5) b / girders, labelled S{span}G{g}.
std::vector<EvalPoint> GirderPoints(const DeckConfig& deck, int girders);
std::vector<LoadPath> PaperLoadPaths(double width);

// The road driven before the deck at speed_kmh (m): solver.approach, or with approach_auto the
// run-up, speed x VehicleRunUpTime. Throws ConfigError for a vehicle that cannot be built.
double ApproachFor(const CaseConfig& c, const VehicleConfig& vehicle, double speed_kmh);
// What the vehicle drives at run.speed_kmh (approach, deck, its own length): what the road's
// default period must cover (RoadConfig::EffectivePeriod). A study sets run.speed_kmh to its
// fastest speed for that.
double RoadCover(const CaseConfig& c);
// Time steps of a run of `vehicle` at speed_kmh over the deck of `c` (its approach and tail
// included), computed in double so that no speed or step can overflow it.
double PlannedSteps(const CaseConfig& c, const VehicleConfig& vehicle, double speed_kmh);
// The speed bound and the step bound (limits.hpp) of one run; `field` names the speed.
bool RunSizeIsValid(const CaseConfig& c, double speed_kmh, const std::string& field,
                    std::string* error);
// A label of a point (or effect): printable, no commas or quotes, at most kMaxLabel long.

// Reading: every error is a ConfigError naming the field. Each part's reader is beside its
// IsValid (ReadDeckConfig in deck_config.hpp, ReadVehicleConfig in vehicle_config.hpp,
// ReadRoadConfig, ReadContactConfig, ReadSolverConfig); the case's own parts are read here.
// A case with every vehicle given by name or path replaced by its object (vehicle and
// traffic[i].vehicle): what a study file stores, so that it never depends on another file.
Json ResolveCaseJson(const Json& json, const std::string& base_dir);
CaseConfig ReadCaseConfig(const Json& json);
CaseConfig LoadCaseConfig(const std::string& filename);

}  // namespace bridgemc

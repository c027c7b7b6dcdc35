// Several vehicles in one crossing: which vehicle, in which lane, where it starts and how fast it
// drives. A case's `traffic` lists them (README, "Traffic"); without it the crossing has one
// vehicle, the case's, on the run's load path.
//
// Placement, for one run (a load path, a vehicle mass, a speed):
//  - traffic[0] leads: its foremost contact starts at x = -approach; every other vehicle starts
//    `offset` further back (offset_m), or `gap` behind the rearmost contact of the vehicle before
//    it in its lane (gap_m, or gap_s seconds at its own speed); the first of a lane without either
//    starts beside the leader (offset 0: side by side);
//  - a lane is a load path (1-based `lane`, or the run's path when absent); vehicles in one lane
//    share that lane's road profile, lanes have their own (independent) profiles;
//  - every vehicle drives at the run's speed unless it gives its own (speed_kmh), with the
//    acceleration of its own description;
//  - the approach is the largest run-up any vehicle needs beyond its own offset (or
//    solver.approach), so that every vehicle has had its run-up when it reaches the deck.
// Invariant: one vehicle at offset 0 gives exactly the arithmetic of a crossing without traffic,
// so a case without `traffic` keeps its bits.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "bridgemc/motion.hpp"
#include "bridgemc/solver_config.hpp"
#include "bridgemc/vehicle_config.hpp"
#include "bridgemc/vehicle_model.hpp"

namespace bridgemc {

struct TrafficEntry {
  VehicleConfig vehicle;     // its description
  bool own_vehicle = false;  // given here (false: the case's vehicle, with the run's mass)
  int lane = 0;              // 1-based load path; 0: the run's path
  // Where it starts: at most one of these (none: 0 behind the leader, side by side).
  double offset_m = std::numeric_limits<double>::quiet_NaN();
  double gap_m = std::numeric_limits<double>::quiet_NaN();
  double gap_s = std::numeric_limits<double>::quiet_NaN();
  double speed_kmh = 0;  // 0: the run's speed

  bool IsValid(std::string* error) const;  // fields named from "traffic[i]." by the caller
};

// One vehicle of a run, placed.
struct PlacedVehicle {
  VehicleModel model;
  double path_y = 0;  // its centreline (m)
  int lane = 0;       // 0 .. lanes-1, in order of first appearance (0: the leader's)
  double offset = 0;  // m its foremost contact starts behind the leader's
  double speed = 0;   // m/s; 0: the run's speed
  double run_up = 0;  // s, VehicleRunUpTime (with solver.approach "auto")
};

class Traffic {
 public:
  Traffic() = default;
  // One vehicle on path_y: the crossing without traffic.
  Traffic(VehicleModel vehicle, double path_y);
  // `entries` placed for the run's path, speed (m/s; used only when speed_dependent()) and the
  // case's vehicle `base` (its mass already the run's). Throws ConfigError naming the field.
  Traffic(const std::vector<TrafficEntry>& entries, const VehicleConfig& base,
          const std::vector<double>& lane_y, double run_path_y, double run_speed);

  const std::vector<PlacedVehicle>& vehicles() const { return vehicles_; }
  int lanes() const { return lanes_; }
  // Some offset or speed depends on the run's speed (gap_s, own speeds): such a crossing is made
  // for one speed.
  bool speed_dependent() const { return speed_dependent_; }
  double design_speed() const { return design_speed_; }

  // Fills every vehicle's run_up (VehicleRunUpTime; throws ConfigError for an undamped mode),
  // once: a traffic placed by CaseConfig::TrafficFor comes to its Crossing with them.
  void ComputeRunUps();
  // Replaces vehicle v's model, its placement and run-up kept (a vehicle drawn per sample: its
  // run-up stays the configured vehicle's, so that the lanes of a batch start together).
  void SetModel(int v, VehicleModel model) { vehicles_.at(v).model = std::move(model); }
  Motion MotionOf(int v, double run_speed) const;
  // Road driven before the deck by the leader: solver.approach, or (solver.approach_auto) the
  // largest of speed_v x run_up_v - offset_v, at least 0.
  double Approach(double run_speed, const SolverConfig& solver) const;
  // Time steps until every vehicle has left a deck of length L after an approach (the tail
  // added), in double.
  double Steps(double run_speed, double approach, double L, double dt, double tail) const;
  // Whether every vehicle leaves the deck before it stops; if not, *which is the first that
  // does not.
  bool Leaves(double run_speed, double approach, double L, int* which) const;
  // Vehicles of one lane keep their order: whether one reaches the vehicle ahead of it in its
  // lane (its foremost contact at the other's rearmost) before it has left a deck of length L.
  // If so, which (*follower behind *ahead), when (*t, s into the run) and where (*x, the
  // follower's front, m). A traffic that keeps its places (one speed and acceleration) never
  // does.
  bool Overtakes(double run_speed, double approach, double L, int* follower, int* ahead, double* t,
                 double* x) const;
  // Throws ConfigError naming the follower's traffic entry when Overtakes.
  void RequireOrder(double run_speed, double approach, double L) const;
  // The leader's front positions (m) the quasi-static reference is taken over: from where the
  // first vehicle reaches the deck to where the last has left it.
  void LeaderRange(double run_speed, double approach, double L, double* start, double* end) const;
  // Every vehicle's foremost contact when the leader's is at x_lead.
  void FrontsAt(double x_lead, double run_speed, double approach, double* fronts) const;
  // The road the traffic covers from the leader's front back (m): max offset + length.
  double SpanBehindLeader() const;

 private:
  std::vector<PlacedVehicle> vehicles_;
  int lanes_ = 1;
  bool speed_dependent_ = false;
  double design_speed_ = 0;
  bool common_motion_ = true;  // every vehicle at the run's speed and the leader's acceleration
  bool run_ups_ = false;       // ComputeRunUps has filled run_up
};

// The vehicles of a traffic as one vehicle: block-diagonal matrices, contacts appended (labels
// "<vehicle>/<wheel>", 1-based, when there are several), behind_front measured within each.
VehicleModel CombineVehicles(const Traffic& traffic, std::vector<int>* vehicle_of_contact);

}  // namespace bridgemc

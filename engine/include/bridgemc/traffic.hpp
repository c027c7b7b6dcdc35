// Several vehicles in one crossing: which vehicle, in which lane, where it starts and how fast it
// drives. A case's `traffic` lists them (README, "Traffic"); without it the crossing has one
// vehicle, the case's, on the run's load path.
//
// Placement, for one run (a load path, a vehicle mass, a speed):
//  - a vehicle drives forward (towards larger x, entering at x = 0) or backward (entering at the
//    deck's far end, x = extent, towards smaller x; its left is then at smaller y). Each vehicle
//    is placed along its own travel coordinate s: s = x forward, s = extent - x backward, so
//    that in s every vehicle enters the deck at s = 0 and has left it at s = extent + length, and
//    everything below (offsets, gaps, run-ups, order) reads the same for both directions;
//  - traffic[0] leads: its foremost contact starts at s = -approach; every other vehicle starts
//    `offset` further back (offset_m), or `gap` behind the rearmost contact of the vehicle before
//    it in its lane (gap_m, or gap_s seconds at its own speed), or where its front meets the
//    leader's at x = meet_at_m (a vehicle of the other direction at the leader's motion: the
//    offset 2 x - extent, negative when they meet before the middle: it then starts ahead of the
//    leader, on its own side); the first of a lane without any starts beside the leader (offset
//    0: side by side, or, driving the other way, as far from its end as the leader from its);
//  - a lane is a load path (1-based `lane`, or the run's path when absent) driven one way:
//    vehicles in one lane share that lane's road profile and direction, lanes have their own
//    (independent) profiles;
//  - every vehicle drives at the run's speed unless it gives its own (speed_kmh), with the
//    acceleration of its own description;
//  - the approach is the largest run-up any vehicle needs beyond its own offset (or
//    solver.approach), so that every vehicle has had its run-up when it reaches the deck.
// Invariant: one vehicle at offset 0 gives exactly the arithmetic of a crossing without traffic,
// so a case without `traffic` keeps its bits.
#pragma once

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "bridgemc/motion.hpp"
#include "bridgemc/solver_config.hpp"
#include "bridgemc/vehicle_config.hpp"
#include "bridgemc/vehicle_model.hpp"

namespace bridgemc {

// Which way a vehicle drives along x.
enum class Direction { kForward, kBackward };
std::string DirectionName(Direction d);
Direction DirectionFromName(const std::string& name, const std::string& field);

struct TrafficEntry {
  VehicleConfig vehicle;     // its description
  bool own_vehicle = false;  // given here (false: the case's vehicle, with the run's mass)
  int lane = 0;              // 1-based load path; 0: the run's path
  Direction direction = Direction::kForward;
  // Where it starts: at most one of these (none: 0 behind the leader, side by side).
  double offset_m = std::numeric_limits<double>::quiet_NaN();
  double gap_m = std::numeric_limits<double>::quiet_NaN();
  double gap_s = std::numeric_limits<double>::quiet_NaN();
  double meet_at_m = std::numeric_limits<double>::quiet_NaN();  // x where its front meets the
                                                                // leader's (the other direction)
  double speed_kmh = 0;                                         // 0: the run's speed

  bool IsValid(std::string* error) const;  // fields named from "traffic[i]." by the caller
};

// One vehicle of a run, placed.
struct PlacedVehicle {
  VehicleModel model;
  double path_y = 0;  // its centreline (m)
  int lane = 0;       // 0 .. lanes-1, in order of first appearance (0: the leader's)
  Direction direction = Direction::kForward;
  // m its foremost contact starts behind the leader's, in travel coordinates (negative: ahead,
  // only for a vehicle of the other direction that meets the leader before the middle)
  double offset = 0;
  double speed = 0;   // m/s; 0: the run's speed
  double run_up = 0;  // s, VehicleRunUpTime (with solver.approach "auto")
};

class Traffic {
 public:
  Traffic() = default;
  // One vehicle on path_y: the crossing without traffic.
  Traffic(VehicleModel vehicle, double path_y);
  // `entries` placed for the run's path, speed (m/s; used only when speed_dependent()) and the
  // case's vehicle `base` (its mass already the run's) on a deck of this extent (m, where the
  // backward vehicles enter). Throws ConfigError naming the field.
  Traffic(const std::vector<TrafficEntry>& entries, const VehicleConfig& base,
          const std::vector<double>& lane_y, double run_path_y, double run_speed, double extent);

  const std::vector<PlacedVehicle>& vehicles() const { return vehicles_; }
  int lanes() const { return lanes_; }
  // The deck's extent the backward vehicles enter at.
  double extent() const { return extent_; }
  // Where on the deck (x, m) a point of vehicle v stands at travel coordinate s:
  // x = Origin(v) + Sign(v) s, s forward, extent - s backward (its own inverse). The one mapping
  // from travel coordinates to x (the crossing's tables copy Origin and Sign per contact).
  double Sign(int v) const { return vehicles_[v].direction == Direction::kForward ? 1.0 : -1.0; }
  double Origin(int v) const {
    return vehicles_[v].direction == Direction::kForward ? 0.0 : extent_;
  }
  double DeckX(int v, double s) const { return std::fma(Sign(v), s, Origin(v)); }
  // Some offset or speed depends on the run's speed (gap_s, own speeds): such a crossing is made
  // for one speed.
  bool speed_dependent() const { return speed_dependent_; }
  double design_speed() const { return design_speed_; }

  // Fills every vehicle's run_up (VehicleRunUpTime; throws ConfigError for an undamped mode),
  // once: a traffic placed by CaseConfig::TrafficFor comes to its Crossing with them.
  // `axles_shared`: the road's wheel tracks share one profile (VehicleRunUpTime).
  void ComputeRunUps(bool axles_shared, const RunUpRule& rule);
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
  // follower's front on the deck, m). A traffic that keeps its places (one speed and acceleration)
  // never does.
  bool Overtakes(double run_speed, double approach, double L, int* follower, int* ahead, double* t,
                 double* x) const;
  // Throws ConfigError naming the follower's traffic entry when Overtakes.
  void RequireOrder(double run_speed, double approach, double L) const;
  // The leader's front positions (m, its travel coordinate) the quasi-static reference is taken
  // over: from where the first vehicle reaches the deck to where the last has left it.
  void LeaderRange(double run_speed, double approach, double L, double* start, double* end) const;
  // Every vehicle's foremost contact (its travel coordinate) when the leader's is at x_lead.
  void FrontsAt(double x_lead, double run_speed, double approach, double* fronts) const;
  // The road the traffic covers from the leader's front back (m): max offset + length.
  double SpanBehindLeader() const;

 private:
  // The offset that puts p's front at e.meet_at_m when the leader's is (f: the entry's field).
  double MeetingOffset(const TrafficEntry& e, const std::string& f, const PlacedVehicle& p) const;

  std::vector<PlacedVehicle> vehicles_;
  int lanes_ = 1;
  bool speed_dependent_ = false;
  double design_speed_ = 0;
  bool common_motion_ = true;  // every vehicle at the run's speed and the leader's acceleration
  double extent_ = 0;
  bool run_ups_ = false;  // ComputeRunUps has filled run_up
};

// The vehicles of a traffic as one vehicle: block-diagonal matrices, contacts appended (labels
// "<vehicle>/<wheel>", 1-based, when there are several), behind_front measured within each.
VehicleModel CombineVehicles(const Traffic& traffic, std::vector<int>* vehicle_of_contact);

}  // namespace bridgemc

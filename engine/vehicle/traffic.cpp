#include "bridgemc/traffic.hpp"

#include <algorithm>
#include <cmath>

#include "bridgemc/config_error.hpp"
#include "bridgemc/enum_names.hpp"
#include "bridgemc/limits.hpp"
#include "bridgemc/validation.hpp"

namespace bridgemc {

namespace {
constexpr EnumName<Direction> kDirections[] = {{Direction::kForward, "forward"},
                                               {Direction::kBackward, "backward"}};
}  // namespace

std::string DirectionName(Direction d) { return NameIn(kDirections, d); }
Direction DirectionFromName(const std::string& name, const std::string& field) {
  return ParseIn(kDirections, name, field);
}

bool TrafficEntry::IsValid(std::string* error) const {
  std::string sub;
  if (own_vehicle && !vehicle.IsValid(&sub)) return Fail(error, "vehicle" + sub.substr(7));
  const int given =
      !std::isnan(offset_m) + !std::isnan(gap_m) + !std::isnan(gap_s) + !std::isnan(meet_at_m);
  if (given > 1)
    return Fail(error, std::string(!std::isnan(offset_m) ? "offset_m"
                                   : !std::isnan(gap_m)  ? "gap_m"
                                                         : "gap_s") +
                           ": give at most one of offset_m, gap_m, gap_s and meet_at_m");
  if (!std::isnan(meet_at_m) && !std::isfinite(meet_at_m))
    return Fail(error, "meet_at_m: must be a finite x on the deck (m), got " + Num(meet_at_m));
  if (!std::isnan(offset_m) && !(offset_m >= 0 && offset_m <= limits::kMaxTrafficOffset))
    return Fail(error, "offset_m: must be >= 0 (behind the leader) and <= " +
                           Num(limits::kMaxTrafficOffset) + " m, got " + Num(offset_m));
  if (!std::isnan(gap_m) && !(gap_m > 0 && gap_m <= limits::kMaxTrafficOffset))
    return Fail(error,
                "gap_m: must be > 0 (a gap of 0 or less puts the vehicle on the one "
                "ahead) and <= " +
                    Num(limits::kMaxTrafficOffset) + " m, got " + Num(gap_m));
  if (!std::isnan(gap_s) && !(gap_s > 0 && gap_s <= limits::kMaxTrafficGapS))
    return Fail(error,
                "gap_s: must be > 0 (a gap of 0 or less puts the vehicle on the one "
                "ahead) and <= " +
                    Num(limits::kMaxTrafficGapS) + " s, got " + Num(gap_s));
  if (!(speed_kmh >= 0 && speed_kmh <= limits::kMaxSpeedKmh))
    return Fail(error, "speed_kmh: must be >= 0 (0: the run's speed) and <= " +
                           Num(limits::kMaxSpeedKmh) + ", got " + Num(speed_kmh));
  return true;
}

Traffic::Traffic(VehicleModel vehicle, double path_y) {
  PlacedVehicle p;
  p.model = std::move(vehicle);
  p.path_y = path_y;
  vehicles_.push_back(std::move(p));
}

Traffic::Traffic(const std::vector<TrafficEntry>& entries, const VehicleConfig& base,
                 const std::vector<double>& lane_y, double run_path_y, double run_speed,
                 double extent)
    : extent_(extent) {
  std::vector<double> paths;  // distinct lanes' y, in order of first appearance
  std::vector<int> last_in_lane, first_in_lane;
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const TrafficEntry& e = entries[i];
    const std::string f = "traffic[" + std::to_string(i) + "].";
    PlacedVehicle p;
    p.model = BuildVehicle(e.own_vehicle ? e.vehicle : base);
    if (e.lane > static_cast<int>(lane_y.size()) || e.lane < 0)
      throw ConfigError(f + "lane", "there are only " + std::to_string(lane_y.size()) +
                                        " load paths (lanes are 1-based)");
    p.path_y = e.lane > 0 ? lane_y[e.lane - 1] : run_path_y;
    p.direction = e.direction;
    int lane = 0;
    while (lane < static_cast<int>(paths.size()) && paths[lane] != p.path_y) ++lane;
    if (lane == static_cast<int>(paths.size())) {
      paths.push_back(p.path_y), last_in_lane.push_back(-1);
      first_in_lane.push_back(static_cast<int>(i));
    }
    p.lane = lane;
    // A lane is driven one way: two vehicles of one lane meeting head-on would drive through
    // each other.
    if (const int first = first_in_lane[lane];
        first != static_cast<int>(i) && vehicles_[first].direction != p.direction)
      throw ConfigError(f + "direction",
                        "\"" + DirectionName(p.direction) + "\" in the lane at y = " +
                            Num(p.path_y) + " m, which traffic[" + std::to_string(first) +
                            "] drives \"" + DirectionName(vehicles_[first].direction) +
                            "\": a lane is driven one way (give it another lane)");
    if (e.speed_kmh > 0) p.speed = e.speed_kmh / 3.6, speed_dependent_ = true;
    const double own_speed = p.speed > 0 ? p.speed : run_speed;
    const int ahead = last_in_lane[lane];
    if (!std::isnan(e.gap_m) || !std::isnan(e.gap_s)) {
      if (ahead < 0)
        throw ConfigError(f + (std::isnan(e.gap_m) ? "gap_s" : "gap_m"),
                          "no vehicle is ahead of this one in its lane");
      double gap = e.gap_m;
      if (std::isnan(gap)) gap = e.gap_s * own_speed, speed_dependent_ = true;
      p.offset = vehicles_[ahead].offset + vehicles_[ahead].model.length() + gap;
    } else if (!std::isnan(e.offset_m)) {
      p.offset = e.offset_m;
    } else if (!std::isnan(e.meet_at_m)) {
      p.offset = MeetingOffset(e, f, p);
    }
    if (i == 0 && p.offset != 0)
      throw ConfigError(f + "offset_m", "the first vehicle leads: its offset is 0");
    // Vehicles of one lane may not overlap: [offset, offset + length] apart.
    for (std::size_t k = 0; k < vehicles_.size(); ++k) {
      const PlacedVehicle& o = vehicles_[k];
      if (o.lane != lane) continue;
      const bool apart =
          p.offset > o.offset + o.model.length() || o.offset > p.offset + p.model.length();
      if (!apart)
        throw ConfigError(f + (std::isnan(e.offset_m) ? "lane" : "offset_m"),
                          "puts vehicle " + std::to_string(i) + " on vehicle " + std::to_string(k) +
                              " in the same lane (y = " + Num(p.path_y) +
                              " m): give it a gap_m or an offset_m clear of it");
    }
    if (p.speed > 0) common_motion_ = false;
    last_in_lane[lane] = static_cast<int>(vehicles_.size());
    vehicles_.push_back(std::move(p));
  }
  if (vehicles_.empty()) throw ConfigError("traffic", "must hold at least one vehicle");
  for (const auto& v : vehicles_)
    if (v.model.acceleration != vehicles_[0].model.acceleration) common_motion_ = false;
  // Vehicles that do not keep their places (own speeds, other accelerations) meet where the run's
  // speed decides.
  if (!common_motion_) speed_dependent_ = true;
  lanes_ = static_cast<int>(paths.size());
  design_speed_ = run_speed;
}

double Traffic::MeetingOffset(const TrafficEntry& e, const std::string& f,
                              const PlacedVehicle& p) const {
  if (vehicles_.empty())
    throw ConfigError(f + "meet_at_m",
                      "the first vehicle leads: give meet_at_m to one that meets it");
  const PlacedVehicle& lead = vehicles_[0];
  if (p.direction == lead.direction)
    throw ConfigError(f + "meet_at_m",
                      "meets traffic[0], which drives the same way (\"" +
                          DirectionName(p.direction) +
                          "\"): give it \"direction\" the other way, or place it by offset_m");
  // Both at the leader's speed profile: each has driven the same distance when the fronts meet,
  // so the meeting point is the middle of their starts, whatever the speed and the run-up.
  if (p.speed > 0 || lead.speed > 0 || p.model.acceleration != lead.model.acceleration)
    throw ConfigError(f + "meet_at_m",
                      "needs the vehicle and traffic[0] at one speed and acceleration (the run's); "
                      "with speeds of their own the meeting point depends on the run-up: place it "
                      "by offset_m");
  if (!(e.meet_at_m >= 0 && e.meet_at_m <= extent_))
    throw ConfigError(f + "meet_at_m", "must be on the deck, 0 <= x <= " + Num(extent_) +
                                           " m, got " + Num(e.meet_at_m));
  // Travel coordinates at the meeting: the leader's s = DeckX(0, x) (the mapping is its own
  // inverse), this one's, driving the other way, extent - s; its offset is how far it is behind
  // the leader's then.
  const double s_lead = DeckX(0, e.meet_at_m);
  const double s_own = extent_ - s_lead;
  return s_lead - s_own;
}

void Traffic::ComputeRunUps(bool axles_shared, const RunUpRule& rule) {
  if (run_ups_) return;
  for (auto& v : vehicles_) v.run_up = VehicleRunUpTime(v.model, axles_shared, rule);
  run_ups_ = true;
}

Motion Traffic::MotionOf(int v, double run_speed) const {
  const PlacedVehicle& p = vehicles_[v];
  return {p.speed > 0 ? p.speed : run_speed, p.model.acceleration};
}

double Traffic::Approach(double run_speed, const SolverConfig& solver) const {
  if (!solver.approach_auto) return solver.approach;
  double a = 0;
  for (std::size_t v = 0; v < vehicles_.size(); ++v) {
    const PlacedVehicle& p = vehicles_[v];
    a = std::max(a, MotionOf(static_cast<int>(v), run_speed).v0 * p.run_up - p.offset);
  }
  return a;
}

double Traffic::Steps(double run_speed, double approach, double L, double dt, double tail) const {
  double steps = 0;
  for (std::size_t v = 0; v < vehicles_.size(); ++v) {
    const PlacedVehicle& p = vehicles_[v];
    // The one-vehicle expression, L + length + approach, for the leader (offset 0).
    const double distance = L + p.model.length() + approach + p.offset;
    steps = std::max(steps, RunSteps(MotionOf(static_cast<int>(v), run_speed), distance, dt, tail));
  }
  return steps;
}

bool Traffic::Leaves(double run_speed, double approach, double L, int* which) const {
  for (std::size_t v = 0; v < vehicles_.size(); ++v) {
    const PlacedVehicle& p = vehicles_[v];
    if (!MotionOf(static_cast<int>(v), run_speed)
             .Reaches(L + p.model.length() + approach + p.offset)) {
      if (which) *which = static_cast<int>(v);
      return false;
    }
  }
  return true;
}

bool Traffic::Overtakes(double run_speed, double approach, double L, int* follower, int* ahead,
                        double* when, double* where) const {
  if (common_motion_) return false;
  const int n = static_cast<int>(vehicles_.size());
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < n; ++k) {
      const PlacedVehicle &f = vehicles_[i], &a = vehicles_[k];
      if (i == k || f.lane != a.lane || !(f.offset > a.offset)) continue;
      // The gap from the follower's front to the leader's rear, piecewise quadratic in t (each
      // motion is quadratic until it stops): its least value over [0, T], T when the follower
      // has left the deck, is at an end, at a stop or where the speeds are equal.
      const Motion mf = MotionOf(i, run_speed), ma = MotionOf(k, run_speed);
      const double T = mf.TimeTo(approach + f.offset + L + f.model.length());
      if (!std::isfinite(T)) continue;  // it stops on the deck: Leaves refuses that
      auto gap = [&](double t) {
        return (f.offset - a.offset - a.model.length()) + ma.Distance(t) - mf.Distance(t);
      };
      std::vector<double> ts = {0.0, T};
      if (mf.a < 0) ts.push_back(mf.v0 / -mf.a);
      if (ma.a < 0) ts.push_back(ma.v0 / -ma.a);
      if (ma.a != mf.a) ts.push_back((mf.v0 - ma.v0) / (ma.a - mf.a));
      for (double t : ts) {
        if (!(t >= 0 && t <= T)) continue;
        if (gap(t) < 0) {
          // The first time it closes: bisect between 0 (a positive gap) and t.
          double lo = 0, hi = t;
          for (int it = 0; it < 60; ++it) {
            const double mid = 0.5 * (lo + hi);
            (gap(mid) < 0 ? hi : lo) = mid;
          }
          *follower = i, *ahead = k, *when = hi;
          *where = DeckX(i, -approach - f.offset + mf.Distance(hi));
          return true;
        }
      }
    }
  }
  return false;
}

void Traffic::RequireOrder(double run_speed, double approach, double L) const {
  int f = 0, a = 0;
  double t = 0, x = 0;
  if (!Overtakes(run_speed, approach, L, &f, &a, &t, &x)) return;
  const Motion mf = MotionOf(f, run_speed), ma = MotionOf(a, run_speed);
  throw ConfigError(
      "traffic[" + std::to_string(f) + "]",
      "at " + Num(mf.v0 * 3.6) + " km/h it reaches traffic[" + std::to_string(a) + "] (" +
          Num(ma.v0 * 3.6) + " km/h) ahead of it in its lane " + Num(t) +
          " s into the run, its front at x = " + Num(x) +
          " m, before it has left the deck: vehicles of one lane keep their order (one would "
          "drive through the other); give it the speed of the one ahead, a larger gap, or "
          "another lane");
}

double Traffic::SpanBehindLeader() const {
  double s = 0;
  for (const auto& p : vehicles_) s = std::max(s, p.offset + p.model.length());
  return s;
}

void Traffic::LeaderRange(double run_speed, double approach, double L, double* start,
                          double* end) const {
  if (common_motion_) {
    // Every vehicle keeps its place behind the leader: the leader enters first (or a vehicle of
    // the other direction ahead of it, offset < 0), and the last leaves when the leader is
    // L + (offset + length) on.
    *start = 0;
    for (const auto& p : vehicles_) *start = std::min(*start, p.offset);
    *end = L + SpanBehindLeader();  // one vehicle: L + its length, as before traffic
    return;
  }
  // In time: the first front at x = 0, the last rear at x = L; the leader's front then.
  const Motion lead = MotionOf(0, run_speed);
  double t0 = std::numeric_limits<double>::infinity(), t1 = 0;
  for (std::size_t v = 0; v < vehicles_.size(); ++v) {
    const PlacedVehicle& p = vehicles_[v];
    const Motion m = MotionOf(static_cast<int>(v), run_speed);
    t0 = std::min(t0, m.TimeTo(approach + p.offset));
    t1 = std::max(t1, m.TimeTo(approach + p.offset + L + p.model.length()));
  }
  *start = std::min(0.0, -approach + lead.Distance(t0));
  *end = -approach + lead.Distance(t1);
}

void Traffic::FrontsAt(double x_lead, double run_speed, double approach, double* fronts) const {
  if (common_motion_) {
    for (std::size_t v = 0; v < vehicles_.size(); ++v) fronts[v] = x_lead - vehicles_[v].offset;
    return;
  }
  // The time at which the leader is at x_lead (before its start: extrapolated at its speed).
  const Motion lead = MotionOf(0, run_speed);
  const double d = x_lead + approach;
  const double t = d >= 0 ? lead.TimeTo(d) : d / lead.v0;
  for (std::size_t v = 0; v < vehicles_.size(); ++v) {
    const Motion m = MotionOf(static_cast<int>(v), run_speed);
    const double start = -approach - vehicles_[v].offset;
    fronts[v] = t >= 0 ? start + m.Distance(t) : start + m.v0 * t;
  }
}

VehicleModel CombineVehicles(const Traffic& traffic, std::vector<int>* vehicle_of_contact) {
  const auto& vs = traffic.vehicles();
  vehicle_of_contact->clear();
  if (vs.size() == 1) {
    vehicle_of_contact->assign(vs[0].model.contacts.size(), 0);
    return vs[0].model;
  }
  int n = 0;
  for (const auto& v : vs) n += v.model.dof_count();
  VehicleModel m;
  m.name = std::to_string(vs.size()) + " vehicles";
  m.M = m.C = m.K = Eigen::MatrixXd::Zero(n, n);
  int at = 0;
  for (std::size_t i = 0; i < vs.size(); ++i) {
    const VehicleModel& v = vs[i].model;
    const int k = v.dof_count();
    m.M.block(at, at, k, k) = v.M;
    m.C.block(at, at, k, k) = v.C;
    m.K.block(at, at, k, k) = v.K;
    for (const auto& d : v.dof_names) m.dof_names.push_back(std::to_string(i + 1) + "/" + d);
    for (SuspensionElement e : v.suspensions) {
      e.label = std::to_string(i + 1) + "/" + e.label;
      Eigen::VectorXd g = Eigen::VectorXd::Zero(n);
      g.segment(at, k) = e.g;
      e.g = std::move(g);
      m.suspensions.push_back(std::move(e));
    }
    for (VehicleContact c : v.contacts) {
      c.label = std::to_string(i + 1) + "/" + c.label;
      if (c.dof >= 0) c.dof += at;
      m.contacts.push_back(c);
      vehicle_of_contact->push_back(static_cast<int>(i));
    }
    m.weight += v.weight;
    m.frequencies_hz.insert(m.frequencies_hz.end(), v.frequencies_hz.begin(),
                            v.frequencies_hz.end());
    at += k;
  }
  std::sort(m.frequencies_hz.begin(), m.frequencies_hz.end());
  return m;
}

}  // namespace bridgemc

#include "bridgemc/case_config.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <sstream>
#include <unordered_set>

#include "bridgemc/config_error.hpp"
#include "bridgemc/input_file.hpp"
#include "bridgemc/limits.hpp"
#include "bridgemc/motion.hpp"
#include "bridgemc/validation.hpp"
#include "bridgemc/vehicle_library.hpp"
#include "bridgemc/vehicle_model.hpp"

namespace bridgemc {

namespace {

std::vector<EvalPoint> ReadPoints(const Json& j, const std::string& path, const DeckConfig& deck,
                                  int* girders_out) {
  if (j.is_object()) {
    ObjectReader r(j, path);
    const int girders = r.Integer("girders");
    r.Finish();
    *girders_out = girders;
    if (girders < 1) throw ConfigError(path + ".girders", "must be >= 1");
    if (girders * static_cast<long>(deck.spans.size()) > limits::kMaxPoints)
      throw ConfigError(path + ".girders", "girders x spans must be <= " +
                                               std::to_string(limits::kMaxPoints) + " points");
    return GirderPoints(deck, girders);
  }
  if (!j.is_array()) throw ConfigError(path, "must be an array of points or {\"girders\": n}");
  if (j.empty())
    throw ConfigError(path,
                      "must hold at least one point (leave the key out for the default "
                      "girder points)");
  if (j.size() > static_cast<std::size_t>(limits::kMaxPoints))
    throw ConfigError(path, std::to_string(j.size()) +
                                " points, must be <= " + std::to_string(limits::kMaxPoints));
  std::vector<EvalPoint> points;
  for (std::size_t i = 0; i < j.size(); ++i) {
    ObjectReader r(j[i], IndexPath(path, i));
    EvalPoint p;
    p.label = r.String("label");
    p.x = r.Number("x");
    p.y = r.Number("y");
    r.Finish();
    points.push_back(p);
  }
  return points;
}

std::vector<LoadPath> ReadLoadPaths(const Json& j, const std::string& path) {
  if (!j.is_array()) throw ConfigError(path, "must be an array");
  if (j.empty())
    throw ConfigError(path,
                      "must hold at least one path (leave the key out for the paper's "
                      "three)");
  if (j.size() > static_cast<std::size_t>(limits::kMaxLoadPaths))
    throw ConfigError(path, std::to_string(j.size()) +
                                " paths, must be <= " + std::to_string(limits::kMaxLoadPaths));
  std::vector<LoadPath> paths;
  for (std::size_t i = 0; i < j.size(); ++i) {
    ObjectReader r(j[i], IndexPath(path, i));
    LoadPath p;
    p.name = "case " + std::to_string(i + 1);
    r.Optional("name", &p.name);
    if (std::string why; !NameIsValid(p.name, r.Path("name"), &why)) throw ConfigError(why);
    p.y = r.Number("y");
    r.Finish();
    paths.push_back(p);
  }
  return paths;
}

RunConfig ReadRun(ObjectReader r) {
  RunConfig run;
  r.Optional("speed_kmh", &run.speed_kmh);
  r.Optional("load_case", &run.load_case);
  r.Finish();
  return run;
}

}  // namespace

std::vector<EvalPoint> GirderPoints(const DeckConfig& deck, int girders) {
  std::vector<EvalPoint> points;
  // A deck with girders has its own: one point over each girder's axis.
  const std::vector<Girder>& own = deck.fe.girders;
  if (deck.model == DeckModel::kFiniteElement && !own.empty())
    girders = static_cast<int>(own.size());
  double x0 = 0;
  for (std::size_t s = 0; s < deck.spans.size(); ++s) {
    for (int g = 1; g <= girders; ++g) {
      EvalPoint p;
      // Appended piece by piece: GCC 12 warns falsely (-Wrestrict) on "S" + std::string&&.
      p.label = "S";
      p.label += std::to_string(s + 1);
      p.label += 'G';
      p.label += std::to_string(g);
      p.y = own.empty() || deck.model != DeckModel::kFiniteElement
                ? (g - 0.5) * deck.width / girders
                : own[static_cast<std::size_t>(g - 1)].y;
      p.x = deck.LineStart(p.y) + x0 + 0.5 * deck.spans[s];
      points.push_back(p);
    }
    x0 += deck.spans[s];
  }
  return points;
}

std::vector<LoadPath> PaperLoadPaths(double width) {
  return {{"case 1", width / 10}, {"case 2", 3 * width / 10}, {"case 3", width / 2}};
}

bool RunConfig::IsValid(std::string* error) const {
  if (!std::isfinite(speed_kmh) || speed_kmh <= 0) return Fail(error, "run.speed_kmh: must be > 0");
  if (load_case < 1) return Fail(error, "run.load_case: must be >= 1");
  return true;
}

Traffic CaseConfig::TrafficFor(const VehicleConfig& base, double path_y, double speed_kmh) const {
  Traffic t;
  if (traffic.empty()) {
    t = Traffic(BuildVehicle(base), path_y);
  } else {
    std::vector<double> lane_y;
    for (const LoadPath& p : load_paths) lane_y.push_back(p.y);
    t = Traffic(traffic, base, lane_y, path_y, speed_kmh / 3.6, deck.extent());
  }
  if (solver.approach_auto) t.ComputeRunUps(!road.two_tracks(), solver.run_up);
  return t;
}

namespace {
// The run's load path, for the sizes of a run (which lane is which does not change them).
double RunPathY(const CaseConfig& c) {
  const int k = c.run.load_case;
  return k >= 1 && k <= static_cast<int>(c.load_paths.size()) ? c.load_paths[k - 1].y : 0.0;
}
}  // namespace

double ApproachFor(const CaseConfig& c, const VehicleConfig& vehicle, double speed_kmh) {
  if (!c.solver.approach_auto) return c.solver.approach;
  return c.TrafficFor(vehicle, RunPathY(c), speed_kmh).Approach(speed_kmh / 3.6, c.solver);
}

double RoadCover(const CaseConfig& c) {
  const Traffic t = c.TrafficFor(c.vehicle, RunPathY(c), c.run.speed_kmh);
  const double approach = t.Approach(c.run.speed_kmh / 3.6, c.solver);
  // One vehicle: approach, deck and its length, as before traffic existed.
  if (c.traffic.empty()) return approach + c.deck.extent() + c.vehicle.Length();
  // Several: from the rearmost wheel's start to the leader's front when the last has left, so
  // that no two wheels of a lane ever stand one period apart.
  double start = 0, end = 0;
  t.LeaderRange(c.run.speed_kmh / 3.6, approach, c.deck.extent(), &start, &end);
  return approach + end + t.SpanBehindLeader();
}

double PlannedSteps(const CaseConfig& c, const VehicleConfig& vehicle, double speed_kmh) {
  const Traffic t = c.TrafficFor(vehicle, RunPathY(c), speed_kmh);
  const double v = speed_kmh / 3.6;
  return t.Steps(v, t.Approach(v, c.solver), c.deck.extent(), c.solver.dt, c.solver.tail);
}

bool RunSizeIsValid(const CaseConfig& c, double speed_kmh, const std::string& field,
                    std::string* error) {
  namespace lim = limits;
  if (!Positive(speed_kmh)) return Fail(error, field + ": must be > 0");
  if (!AtMost(error, field, speed_kmh, lim::kMaxSpeedKmh, "km/h", "beyond any road vehicle"))
    return false;
  double approach = 0;
  Traffic t;
  const double v = speed_kmh / 3.6;
  try {
    t = c.TrafficFor(c.vehicle, RunPathY(c), speed_kmh);
    approach = t.Approach(v, c.solver);
  } catch (const ConfigError& e) {
    return Fail(error, e.what());
  }
  if (!(approach <= lim::kMaxApproach))
    return Fail(error, field + ": the run-up at " + Num(speed_kmh) + " km/h is " + Num(approach) +
                           " m, must be <= " + Num(lim::kMaxApproach) +
                           " m (give solver.approach in m)");
  int stops = 0;
  if (!t.Leaves(v, approach, c.deck.length(), &stops)) {
    const PlacedVehicle& p = t.vehicles()[stops];
    const Motion motion = t.MotionOf(stops, v);
    const double distance = c.deck.length() + p.model.length() + approach + p.offset;
    return Fail(error, field + ": at " + Num(speed_kmh) +
                           " km/h with vehicle.acceleration_mps2 = " + Num(motion.a) +
                           " the vehicle stops after " +
                           Num(motion.v0 * motion.v0 / (-2 * motion.a)) +
                           " m, before it has left the deck (" + Num(distance) +
                           " m: approach, deck and its own length)");
  }
  try {
    t.RequireOrder(v, approach, c.deck.length());
  } catch (const ConfigError& e) {
    return Fail(error, field + ": " + e.what());
  }
  // A vehicle that meets the leader before the middle starts ahead of it (offset < 0): a given
  // approach must still put it before its end of the deck.
  for (std::size_t k = 0; k < t.vehicles().size(); ++k) {
    if (!(approach + t.vehicles()[k].offset >= 0))
      return Fail(error, "solver.approach: " + Num(approach) + " m puts traffic[" +
                             std::to_string(k) + "] (placed by meet_at_m) " +
                             Num(-approach - t.vehicles()[k].offset) +
                             " m onto the deck at the start; give solver.approach >= " +
                             Num(-t.vehicles()[k].offset) + " m, or \"auto\"");
  }
  // A time step left to the tolerance is checked once it is chosen (ChooseSettings).
  if (c.solver.dt == 0) return true;
  const double steps = t.Steps(v, approach, c.deck.length(), c.solver.dt, c.solver.tail);
  if (!(steps <= lim::kMaxSteps))
    return Fail(error, field + ": " + Num(speed_kmh) +
                           " km/h with solver.dt = " + Num(c.solver.dt) + " s makes " + Num(steps) +
                           " time steps, must be <= " + Num(lim::kMaxSteps) +
                           " (raise the speed or solver.dt)");
  if (c.road.measured()) {
    // The wheels drive from the rearmost's start to the foremost's place at the last step; the
    // measured data must reach kProfileMargin beyond both (the series' ends are smoothed there).
    // Each vehicle from its rearmost contact's start to its front's place (travel coordinates),
    // on the deck.
    double lo = std::numeric_limits<double>::infinity(), hi = -approach;
    for (std::size_t k = 0; k < t.vehicles().size(); ++k) {
      const int i = static_cast<int>(k);
      const PlacedVehicle& p = t.vehicles()[k];
      const double a = t.DeckX(i, -approach - (p.offset + p.model.length())),
                   b = t.DeckX(
                       i, -approach - p.offset + t.MotionOf(i, v).Distance(steps * c.solver.dt));
      lo = std::min({lo, a, b});
      hi = std::max({hi, a, b});
    }
    const MeasuredProfile& p = c.road.profile;
    if (p.x.front() > lo - lim::kProfileMargin || p.x.back() < hi + lim::kProfileMargin)
      return Fail(error, "road.profile: at " + Num(speed_kmh) + " km/h (" + field +
                             ") the wheels drive from x = " + Num(lo) + " to " + Num(hi) +
                             " m; the measured stations cover " + Num(p.x.front()) + " to " +
                             Num(p.x.back()) + " m, and must reach " + Num(lim::kProfileMargin) +
                             " m beyond both");
  }
  return true;
}

void CaseConfig::ApplyDefaults() {
  if (load_paths.empty()) load_paths = PaperLoadPaths(deck.width);
  if (effects_given) {
    points.clear();
    for (const EffectConfig& e : effects) {
      if (e.kind == EffectKind::kDeflection) points.push_back({e.label, e.x, e.y});
    }
    return;
  }
  if (points.empty()) points = GirderPoints(deck, girders);
  std::vector<double> px, py;
  std::vector<std::string> labels;
  for (const EvalPoint& p : points) px.push_back(p.x), py.push_back(p.y), labels.push_back(p.label);
  effects = DefaultEffects(deck, px, py, labels, girders);
}

bool CaseConfig::IsValid(std::string* error) const {
  namespace lim = limits;
  if (!deck.IsValid(error)) return false;
  if (!vehicle.IsValid(error)) return false;
  if (!road.IsValid(error)) return false;
  if (!contact.IsValid(error)) return false;
  if (!solver.IsValid(error)) return false;
  if (!accuracy.IsValid(error)) return false;
  if (!run.IsValid(error)) return false;
  for (std::size_t i = 0; i < traffic.size(); ++i) {
    std::string sub;
    if (!traffic[i].IsValid(&sub)) return Fail(error, "traffic[" + std::to_string(i) + "]." + sub);
  }
  // The road's default period covers what the vehicle drives (its run-up included).
  double cover = 0;
  try {
    cover = RoadCover(*this);
  } catch (const ConfigError& e) {
    return Fail(error, e.what());
  }
  if (!road.IsValidFor(deck.length(), error, cover)) return false;
  if (!RunSizeIsValid(*this, run.speed_kmh, "run.speed_kmh", error)) return false;
  double span = vehicle.Length();
  // Explicit phases and a measured profile are one lane's road.
  bool several_lanes = false;
  for (const TrafficEntry& e : traffic)
    several_lanes = several_lanes || (e.lane > 0 && e.lane <= static_cast<int>(load_paths.size()) &&
                                      load_paths[e.lane - 1].y != RunPathY(*this));
  if (several_lanes && road.measured())
    return Fail(error,
                "road.profile: a measured profile is one lane's road; traffic in several lanes "
                "needs each lane's (not supported: use the random road)");
  if (several_lanes && !road.phases.empty())
    return Fail(error,
                "road.phases: explicit phases give one lane's road; traffic in several lanes "
                "draws each lane's from road.seed (drop road.phases)");
  if (!traffic.empty()) {
    try {
      span = TrafficFor(vehicle, RunPathY(*this), run.speed_kmh).SpanBehindLeader();
    } catch (const ConfigError& e) {
      return Fail(error, e.what());
    }
  }
  const double positions = (deck.length() + span) / solver.static_step;
  if (!(positions <= lim::kMaxStaticPositions))
    return Fail(error, "solver.static_step: " + Num(solver.static_step) + " m makes " +
                           Num(positions) +
                           " quasi-static positions, must be <= " + Num(lim::kMaxStaticPositions));
  const double L = deck.length();
  if (points.size() > static_cast<std::size_t>(lim::kMaxPoints))
    return Fail(error, "points: " + std::to_string(points.size()) +
                           " points, must be <= " + std::to_string(lim::kMaxPoints));
  std::unordered_set<std::string> labels;
  // Points derived from the deflection effects given are checked as those effects, by their
  // own paths (effects[i]), below.
  for (std::size_t i = 0; i < points.size() && !effects_given; ++i) {
    const std::string f = "points[" + std::to_string(i) + "]";
    const EvalPoint& p = points[i];
    if (p.label.empty()) return Fail(error, f + ".label: must not be empty");
    if (!LabelIsValid(p.label, f + ".label", error)) return false;
    if (!labels.insert(p.label).second)
      return Fail(error, f + ".label: \"" + p.label + "\" is used twice");
    if (!(p.x > 0 && p.x < L))
      return Fail(error, f + ".x: must be inside the deck, 0 < x < " + Num(L));
    double support = 0;
    for (std::size_t s = 0; s + 1 < deck.spans.size(); ++s) {
      support += deck.spans[s];
      if (std::abs(p.x - support) < 1e-6 * L)
        return Fail(error, f + ".x: lies on the support at x = " + Num(support) + ", where w = 0");
    }
    if (!(p.y >= 0 && p.y <= deck.width))
      return Fail(error, f + ".y: must be on the deck, 0 <= y <= " + Num(deck.width));
  }
  if (effects.size() > static_cast<std::size_t>(lim::kMaxEffects))
    return Fail(error, "effects: " + std::to_string(effects.size()) +
                           " effects, must be <= " + std::to_string(lim::kMaxEffects));
  std::unordered_set<std::string> effect_labels;
  for (std::size_t i = 0; i < effects.size(); ++i) {
    const std::string f = "effects[" + std::to_string(i) + "]";
    if (!effects[i].IsValid(deck, f, error)) return false;
    if (!LabelIsValid(effects[i].label, f + ".label", error)) return false;
    if (!effect_labels.insert(effects[i].label).second)
      return Fail(error, f + ".label: \"" + effects[i].label + "\" is used twice");
  }
  if (load_paths.empty()) return Fail(error, "load_paths: must hold at least one path");
  if (load_paths.size() > static_cast<std::size_t>(lim::kMaxLoadPaths))
    return Fail(error, "load_paths: must hold at most " + std::to_string(lim::kMaxLoadPaths));
  for (std::size_t i = 0; i < load_paths.size(); ++i) {
    if (!(load_paths[i].y >= 0 && load_paths[i].y <= deck.width))
      return Fail(error, "load_paths[" + std::to_string(i) +
                             "].y: must be on the deck, 0 <= y <= " + Num(deck.width));
  }
  if (run.load_case > static_cast<int>(load_paths.size()))
    return Fail(error, "run.load_case: there are only " + std::to_string(load_paths.size()) +
                           " load paths");
  return true;
}

Json ResolveCaseJson(const Json& json, const std::string& base_dir) {
  if (!json.is_object()) return json;
  Json resolved = json;
  // A measured profile's CSV is read into the configuration, so that a study's stored
  // configuration holds its road (and resumes and replays without the file).
  if (auto road = resolved.find("road"); road != resolved.end() && road->is_object()) {
    auto p = road->find("profile");
    const bool named =
        p != road->end() && (p->is_string() || (p->is_object() && p->contains("file")));
    if (named) {
      // "file.csv", or {"file": "file.csv", other keys of a profile}.
      const Json& name = p->is_string() ? *p : (*p)["file"];
      if (!name.is_string()) throw ConfigError("road.profile.file", "must be a file name");
      std::filesystem::path file(name.get<std::string>());
      if (file.is_relative()) file = std::filesystem::path(base_dir) / file;
      const MeasuredProfile m = ReadProfileCsv(file.string(), "road.profile");
      Json inline_profile = p->is_object() ? *p : Json::object();
      inline_profile.erase("file");
      inline_profile["x"] = m.x;
      inline_profile["left"] = m.left;
      inline_profile["source"] = name.get<std::string>();
      if (m.two_tracks()) inline_profile["right"] = m.right;
      *p = inline_profile;
    }
  }
  if (auto it = resolved.find("vehicle"); it != resolved.end())
    *it = ResolveVehicleJson(*it, base_dir, "vehicle");
  if (auto it = resolved.find("traffic"); it != resolved.end() && it->is_array()) {
    for (std::size_t i = 0; i < it->size(); ++i) {
      Json& entry = (*it)[i];
      if (entry.is_object() && entry.contains("vehicle"))
        entry["vehicle"] =
            ResolveVehicleJson(entry["vehicle"], base_dir, IndexPath("traffic", i) + ".vehicle");
    }
  }
  return resolved;
}

CaseConfig ReadCaseConfig(const Json& json) {
  ObjectReader r(json, "");
  CaseConfig c;
  r.Optional("description", &c.description);
  c.deck = ReadDeckConfig(r.Raw("deck"));
  if (r.Has("vehicle")) c.vehicle = ReadVehicleConfig(r.Raw("vehicle"));
  if (r.Has("road")) c.road = ReadRoadConfig(r.Object("road"));
  if (r.Has("contact")) c.contact = ReadContactConfig(r.Object("contact"));
  if (r.Has("solver")) c.solver = ReadSolverConfig(r.Object("solver"));
  if (r.Has("accuracy")) c.accuracy = ReadAccuracyConfig(r.Object("accuracy"));
  if (r.Has("points") && r.Has("effects"))
    throw ConfigError("points",
                      "give the deflection points as effects of kind \"deflection\" "
                      "when effects is given (points would be ignored)");
  if (r.Has("points")) c.points = ReadPoints(r.Raw("points"), "points", c.deck, &c.girders);
  if (r.Has("effects")) {
    c.effects = ReadEffects(r.Raw("effects"), "effects");
    c.effects_given = true;
  }
  if (r.Has("load_paths")) c.load_paths = ReadLoadPaths(r.Raw("load_paths"), "load_paths");
  if (r.Has("run")) c.run = ReadRun(r.Object("run"));
  if (r.Has("traffic")) {
    const Json& t = r.Array("traffic");
    if (t.empty()) throw ConfigError(r.Path("traffic"), "must hold at least one vehicle");
    if (t.size() > static_cast<std::size_t>(limits::kMaxTrafficVehicles))
      throw ConfigError(
          r.Path("traffic"),
          "must hold at most " + std::to_string(limits::kMaxTrafficVehicles) + " vehicles");
    for (std::size_t i = 0; i < t.size(); ++i) {
      const std::string f = IndexPath(r.Path("traffic"), i);
      ObjectReader e(t[i], f);
      TrafficEntry entry;
      if (e.Has("vehicle")) {
        entry.vehicle = ReadVehicleConfig(e.Raw("vehicle"), f + ".vehicle");
        entry.own_vehicle = true;
      }
      e.Optional("lane", &entry.lane);
      if (e.Has("lane") && entry.lane < 1)
        throw ConfigError(e.Path("lane"), "must be >= 1 (a 1-based load path)");
      e.Optional("offset_m", &entry.offset_m);
      e.Optional("gap_m", &entry.gap_m);
      e.Optional("gap_s", &entry.gap_s);
      e.Optional("meet_at_m", &entry.meet_at_m);
      if (e.Has("direction"))
        entry.direction = DirectionFromName(e.String("direction"), e.Path("direction"));
      e.Optional("speed_kmh", &entry.speed_kmh);
      e.Finish();
      c.traffic.push_back(entry);  // checked with the case (CaseConfig::IsValid)
    }
  }
  r.Finish();
  c.ApplyDefaults();
  RequireValid(c);
  return c;
}

CaseConfig LoadCaseConfig(const std::string& filename) {
  const std::string dir = std::filesystem::path(filename).parent_path().string();
  return ReadCaseConfig(ResolveCaseJson(ReadJsonFile(filename), dir.empty() ? "." : dir));
}

}  // namespace bridgemc

#include "bridgemc/case_config.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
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

void ReadModes(ObjectReader r, ModeSelection* m) {
  if (r.Has("count") && r.Has("fmax_hz"))
    throw ConfigError(r.path(), "give either count or fmax_hz, not both");
  r.Optional("count", &m->count);
  r.Optional("fmax_hz", &m->fmax_hz);
  r.Finish();
}

void ReadBasis(ObjectReader r, RitzBasis* b) {
  r.Optional("beam_modes", &b->beam_modes);
  r.Optional("transverse_terms", &b->transverse_terms);
  r.Optional("elements_per_span", &b->elements_per_span);
  r.Optional("static_transverse_terms", &b->static_transverse_terms);
  r.Finish();
}

AxleConfig ReadAxle(ObjectReader r) {
  AxleConfig a;
  a.x = r.Number("x");
  a.track = r.Number("track");
  a.mass = r.Number("mass");
  a.k_tyre = r.Number("k_tyre");
  a.c_tyre = r.Number("c_tyre");
  r.Finish();
  return a;
}

SuspensionConfig ReadSuspension(ObjectReader r) {
  SuspensionConfig s;
  r.Optional("body", &s.body);
  s.x = r.Number("x");
  s.k = r.Number("k");
  s.c = r.Number("c");
  const Json& axles = r.Array("axles");
  s.axles.clear();
  for (std::size_t i = 0; i < axles.size(); ++i)
    s.axles.push_back(AsInteger(axles[i], IndexPath(r.Path("axles"), i)));
  if (r.Has("shares")) {
    s.shares = r.Numbers("shares");
  } else {
    s.shares.assign(s.axles.size(), s.axles.empty() ? 0.0 : 1.0 / s.axles.size());
  }
  r.Finish();
  return s;
}

MeasuredProfile ReadProfile(ObjectReader r) {
  MeasuredProfile p;
  p.x = r.Numbers("x");
  // Fewer than 2 stations would make the road no profile at all (measured() false): a smooth
  // road the user did not ask for.
  if (p.x.size() < 2)
    throw ConfigError(r.Path("x"), "needs at least 2 stations, got " + std::to_string(p.x.size()));
  p.left = r.Numbers("left");
  if (r.Has("right")) p.right = r.Numbers("right");
  r.Optional("source", &p.source);
  r.Optional("detrend", &p.detrend);
  r.Finish();
  return p;
}

RoadConfig ReadRoad(ObjectReader r) {
  RoadConfig road;
  if (r.Has("profile")) {
    // The random series' settings would be ignored beside a measured profile.
    for (const char* key :
         {"class", "A_r", "terms", "period", "seed", "phases", "tracks", "coherence"}) {
      if (r.Has(key))
        throw ConfigError(r.Path(key), "does not apply to a measured profile (road.profile)");
    }
  }
  if (r.Has("class") && r.Has("A_r"))
    throw ConfigError(r.path(), "give either class or A_r, not both");
  r.Optional("class", &road.iso_class);
  r.Optional("A_r", &road.A_r);
  r.Optional("terms", &road.terms);
  r.Optional("n_max", &road.n_max);
  r.Optional("period", &road.period);
  r.Optional("seed", &road.seed);
  r.Optional("phases", &road.phases);
  std::string tracks = "shared";
  r.Optional("tracks", &tracks);
  road.tracks = RoadTracksFromName(tracks, r.Path("tracks"));
  if (r.Has("coherence")) {
    const Json& a = r.Array("coherence");
    for (std::size_t i = 0; i < a.size(); ++i) {
      const std::string f = IndexPath(r.Path("coherence"), i);
      if (!a[i].is_array() || a[i].size() != 2)
        throw ConfigError(f, "must be a pair [n (cycles/m), gamma^2]");
      road.coherence.push_back({AsNumber(a[i][0], f + "[0]"), AsNumber(a[i][1], f + "[1]")});
    }
  }
  if (r.Has("profile")) {
    const Json& p = r.Raw("profile");
    if (!p.is_object())
      throw ConfigError(r.Path("profile"),
                        "must be the name of a CSV file (x,left[,right]) or {x, left, right}");
    road.profile = ReadProfile(ObjectReader(p, r.Path("profile")));
    road.tracks = road.profile.two_tracks() ? RoadTracks::kIndependent : RoadTracks::kShared;
  }
  if (r.Has("defects")) {
    const Json& a = r.Array("defects");
    for (std::size_t i = 0; i < a.size(); ++i) {
      ObjectReader d(a[i], IndexPath(r.Path("defects"), i));
      RoadDefect defect;
      defect.x = d.Number("x");
      defect.height = d.Number("height");
      defect.length = d.Number("length");
      std::string shape = "cosine";
      d.Optional("shape", &shape);
      defect.shape = DefectShapeFromName(shape, d.Path("shape"));
      d.Finish();
      road.defects.push_back(defect);
    }
  }
  r.Finish();
  return road;
}

ContactConfig ReadContact(ObjectReader r) {
  ContactConfig c;
  std::string model = "linear";
  r.Optional("model", &model);
  c.model = ContactModelFromName(model, r.Path("model"));
  r.Optional("patch_length", &c.patch_length);
  r.Finish();
  return c;
}

SolverConfig ReadSolver(ObjectReader r) {
  SolverConfig s;
  r.Optional("dt", &s.dt);
  r.Optional("newmark_gamma", &s.newmark_gamma);
  r.Optional("newmark_beta", &s.newmark_beta);
  std::string coupling = "direct";
  r.Optional("coupling", &coupling);
  s.coupling = CouplingFromName(coupling, r.Path("coupling"));
  r.Optional("tolerance", &s.tolerance);
  r.Optional("max_iterations", &s.max_iterations);
  r.Optional("tail", &s.tail);
  if (r.Has("approach")) {
    const Json& a = r.Raw("approach");
    if (a.is_string()) {
      if (a.get<std::string>() != "auto")
        throw ConfigError(r.Path("approach"), "must be a length in m or \"auto\"");
      s.approach_auto = true;
    } else {
      s.approach = r.Number("approach");
      s.approach_auto = false;
    }
  }
  r.Optional("static_step", &s.static_step);
  r.Optional("static_correction", &s.static_correction);
  r.Finish();
  return s;
}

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
  double x0 = 0;
  for (std::size_t s = 0; s < deck.spans.size(); ++s) {
    for (int g = 1; g <= girders; ++g) {
      EvalPoint p;
      // Appended piece by piece: GCC 12 warns falsely (-Wrestrict) on "S" + std::string&&.
      p.label = "S";
      p.label += std::to_string(s + 1);
      p.label += 'G';
      p.label += std::to_string(g);
      p.x = x0 + 0.5 * deck.spans[s];
      p.y = (g - 0.5) * deck.width / girders;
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
    t = Traffic(traffic, base, lane_y, path_y, speed_kmh / 3.6);
  }
  if (solver.approach_auto) t.ComputeRunUps();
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
  if (c.traffic.empty()) return approach + c.deck.length() + c.vehicle.Length();
  // Several: from the rearmost wheel's start to the leader's front when the last has left, so
  // that no two wheels of a lane ever stand one period apart.
  double start = 0, end = 0;
  t.LeaderRange(c.run.speed_kmh / 3.6, approach, c.deck.length(), &start, &end);
  return approach + end + t.SpanBehindLeader();
}

double PlannedSteps(const CaseConfig& c, const VehicleConfig& vehicle, double speed_kmh) {
  const Traffic t = c.TrafficFor(vehicle, RunPathY(c), speed_kmh);
  const double v = speed_kmh / 3.6;
  return t.Steps(v, t.Approach(v, c.solver), c.deck.length(), c.solver.dt, c.solver.tail);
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
  const double steps = t.Steps(v, approach, c.deck.length(), c.solver.dt, c.solver.tail);
  if (!(steps <= lim::kMaxSteps))
    return Fail(error, field + ": " + Num(speed_kmh) +
                           " km/h with solver.dt = " + Num(c.solver.dt) + " s makes " + Num(steps) +
                           " time steps, must be <= " + Num(lim::kMaxSteps) +
                           " (raise the speed or solver.dt)");
  if (c.road.measured()) {
    // The wheels drive from the rearmost's start to the foremost's place at the last step; the
    // measured data must reach kProfileMargin beyond both (the series' ends are smoothed there).
    const double lo = -approach - t.SpanBehindLeader();
    double hi = -approach;
    for (std::size_t k = 0; k < t.vehicles().size(); ++k)
      hi = std::max(hi, -approach - t.vehicles()[k].offset +
                            t.MotionOf(static_cast<int>(k), v).Distance(steps * c.solver.dt));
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
  if (!run.IsValid(error)) return false;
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

DeckConfig ReadDeckConfig(const Json& json, const std::string& path) {
  ObjectReader r(json, path);
  DeckConfig d;
  d.spans = r.Numbers("spans");
  d.width = r.Number("width");
  d.thickness = r.Number("thickness");
  d.density = r.Number("density");
  d.D_x = r.Number("D_x");
  d.D_y = r.Number("D_y");
  d.D_xy = r.Number("D_xy");
  d.nu_xy = r.Number("nu_xy");
  r.Optional("damping_ratio", &d.damping_ratio);
  if (r.Has("modes")) ReadModes(r.Object("modes"), &d.modes);
  if (r.Has("basis")) ReadBasis(r.Object("basis"), &d.basis);
  r.Finish();
  std::string error;
  // IsValid names fields from "deck."; re-root them at `path` for a deck that sits elsewhere.
  if (!d.IsValid(&error)) {
    if (path != "deck" && error.rfind("deck.", 0) == 0) error = path + error.substr(4);
    throw ConfigError(error);
  }
  return d;
}

namespace {

BodyConfig ReadBody(ObjectReader& r) {
  BodyConfig b;
  b.mass = r.Number("mass");
  b.pitch_inertia = r.Number("pitch_inertia");
  b.roll_inertia = r.Number("roll_inertia");
  return b;
}

VehicleConfig ReadVehicleObject(const Json& json, const std::string& path) {
  ObjectReader r(json, path);
  VehicleConfig v;
  std::string type = "rigid_chassis";
  r.Optional("type", &type);
  v.type = VehicleTypeFromName(type, r.Path("type"));
  r.Optional("name", &v.name);
  // Documentation of a library vehicle: where its numbers come from.
  r.Optional("source", &v.source);
  if (r.Has("notes")) {
    const Json& notes = r.Array("notes");
    for (std::size_t i = 0; i < notes.size(); ++i)
      AsString(notes[i], IndexPath(r.Path("notes"), i));
  }
  r.Optional("gravity", &v.gravity);
  r.Optional("acceleration_mps2", &v.acceleration);
  switch (v.type) {
    case VehicleType::kRigidChassis:
    case VehicleType::kArticulated: {
      ObjectReader body = r.Object("body");
      v.body = ReadBody(body);
      body.Finish();
      r.Optional("scale_inertia_with_mass", &v.scale_inertia_with_mass);
      if (v.type == VehicleType::kArticulated) {
        const Json& trailers = r.Array("trailers");
        for (std::size_t i = 0; i < trailers.size(); ++i) {
          ObjectReader t(trailers[i], IndexPath(r.Path("trailers"), i));
          TrailerConfig tc;
          tc.body = ReadBody(t);
          tc.x = t.Number("x");
          tc.hitch_x = t.Number("hitch_x");
          t.Optional("hitch_stiffness", &tc.hitch_stiffness);
          t.Finish();
          v.trailers.push_back(tc);
        }
      }
      const Json& axles = r.Array("axles");
      for (std::size_t i = 0; i < axles.size(); ++i)
        v.axles.push_back(ReadAxle(ObjectReader(axles[i], IndexPath(r.Path("axles"), i))));
      const Json& sus = r.Array("suspensions");
      for (std::size_t i = 0; i < sus.size(); ++i)
        v.suspensions.push_back(
            ReadSuspension(ObjectReader(sus[i], IndexPath(r.Path("suspensions"), i))));
      break;
    }
    case VehicleType::kSprungMass: {
      v.name = "sprung mass";
      r.Optional("name", &v.name);
      ObjectReader s = r.Object("sprung");
      v.sprung.mass = s.Number("mass");
      v.sprung.k = s.Number("k");
      s.Optional("c", &v.sprung.c);
      s.Optional("y", &v.sprung.y);
      s.Finish();
      break;
    }
    case VehicleType::kMovingForce: {
      v.name = "moving force";
      r.Optional("name", &v.name);
      const Json& loads = r.Array("loads");
      for (std::size_t i = 0; i < loads.size(); ++i) {
        ObjectReader l(loads[i], IndexPath(r.Path("loads"), i));
        PointLoadConfig p;
        l.Optional("x", &p.x);
        l.Optional("y", &p.y);
        p.force = l.Number("force");
        l.Finish();
        v.loads.push_back(p);
      }
      break;
    }
  }
  r.Finish();
  std::string error;
  if (!v.IsValid(&error)) {
    if (path != "vehicle" && error.rfind("vehicle.", 0) == 0) error = path + error.substr(7);
    throw ConfigError(error);
  }
  return v;
}

}  // namespace

VehicleConfig ReadVehicleConfig(const Json& json, const std::string& path) {
  if (json.is_string()) return ReadVehicleConfig(ResolveVehicleJson(json, ".", path), path);
  return ReadVehicleObject(json, path);
}

Json ResolveVehicleJson(const Json& value, const std::string& base_dir, const std::string& path) {
  // A vehicle file may hold another reference (a string): followed from that file's folder, at
  // most kMaxVehicleReferences deep, and never to a file already on the way (a file that names
  // itself, or two that name each other, would loop for ever).
  Json current = value;
  std::string dir = base_dir;
  std::vector<FileIdentity> seen;
  for (int depth = 0; current.is_string(); ++depth) {
    const std::string ref = current.get<std::string>();
    if (depth == limits::kMaxVehicleReferences)
      throw ConfigError(
          path, "a chain of " + std::to_string(depth) + " vehicle references, must be <= " +
                    std::to_string(limits::kMaxVehicleReferences) + " (at \"" + ref + "\")");
    if (const char* text = LibraryVehicleJson(ref)) return ParseJsonText(text, "vehicle " + ref);
    const bool is_path = ref.find('/') != std::string::npos ||
                         (ref.size() > 5 && ref.compare(ref.size() - 5, 5, ".json") == 0);
    if (!is_path)
      throw ConfigError(path, "\"" + ref + "\" is not a library vehicle (" + LibraryVehicleNames() +
                                  ") nor the path of a .json file");
    std::filesystem::path p(ref);
    if (p.is_relative()) p = std::filesystem::path(dir) / p;
    FileIdentity id;
    if (IdentityOf(p.string(), &id)) {
      if (std::find(seen.begin(), seen.end(), id) != seen.end())
        throw ConfigError(path, "\"" + p.string() +
                                    "\" is reached again through its own references (a "
                                    "vehicle file that names itself, or a cycle)");
      seen.push_back(id);
    }
    try {
      current = ReadJsonFile(p.string());
    } catch (const ConfigError& e) {
      throw ConfigError(path + ": " + e.what());
    }
    const std::string parent = p.parent_path().string();
    dir = parent.empty() ? "." : parent;
  }
  return current;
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
  if (r.Has("road")) c.road = ReadRoad(r.Object("road"));
  if (r.Has("contact")) c.contact = ReadContact(r.Object("contact"));
  if (r.Has("solver")) c.solver = ReadSolver(r.Object("solver"));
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
      e.Optional("speed_kmh", &entry.speed_kmh);
      e.Finish();
      std::string error;
      if (!entry.IsValid(&error)) throw ConfigError(f + "." + error);
      c.traffic.push_back(entry);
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

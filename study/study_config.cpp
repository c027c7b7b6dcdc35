#include "study_config.hpp"

#include <algorithm>

#include <cmath>
#include <filesystem>
#include <sstream>

#include "bridgemc/enum_names.hpp"
#include "bridgemc/limits.hpp"
#include "bridgemc/validation.hpp"
#include "daf_statistics.hpp"

#include "bridgemc/road_config.hpp"
#include "bridgemc/road_phases.hpp"

namespace bridgemc::study {

namespace {

std::string ArLabel(double ar) {
  if (ar == 0) return "smooth";
  std::ostringstream s;
  s << "A_r=" << ar;
  return s.str();
}

}  // namespace

bool StoppingRule::IsValid(std::string* error) const {
  if (!std::isfinite(ci95_half_width) || ci95_half_width < 0)
    return Fail(error, "stopping.ci95_half_width: must be >= 0");
  if (!std::isfinite(p95_ci_width) || p95_ci_width < 0)
    return Fail(error, "stopping.p95_ci_width: must be >= 0");
  if (min_samples < 2) return Fail(error, "stopping.min_samples: must be >= 2");
  if (check_every < 1) return Fail(error, "stopping.check_every: must be >= 1");
  return true;
}

bool WriterConfig::IsValid(std::string* error) const {
  if (batch_samples < 1) return Fail(error, "writer.batch_samples: must be >= 1");
  if (!AtMost(error, "writer.batch_samples", batch_samples, limits::kMaxWriterBatch)) return false;
  if (!std::isfinite(batch_seconds) || batch_seconds <= 0)
    return Fail(error, "writer.batch_seconds: must be > 0");
  if (!AtMost(error, "writer.batch_seconds", batch_seconds, limits::kMaxWriterSeconds, "s"))
    return false;
  return true;
}

bool StudyConfig::IsValid(std::string* error) const {
  namespace lim = limits;
  std::string sub;
  if (name.empty()) return Fail(error, "name: must not be empty");
  if (!NameIsValid(name, "name", error)) return false;
  if (!base.IsValid(&sub)) return Fail(error, "base." + sub);
  if (roads.empty()) return Fail(error, "grid: needs at least one road (road_classes or A_r)");
  for (std::size_t i = 0; i < roads.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (roads[i].label == roads[j].label)
        return Fail(error, "grid: road " + roads[i].label + " is listed twice");
    }
  }
  if (!vehicle_parameters.IsValid(error)) return false;
  if (speeds_kmh.empty()) return Fail(error, "grid.speeds_kmh: must hold at least one speed");
  const struct {
    const char* name;
    std::size_t size;
  } axes[] = {{"grid: roads", roads.size()},
              {"grid.speeds_kmh", speeds_kmh.size()},
              {"grid.load_cases", load_cases.size()},
              {"grid.vehicle_masses_kg", vehicle_masses_kg.size()},
              {"grid.traffic", traffics.size()}};
  for (const auto& a : axes) {
    if (a.size > static_cast<std::size_t>(lim::kMaxGridValues))
      return Fail(error, std::string(a.name) + ": " + std::to_string(a.size) +
                             " values, must be <= " + std::to_string(lim::kMaxGridValues));
  }
  for (std::size_t i = 0; i < speeds_kmh.size(); ++i) {
    const std::string f = "grid.speeds_kmh[" + std::to_string(i) + "]";
    if (!(speeds_kmh[i] > 0) || !std::isfinite(speeds_kmh[i]))
      return Fail(error, f + ": must be > 0");
    if (!RunSizeIsValid(base, speeds_kmh[i], f, error)) return false;
  }
  if (const auto& v = vehicle_parameters.speed_kmh) {
    // A drawn speed lies in [min, max]: the run's size is checked at both ends.
    if (!RunSizeIsValid(base, v->min, "vehicle_parameters.speed_kmh.min", error)) return false;
    if (!RunSizeIsValid(base, v->max, "vehicle_parameters.speed_kmh.max", error)) return false;
  }
  if (load_cases.empty()) return Fail(error, "grid.load_cases: must hold at least one load case");
  for (std::size_t i = 0; i < load_cases.size(); ++i) {
    if (load_cases[i] < 1 || load_cases[i] > static_cast<int>(base.load_paths.size()))
      return Fail(error, "grid.load_cases[" + std::to_string(i) +
                             "]: the base case has load paths 1.." +
                             std::to_string(base.load_paths.size()));
  }
  for (std::size_t i = 0; i < vehicle_masses_kg.size(); ++i) {
    const std::string f = "grid.vehicle_masses_kg[" + std::to_string(i) + "]";
    if (!(vehicle_masses_kg[i] > 0) || !std::isfinite(vehicle_masses_kg[i]))
      return Fail(error, f + ": must be > 0");
    if (!AtMost(error, f, vehicle_masses_kg[i], lim::kMaxMass, "kg")) return false;
    // The vehicle with that mass must itself be valid (a scaled force, scaled inertias).
    std::string why;
    if (!base.vehicle.WithMass(vehicle_masses_kg[i]).IsValid(&why))
      return Fail(error, f + ": gives an invalid vehicle: " + why);
  }
  if (!traffics.empty() && !base.traffic.empty())
    return Fail(error,
                "grid.traffic: the base case has a traffic of its own, which the grid's would "
                "replace; give the traffic in one place");
  for (std::size_t t = 0; t < traffics.size(); ++t) {
    const std::string f = "grid.traffic[" + std::to_string(t) + "]";
    if (traffics[t].label.empty()) return Fail(error, f + ".label: must not be empty");
    if (!NameIsValid(traffics[t].label, f + ".label", error)) return false;
    for (std::size_t u = 0; u < t; ++u)
      if (traffics[u].label == traffics[t].label)
        return Fail(error, f + ".label: \"" + traffics[t].label + "\" is given twice");
    const CaseConfig c = CaseFor(static_cast<int>(t));
    std::string why;
    if (!c.IsValid(&why)) return Fail(error, f + "." + why);
    for (std::size_t i = 0; i < speeds_kmh.size(); ++i)
      if (!RunSizeIsValid(c, speeds_kmh[i], f + " at grid.speeds_kmh[" + std::to_string(i) + "]",
                          error))
        return false;
    if (vehicle_parameters.enabled() && traffics[t].traffic.size() != traffics[0].traffic.size())
      return Fail(error, f + ".traffic: with vehicle_parameters every traffic of the grid must "
                             "have as many vehicles (each draws its own, stored by position)");
  }
  if (samples_per_cell < 1) return Fail(error, "samples_per_cell: must be >= 1");
  if (!AtMost(error, "samples_per_cell", samples_per_cell,
              static_cast<double>(lim::kMaxSamplesPerCell)))
    return false;
  const double cells = static_cast<double>(roads.size()) * speeds_kmh.size() * load_cases.size() *
                       std::max<std::size_t>(1, vehicle_masses_kg.size()) *
                       std::max<std::size_t>(1, traffics.size());
  if (cells > lim::kMaxCells)
    return Fail(error,
                "grid: " + Num(cells) + " cells, must be <= " + std::to_string(lim::kMaxCells));
  if (cells * samples_per_cell > static_cast<double>(lim::kMaxSamplesBudget))
    return Fail(error, "samples_per_cell: " + Num(cells) + " cells x " +
                           std::to_string(samples_per_cell) +
                           " samples = " + Num(cells * samples_per_cell) +
                           ", must be <= " + Num(static_cast<double>(lim::kMaxSamplesBudget)));
  if (base.road.measured() && roughness == RoughnessSampling::kLogUniform)
    return Fail(error,
                "roughness: log_uniform draws A_r within an ISO class; a measured road "
                "(base.road.profile) has its own (use class_mean)");
  if (base.road.measured() && samples_per_cell > 1 && !vehicle_parameters.enabled())
    return Fail(error,
                "samples_per_cell: a measured road is one road, and without "
                "vehicle_parameters every sample of a cell would be the same run (give 1, "
                "or draw vehicle parameters)");
  if (roughness == RoughnessSampling::kLogUniform) {
    for (const RoadEntry& r : roads) {
      if (r.iso == 0 && r.A_r > 0)
        return Fail(error, "roughness: log_uniform draws A_r within an ISO class, and grid.A_r " +
                               r.label +
                               " has none; list it in grid.road_classes, or use "
                               "class_mean");
    }
  }
  if (!stopping.IsValid(error)) return false;
  if (stopping.enabled() && stopping.min_samples > samples_per_cell)
    return Fail(error, "stopping.min_samples: must not exceed samples_per_cell");
  if (stopping.p95_ci_width > 0 && samples_per_cell < MinSamplesForP95Interval())
    return Fail(error, "stopping.p95_ci_width: the p95's two-sided 95 % interval exists from " +
                           std::to_string(MinSamplesForP95Interval()) +
                           " samples on; with samples_per_cell " +
                           std::to_string(samples_per_cell) + " it can never be met");
  if (!writer.IsValid(error)) return false;
  return true;
}

int MinSamplesForP95Interval() {
  static const int n = [] {
    for (long m = 1;; ++m) {
      long low = 0, high = 0, upper = 0;
      OrderStatisticBounds(m, 0.95, 0.95, &low, &high, &upper);
      if (low >= 0 && high >= 0) return static_cast<int>(m);
    }
  }();
  return n;
}

int StudyConfig::cell_count() const {
  const std::size_t masses = vehicle_masses_kg.empty() ? 1 : vehicle_masses_kg.size();
  const std::size_t traffic = std::max<std::size_t>(1, traffics.size());
  return static_cast<int>(roads.size() * speeds_kmh.size() * load_cases.size() * masses * traffic);
}

CaseConfig StudyConfig::CaseFor(int traffic) const {
  if (traffics.empty()) return base;
  CaseConfig c = base;
  c.traffic = traffics.at(traffic).traffic;
  return c;
}

int StudyConfig::TrafficVehicleCount() const {
  const std::vector<TrafficEntry>& t = traffics.empty() ? base.traffic : traffics[0].traffic;
  return t.empty() ? 1 : static_cast<int>(t.size());
}

std::vector<Cell> EnumerateCells(const StudyConfig& c) {
  std::vector<Cell> cells;
  const int masses = c.vehicle_masses_kg.empty() ? 1 : static_cast<int>(c.vehicle_masses_kg.size());
  const int traffics = std::max(1, static_cast<int>(c.traffics.size()));
  for (int r = 0; r < static_cast<int>(c.roads.size()); ++r) {
    for (int s = 0; s < static_cast<int>(c.speeds_kmh.size()); ++s) {
      for (int p = 0; p < static_cast<int>(c.load_cases.size()); ++p) {
        for (int m = 0; m < masses; ++m) {
          for (int t = 0; t < traffics; ++t) {
            Cell cell;
            cell.index = static_cast<int>(cells.size());
            cell.road = r, cell.speed = s, cell.path = p, cell.mass = m, cell.traffic = t;
            if (!c.traffics.empty()) cell.traffic_label = c.traffics[t].label;
            cell.road_label = c.roads[r].label;
            cell.A_r_nominal = c.roads[r].A_r;
            cell.speed_kmh = c.speeds_kmh[s];
            const LoadPath& path = c.base.load_paths[c.load_cases[p] - 1];
            cell.load_path = path.name;
            cell.load_path_y = path.y;
            cell.vehicle_mass_kg = c.vehicle_masses_kg.empty() ? c.base.vehicle.ReferenceMass()
                                                               : c.vehicle_masses_kg[m];
            cells.push_back(cell);
          }
        }
      }
    }
  }
  return cells;
}

int CellBudget(const StudyConfig& config, const Cell& cell) {
  return cell.A_r_nominal == 0 ? 1 : config.samples_per_cell;
}

long StudyConfig::samples_budget() const {
  long total = 0;
  for (const Cell& c : EnumerateCells(*this)) total += CellBudget(*this, c);
  return total;
}

namespace {
constexpr EnumName<RoadSeeding> kSeedings[] = {{RoadSeeding::kByCell, "by_cell"},
                                               {RoadSeeding::kBySample, "by_sample"}};
constexpr EnumName<RoughnessSampling> kRoughness[] = {
    {RoughnessSampling::kClassMean, "class_mean"}, {RoughnessSampling::kLogUniform, "log_uniform"}};
// The cell key of a sample's counter under by_sample: one no cell has (limits::kMaxCells).
constexpr std::uint32_t kEveryCell = 0xFFFFFFFFu;
}  // namespace

std::string RoadSeedingName(RoadSeeding seeding) { return NameIn(kSeedings, seeding); }

RoadSeeding RoadSeedingFromName(const std::string& name, const std::string& field) {
  return ParseIn(kSeedings, name, field);
}

std::string RoughnessSamplingName(RoughnessSampling r) { return NameIn(kRoughness, r); }

RoughnessSampling RoughnessSamplingFromName(const std::string& name, const std::string& field) {
  return ParseIn(kRoughness, name, field);
}

SampleRandom RandomFor(const StudyConfig& config, const Cell& cell, std::uint32_t sample) {
  const std::uint32_t key = config.seeding == RoadSeeding::kBySample
                                ? kEveryCell
                                : static_cast<std::uint32_t>(cell.index);
  return SampleRandom(config.master_seed, key, sample);
}

double SampleAr(const StudyConfig& config, const Cell& cell, std::uint32_t sample) {
  const RoadEntry& road = config.roads[cell.road];
  if (config.roughness != RoughnessSampling::kLogUniform || road.iso == 0) return road.A_r;
  double lo, hi;
  IsoClassArRange(*IsoClassByName(std::string(1, road.iso)), &lo, &hi);
  const double u = RandomFor(config, cell, sample).Uniform(SampleRandom::kRoughness, 0);
  return std::exp(std::log(lo) + u * (std::log(hi) - std::log(lo)));
}

Json ResolveStudyJson(const Json& study, const std::string& base_dir) {
  if (!study.is_object()) throw ConfigError("study", "must be an object");
  Json resolved = study;
  auto it = study.find("base");
  if (it == study.end()) throw ConfigError("base", "missing field");
  if (it->is_string()) {
    std::filesystem::path p(it->get<std::string>());
    if (p.is_relative()) p = std::filesystem::path(base_dir) / p;
    // The base case's own vehicle paths are relative to its file.
    const std::string dir = p.parent_path().string();
    resolved["base"] = ResolveCaseJson(ReadJsonFile(p.string()), dir.empty() ? "." : dir);
  } else if (!it->is_object()) {
    throw ConfigError("base", "must be a case configuration (object) or the path of one (string)");
  }
  if (auto o = resolved.find("base_overrides"); o != resolved.end()) {
    if (!o->is_object())
      throw ConfigError("base_overrides",
                        "must be an object (a JSON merge patch of the base case)");
    resolved["base"].merge_patch(*o);
    resolved.erase("base_overrides");
  }
  // Vehicles named in the study itself (or its overrides): relative to the study's file.
  resolved["base"] = ResolveCaseJson(resolved["base"], base_dir);
  // A new study says how it seeds: common random numbers unless it chose otherwise (a stored
  // configuration without the key is an old study's, by cell).
  if (!resolved.contains("road_seeding")) resolved["road_seeding"] = "by_sample";
  if (auto g = resolved.find("grid"); g != resolved.end() && g->is_object()) {
    if (auto t = g->find("traffic"); t != g->end() && t->is_array()) {
      for (Json& alt : *t) {
        if (alt.is_object() && alt.contains("traffic"))
          alt["traffic"] = ResolveCaseJson(Json{{"traffic", alt["traffic"]}}, base_dir)["traffic"];
      }
    }
  }
  return resolved;
}

namespace {

// The grid's roads: ISO classes and A_r values, or the base's measured road as the one road.
void ReadGridRoads(ObjectReader& g, StudyConfig* c) {
  if (g.Has("road_classes")) {
    const Json& a = g.Array("road_classes");
    for (std::size_t i = 0; i < a.size(); ++i) {
      const std::string name = AsString(a[i], IndexPath(g.Path("road_classes"), i));
      const IsoClass* iso = IsoClassByName(name);
      if (!iso)
        throw ConfigError(IndexPath(g.Path("road_classes"), i),
                          "must be one of A, B, C, D, E, F, G, H");
      c->roads.push_back({std::string(1, iso->name), ArFromGd(iso->gd_0_1), iso->name});
    }
  }
  if (g.Has("A_r")) {
    const std::vector<double> ars = g.Numbers("A_r");
    for (std::size_t i = 0; i < ars.size(); ++i) {
      if (ars[i] < 0) throw ConfigError(IndexPath(g.Path("A_r"), i), "must be >= 0");
      std::string why;
      if (!AtMost(&why, IndexPath(g.Path("A_r"), i), ars[i], limits::kMaxAr, "m^3/cycle",
                  "beyond ISO 8608 class H"))
        throw ConfigError(why);
      c->roads.push_back({ArLabel(ars[i]), ars[i], 0});
    }
  }
  if (c->base.road.measured()) {
    // A measured road is the study's one road: a grid of roads would be ignored.
    for (const char* key : {"road_classes", "A_r"}) {
      if (g.Has(key))
        throw ConfigError(g.Path(key),
                          "the base road is a measured profile (base.road.profile); "
                          "a grid of roads would be ignored");
    }
    const MeasuredProfile& p = c->base.road.profile;
    const double A_r =
        p.IsValid(nullptr) ? EstimateRoughness(p.x, p.left, c->base.road.n_max).A_r : 0.0;
    c->roads.push_back({"measured", A_r, 0});
  }
}

// The grid's speeds, or a speed distribution's centre; and the base's run speed, which sets the
// road's default period, made the fastest of them.
void ReadGridSpeeds(ObjectReader& g, StudyConfig* c) {
  if (const auto& v = c->vehicle_parameters.speed_kmh) {
    // A speed distribution replaces the grid's speeds: one speed "cell", at its centre (each
    // sample's speed is stored with it).
    if (g.Has("speeds_kmh"))
      throw ConfigError(g.Path("speeds_kmh"),
                        "give either grid.speeds_kmh or vehicle_parameters.speed_kmh, not both");
    c->speeds_kmh = {v->Centre()};
  } else {
    c->speeds_kmh = g.Numbers("speeds_kmh");
  }
  // The base's own run.speed_kmh plays no part in a study (the grid's speeds do) but for one
  // thing: the road's default period covers what the vehicle drives at it, run-up included
  // (RoadCover). So it is the grid's fastest speed (a distribution's max), and every cell's road
  // covers its run.
  if (!c->speeds_kmh.empty()) {
    double top = *std::max_element(c->speeds_kmh.begin(), c->speeds_kmh.end());
    if (c->vehicle_parameters.speed_kmh) top = std::max(top, c->vehicle_parameters.speed_kmh->max);
    if (top > 0 && top <= limits::kMaxSpeedKmh) c->base.run.speed_kmh = top;  // else refused
  }
}

// A traffic read as a case reads its own: the base case's JSON with `traffic` in it, so that every
// field is checked where it is; an error is prefixed with `where`.
std::vector<TrafficEntry> TrafficWith(const Json& base, const Json& traffic,
                                      const std::string& where) {
  Json with = base;
  with["traffic"] = traffic;
  try {
    return ReadCaseConfig(with).traffic;
  } catch (const ConfigError& e) {
    throw ConfigError(where + std::string(e.what()));
  }
}

// The grid's traffic alternatives, each read as the base case with that traffic.
void ReadGridTraffic(ObjectReader& g, const Json& base, StudyConfig* c) {
  if (g.Has("traffic")) {
    const Json& a = g.Array("traffic");
    if (a.empty()) throw ConfigError(g.Path("traffic"), "must hold at least one traffic");
    for (std::size_t i = 0; i < a.size(); ++i) {
      const std::string f = IndexPath(g.Path("traffic"), i);
      ObjectReader t(a[i], f);
      TrafficAlternative alt;
      alt.label = t.String("label");
      alt.traffic = TrafficWith(base, t.Raw("traffic"), f + ".");
      t.Finish();
      c->traffics.push_back(std::move(alt));
    }
  }
  if (g.Has("meet_at_m")) {
    // One traffic per meeting point: the base's, each vehicle it places by meet_at_m meeting
    // the leader there instead.
    if (g.Has("traffic"))
      throw ConfigError(g.Path("meet_at_m"),
                        "give grid.traffic or grid.meet_at_m, not both (one traffic axis)");
    const std::vector<double> xs = g.Numbers("meet_at_m");
    if (xs.empty()) throw ConfigError(g.Path("meet_at_m"), "must hold at least one x (m)");
    bool meets = false;
    for (const TrafficEntry& e : c->base.traffic) meets = meets || !std::isnan(e.meet_at_m);
    if (!meets)
      throw ConfigError(
          g.Path("meet_at_m"),
          "the base case's traffic places no vehicle by meet_at_m: give the "
          "vehicle that meets traffic[0] \"meet_at_m\" (any x; the grid's replace it)");
    for (std::size_t i = 0; i < xs.size(); ++i) {
      Json traffic = base["traffic"];
      for (Json& e : traffic)
        if (e.contains("meet_at_m")) e["meet_at_m"] = xs[i];
      TrafficAlternative alt;
      alt.label = "meet at " + Num(xs[i]) + " m";
      alt.traffic = TrafficWith(base, traffic, IndexPath(g.Path("meet_at_m"), i) + ": ");
      c->traffics.push_back(std::move(alt));
    }
    c->base.traffic.clear();  // the grid's traffics replace it
  }
}

// One road for every traffic of the grid: its default period covers the longest of them.
// The modes and the time step the base leaves out, chosen once for every cell: at the grid's
// top speed (a traffic's own speeds included) and for its roughest road (accuracy.hpp).
void ChooseStudySettings(StudyConfig* c) {
  // The grid's roads replace the base's (a measured base road is the grid's one road).
  bool rough = c->base.road.measured();
  for (const RoadEntry& r : c->roads) rough = rough || r.A_r > 0;
  double top = TopSpeedKmh(c->base);
  for (int t = 0; t < static_cast<int>(c->traffics.size()); ++t)
    top = std::max(top, TopSpeedKmh(c->CaseFor(t)));
  c->accuracy = ChooseSettings(&c->base, top, rough);
}

void CoverEveryTraffic(StudyConfig* c) {
  if (!c->traffics.empty() && c->base.road.period == 0 && !c->base.road.measured()) {
    double period = 0;
    for (int t = 0; t < static_cast<int>(c->traffics.size()); ++t) {
      const CaseConfig alt = c->CaseFor(t);
      try {
        period = std::max(period, alt.road.EffectivePeriod(alt.deck.length(), RoadCover(alt)));
      } catch (const ConfigError& e) {
        throw ConfigError("grid.traffic[" + std::to_string(t) + "]." + std::string(e.what()));
      }
    }
    c->base.road.period = period;
  }
}

void ReadStopping(ObjectReader& r, StudyConfig* c) {
  if (r.Has("stopping")) {
    ObjectReader s = r.Object("stopping");
    if (!s.Has("ci95_half_width") && !s.Has("p95_ci_width"))
      throw ConfigError(s.path(), "needs ci95_half_width, p95_ci_width or both");
    s.Optional("ci95_half_width", &c->stopping.ci95_half_width);
    s.Optional("p95_ci_width", &c->stopping.p95_ci_width);
    // A width given is watched: 0 (which would mean "not watched", silently) is refused.
    for (const auto& [key, value] :
         {std::pair<const char*, double>{"ci95_half_width", c->stopping.ci95_half_width},
          {"p95_ci_width", c->stopping.p95_ci_width}}) {
      if (s.Has(key) && !(value > 0))
        throw ConfigError(s.Path(key),
                          "must be > 0 (leave the key out not to watch it), got " + Num(value));
    }
    s.Optional("min_samples", &c->stopping.min_samples);
    s.Optional("check_every", &c->stopping.check_every);
    s.Finish();
  }
}

void ReadWriter(ObjectReader& r, StudyConfig* c) {
  if (r.Has("writer")) {
    ObjectReader w = r.Object("writer");
    w.Optional("batch_samples", &c->writer.batch_samples);
    w.Optional("batch_seconds", &c->writer.batch_seconds);
    w.Finish();
  }
}

}  // namespace

// In stages, in the order of the errors a study reports first: the study's own fields and its
// base case; the grid (roads, drawn parameters, speeds, load cases, masses, traffic); what the
// grid derives (the base's run speed, one road period for every traffic); the run's settings
// (samples, seeds, roughness, seeding, stopping, writer); then the whole checked (IsValid).
StudyConfig ParseStudyConfig(const Json& resolved) {
  ObjectReader r(resolved, "");
  StudyConfig c;
  r.Optional("name", &c.name);
  try {
    c.base = ReadCaseConfig(r.Raw("base"));
  } catch (const ConfigError& e) {
    throw ConfigError("base." + std::string(e.what()));
  }
  ObjectReader g = r.Object("grid");
  ReadGridRoads(g, &c);
  if (r.Has("vehicle_parameters"))
    c.vehicle_parameters = ReadVehicleParameters(r.Object("vehicle_parameters"));
  ReadGridSpeeds(g, &c);
  if (g.Has("load_cases")) {
    const Json& a = g.Array("load_cases");
    for (std::size_t i = 0; i < a.size(); ++i)
      c.load_cases.push_back(AsInteger(a[i], IndexPath(g.Path("load_cases"), i)));
  } else {
    c.load_cases = {c.base.run.load_case};
  }
  g.Optional("vehicle_masses_kg", &c.vehicle_masses_kg);
  ReadGridTraffic(g, r.Raw("base"), &c);
  g.Finish();
  CoverEveryTraffic(&c);
  c.samples_per_cell = r.Integer("samples_per_cell");
  r.Optional("master_seed", &c.master_seed);
  std::string roughness = "class_mean";
  r.Optional("roughness", &roughness);
  c.roughness = RoughnessSamplingFromName(roughness, r.Path("roughness"));
  if (r.Has("road_seeding")) {
    c.seeding = RoadSeedingFromName(r.String("road_seeding"), r.Path("road_seeding"));
  }
  ReadStopping(r, &c);
  ReadWriter(r, &c);
  r.Finish();
  RequireValid(c);  // a step left to the tolerance is checked once chosen
  ChooseStudySettings(&c);
  RequireValid(c);
  return c;
}

Json WithChosenSettings(const StudyConfig& config, const Json& resolved) {
  // What was chosen, written out, so that the stored configuration states it (accuracy.hpp, 4):
  // the file's samples stay those of its settings whatever a later rule would choose.
  Json j = resolved;
  Json& base = j["base"];
  if (config.accuracy.modes_chosen && config.base.deck.modes.count == 0)
    base["deck"]["modes"] = Json{{"fmax_hz", config.base.deck.modes.fmax_hz}};
  if (config.accuracy.dt_chosen) base["solver"]["dt"] = config.base.solver.dt;
  if (!config.base.accuracy.chosen.empty())
    base["accuracy"]["chosen"] = config.base.accuracy.chosen;
  // The run-up's rule, stated (solver_config.hpp, RunUpRule), where the approach is "auto".
  const SolverConfig& solver = config.base.solver;
  if (solver.approach_auto)
    base["solver"]["run_up"] = Json{{"decay", solver.run_up.decay},
                                    {"modes", solver.run_up.excited_only ? "excited" : "all"}};
  // The static basis across, stated (deck_config.hpp): a later default does not move its numbers.
  const RitzBasis& basis = config.base.deck.basis;
  if (config.base.deck.model == DeckModel::kRitzPlate && !basis.StaticLegendre() &&
      basis.static_elements_across == 0)
    base["deck"]["basis"]["static_elements_across"] = basis.StaticElements(config.base.deck.width);
  return j;
}

StudyConfig ParseStoredStudyConfig(const std::string& config_json, const std::string& what) {
  // A file written before settings were chosen (bridgemc 0.7 and older) ran with 25 modes and a
  // 1 ms step where its configuration states none: those are what it states.
  Json j = ParseJsonText(config_json, what);
  if (j.is_object() && j.contains("base") && j["base"].is_object()) {
    Json& base = j["base"];
    if (base.contains("deck") && base["deck"].is_object() && !base["deck"].contains("modes"))
      base["deck"]["modes"] = Json{{"count", 25}};
    if (!base.contains("solver")) base["solver"] = Json::object();
    if (base["solver"].is_object() && !base["solver"].contains("dt")) base["solver"]["dt"] = 1e-3;
    // A file written before the run-up had a rule of its own (bridgemc 0.9 and older) ran an
    // "auto" approach with 0.01 of every mode's start transient.
    if (base["solver"].is_object() && !base["solver"].contains("run_up")) {
      const bool stated = base["solver"].contains("approach") &&
                          !base["solver"]["approach"].is_string() &&
                          !base["solver"]["approach"].is_null();
      if (!stated) base["solver"]["run_up"] = Json{{"decay", 0.01}, {"modes", "all"}};
    }
    // A Ritz deck's file written before the static basis had elements across (bridgemc 0.9 and
    // older) states neither choice: it ran with max(20, transverse_terms) Legendre terms.
    if (base.contains("deck") && base["deck"].is_object()) {
      Json& deck = base["deck"];
      const bool fe = deck.contains("model") && deck["model"] == "finite_element";
      if (!fe && !deck.contains("basis")) deck["basis"] = Json::object();
      Json& b = fe ? deck : deck["basis"];
      if (!fe && b.is_object() && !b.contains("static_transverse_terms") &&
          !b.contains("static_elements_across")) {
        const int terms =
            b.contains("transverse_terms") && b["transverse_terms"].is_number_integer()
                ? b["transverse_terms"].get<int>()
                : RitzBasis{}.transverse_terms;
        b["static_transverse_terms"] = std::max(20, terms);
      }
    }
  }
  return ParseStudyConfig(j);
}

StudyConfig LoadStudyConfig(const std::string& filename, Json* resolved) {
  const Json raw = ReadJsonFile(filename);
  // A JSON tree nested deeper than the limit is refused while it is read (json_reader.hpp), so
  // the copies below stay shallow.
  const std::string dir = std::filesystem::path(filename).parent_path().string();
  try {
    *resolved = ResolveStudyJson(raw, dir.empty() ? "." : dir);
    StudyConfig config = ParseStudyConfig(*resolved);
    *resolved = WithChosenSettings(config, *resolved);
    return config;
  } catch (const ConfigError& e) {
    throw ConfigError(filename + ": " + e.what());
  }
}

}  // namespace bridgemc::study

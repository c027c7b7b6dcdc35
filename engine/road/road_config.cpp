#include "bridgemc/road_config.hpp"

#include "bridgemc/config_error.hpp"
#include "bridgemc/enum_names.hpp"
#include "bridgemc/json_reader.hpp"

#include <algorithm>

#include <cmath>
#include <numbers>

#include "bridgemc/limits.hpp"
#include "bridgemc/validation.hpp"

namespace bridgemc {

const std::vector<IsoClass>& IsoClasses() {
  static const std::vector<IsoClass> table = {{'A', 16e-6},    {'B', 64e-6},    {'C', 256e-6},
                                              {'D', 1024e-6},  {'E', 4096e-6},  {'F', 16384e-6},
                                              {'G', 65536e-6}, {'H', 262144e-6}};
  return table;
}

const IsoClass* IsoClassByName(const std::string& name) {
  if (name.size() != 1) return nullptr;
  for (const auto& c : IsoClasses()) {
    if (c.name == std::toupper(static_cast<unsigned char>(name[0]))) return &c;
  }
  return nullptr;
}

double ArFromGd(double gd) { return 0.02 * std::numbers::pi * std::numbers::pi * gd; }
double GdFromAr(double ar) { return ar / (0.02 * std::numbers::pi * std::numbers::pi); }

void IsoClassArRange(const IsoClass& c, double* low, double* high) {
  *low = ArFromGd(c.gd_0_1 / 2);
  *high = ArFromGd(c.gd_0_1 * 2);
}

std::string ClassifyAr(double ar) {
  if (ar <= 0) return "smooth";
  for (const auto& c : IsoClasses()) {
    double lo, hi;
    IsoClassArRange(c, &lo, &hi);
    if (ar < hi) return std::string(1, c.name);
  }
  return "beyond H";
}

namespace {
constexpr EnumName<DefectShape> kDefectShapes[] = {{DefectShape::kRamp, "ramp"},
                                                   {DefectShape::kCosine, "cosine"}};
}  // namespace

namespace {
constexpr EnumName<RoadTracks> kRoadTracks[] = {{RoadTracks::kShared, "shared"},
                                                {RoadTracks::kIndependent, "independent"},
                                                {RoadTracks::kCoherent, "coherent"}};
}  // namespace

std::string RoadTracksName(RoadTracks tracks) { return NameIn(kRoadTracks, tracks); }

RoadTracks RoadTracksFromName(const std::string& name, const std::string& field) {
  return ParseIn(kRoadTracks, name, field);
}

double RoadConfig::CoherenceAt(double n) const {
  if (coherence.empty()) return 0.0;
  if (n <= coherence.front().n) return coherence.front().coherence;
  if (n >= coherence.back().n) return coherence.back().coherence;
  std::size_t k = 1;
  while (coherence[k].n < n) ++k;
  const CoherencePoint &a = coherence[k - 1], &b = coherence[k];
  const double t = std::log(n / a.n) / std::log(b.n / a.n);
  return a.coherence + t * (b.coherence - a.coherence);
}

std::string DefectShapeName(DefectShape shape) { return NameIn(kDefectShapes, shape); }

DefectShape DefectShapeFromName(const std::string& name, const std::string& field) {
  return ParseIn(kDefectShapes, name, field);
}

void RoadDefect::At(double at, double* r, double* drdx) const {
  const double u = (at - x) / length;
  *r = *drdx = 0.0;
  if (shape == DefectShape::kRamp) {
    if (u >= 1) {
      *r = height;
    } else if (u > 0) {
      *r = height * u;
      *drdx = height / length;
    }
    return;
  }
  if (u > 0 && u < 1) {
    const double w = 2 * std::numbers::pi * u;
    *r = 0.5 * height * (1 - std::cos(w));
    *drdx = std::numbers::pi * height / length * std::sin(w);
  }
}

bool RoadConfig::IsValid(std::string* error) const {
  namespace lim = limits;
  if (defects.size() > static_cast<std::size_t>(lim::kMaxDefects))
    return Fail(error, "road.defects: " + std::to_string(defects.size()) +
                           " defects, must be <= " + std::to_string(lim::kMaxDefects));
  for (std::size_t i = 0; i < defects.size(); ++i) {
    const RoadDefect& d = defects[i];
    const std::string f = "road.defects[" + std::to_string(i) + "]";
    if (!std::isfinite(d.x)) return Fail(error, f + ".x: must be a finite number");
    if (!InMagnitude(error, f + ".x", d.x, lim::kMaxApproach + 1000.0, "m",
                     "on the deck or its approach"))
      return false;
    if (!std::isfinite(d.height) || d.height == 0)
      return Fail(error, f + ".height: must be a non-zero number (m)");
    if (!InMagnitude(error, f + ".height", d.height, lim::kMaxDefectHeight, "m",
                     "a kerb, not a road defect"))
      return false;
    if (!(std::isfinite(d.length) && d.length >= lim::kMinDefectLength))
      return Fail(error, f + ".length: must be >= " + Num(lim::kMinDefectLength) +
                             " m (a step needs a length: a wheel cannot follow a jump)");
    if (!AtMost(error, f + ".length", d.length, lim::kMaxDefectLength, "m")) return false;
  }
  // What they add up to: defects overlap and steps accumulate (20 steps of 0.2 m are a 4 m
  // cliff), so the road they make together obeys one defect's bounds: its height within
  // kMaxDefectHeight and its slope within the steepest one defect may have. Sampled finely over
  // every defect's extent (the sum is smooth between the ends of the defects).
  if (defects.size() > 1) {
    double worst_h = 0, at_h = 0, worst_s = 0, at_s = 0;
    for (const RoadDefect& d : defects) {
      constexpr int kSamples = 256;
      for (int i = 0; i <= kSamples; ++i) {
        const double x = d.x + d.length * i / kSamples;
        double h = 0, slope = 0;
        for (const RoadDefect& e : defects) {
          double r = 0, drdx = 0;
          e.At(x, &r, &drdx);
          h += r, slope += drdx;
        }
        if (std::abs(h) > worst_h) worst_h = std::abs(h), at_h = x;
        if (std::abs(slope) > worst_s) worst_s = std::abs(slope), at_s = x;
      }
    }
    const double max_slope = std::numbers::pi * lim::kMaxDefectHeight / lim::kMinDefectLength;
    if (worst_h > lim::kMaxDefectHeight * (1 + 1e-12))
      return Fail(error, "road.defects: together they rise to " + Num(worst_h) + " m (at x = " +
                             Num(at_h) + " m), must be within " + Num(lim::kMaxDefectHeight) +
                             " m: defects that overlap add up, and steps accumulate");
    if (worst_s > max_slope * (1 + 1e-12))
      return Fail(error, "road.defects: together they are " + Num(worst_s) +
                             " m per m steep (at x = " + Num(at_s) + " m), must be within " +
                             Num(max_slope) + " (one defect's steepest: pi x " +
                             Num(lim::kMaxDefectHeight) + " m over " + Num(lim::kMinDefectLength) +
                             " m)");
  }
  if (measured()) {
    if (!profile.IsValid(error)) return false;
    if (tracks != (profile.two_tracks() ? RoadTracks::kIndependent : RoadTracks::kShared))
      return Fail(error, "road.tracks: a measured profile's tracks are its columns (left, right)");
  }
  if (tracks == RoadTracks::kCoherent) {
    if (coherence.empty())
      return Fail(error,
                  "road.coherence: coherent tracks need a coherence function "
                  "([[n, gamma^2], ...])");
    if (!phases.empty())
      return Fail(error,
                  "road.phases: explicit phases give shared or independent tracks, not "
                  "coherent ones (drop road.phases or use tracks \"independent\")");
  } else if (!coherence.empty()) {
    return Fail(error, "road.coherence: given with tracks \"" + RoadTracksName(tracks) +
                           "\", where it would be ignored (use tracks \"coherent\")");
  }
  if (coherence.size() > static_cast<std::size_t>(lim::kMaxCoherencePoints))
    return Fail(error, "road.coherence: " + std::to_string(coherence.size()) +
                           " points, must be <= " + std::to_string(lim::kMaxCoherencePoints));
  for (std::size_t i = 0; i < coherence.size(); ++i) {
    const std::string f = "road.coherence[" + std::to_string(i) + "]";
    const CoherencePoint& c = coherence[i];
    if (!(std::isfinite(c.n) && c.n > 0))
      return Fail(error, f + ": the wavenumber must be > 0 (cycles/m)");
    if (i > 0 && !(c.n > coherence[i - 1].n)) return Fail(error, f + ": wavenumbers must increase");
    if (!(c.coherence >= 0 && c.coherence <= 1))
      return Fail(error, f + ": gamma^2 must be in [0, 1]");
  }
  if (!iso_class.empty() && !IsoClassByName(iso_class))
    return Fail(error, "road.class: must be one of A, B, C, D, E, F, G, H");
  if (!std::isfinite(A_r) || A_r < 0) return Fail(error, "road.A_r: must be >= 0");
  if (!AtMost(error, "road.A_r", A_r, lim::kMaxAr, "m^3/cycle", "beyond ISO 8608 class H"))
    return false;
  if (terms < 0) return Fail(error, "road.terms: must be >= 0");
  if (!AtMost(error, "road.terms", terms, lim::kMaxRoadTerms)) return false;
  if (terms == 0 && phases.empty() && !(std::isfinite(n_max) && n_max > 0))
    return Fail(error, "road.n_max: must be > 0");
  if (!AtMost(error, "road.n_max", n_max, lim::kMaxNmax, "cycles/m")) return false;
  if (!std::isfinite(period) || period < 0) return Fail(error, "road.period: must be >= 0");
  if (!AtMost(error, "road.period", period, lim::kMaxRoadPeriod, "m")) return false;
  const std::size_t max_phases =
      (tracks == RoadTracks::kIndependent ? 2u : 1u) * lim::kMaxRoadTerms;
  if (phases.size() > max_phases)
    return Fail(error, "road.phases: " + std::to_string(phases.size()) +
                           " phases, must be <= " + std::to_string(max_phases));
  for (std::size_t i = 0; i < phases.size(); ++i) {
    if (!std::isfinite(phases[i]))
      return Fail(error, "road.phases[" + std::to_string(i) + "]: must be finite");
  }
  if (!phases.empty()) {
    const bool two = tracks == RoadTracks::kIndependent;
    const std::size_t per_track = two ? phases.size() / 2 : phases.size();
    if (two && phases.size() % 2 != 0)
      return Fail(error, "road.phases: independent tracks need 2N phases (left track first)");
    if (terms != 0 && per_track != static_cast<std::size_t>(terms))
      return Fail(error, "road.phases: must hold road.terms phases per track");
  }
  return true;
}

bool RoadConfig::IsValidFor(double deck_length, std::string* error, double cover) const {
  if (!IsValid(error)) return false;
  if (phases.empty() && terms == 0) {
    // N = ceil(n_max L_c): bounded here, before a grid of 16 N points is planned.
    const double n = std::ceil(n_max * EffectivePeriod(deck_length, cover) - 1e-9);
    if (n > limits::kMaxRoadTerms)
      return Fail(error, "road.n_max: n_max x period = " + Num(n) +
                             " terms, must be <= " + std::to_string(limits::kMaxRoadTerms) +
                             " (lower n_max or road.period)");
  }
  return true;
}

double RoadConfig::EffectiveAr() const {
  if (const IsoClass* c = IsoClassByName(iso_class)) return ArFromGd(c->gd_0_1);
  return A_r;
}

double RoadConfig::EffectivePeriod(double deck_length, double cover) const {
  if (measured()) return MeasuredPeriod(profile);
  return period > 0 ? period : std::max(2 * deck_length, std::ceil(cover));
}

int RoadConfig::EffectiveTerms(double deck_length, double cover) const {
  if (measured()) return static_cast<int>(std::ceil(n_max * MeasuredPeriod(profile) - 1e-9));
  if (!phases.empty()) return static_cast<int>(two_tracks() ? phases.size() / 2 : phases.size());
  if (terms > 0) return terms;
  // Smallest N with N / L_c >= n_max (a hair of tolerance keeps 2.83 * 156 from rounding up).
  return static_cast<int>(std::ceil(n_max * EffectivePeriod(deck_length, cover) - 1e-9));
}

// Reading (every error a ConfigError naming the field).

namespace {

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

}  // namespace

RoadConfig ReadRoadConfig(ObjectReader r) {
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

}  // namespace bridgemc

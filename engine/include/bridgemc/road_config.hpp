// The random road surface of eq. 5 and its ISO 8608 classes.
//
// r(x) = sum_{i=1..N} a_i cos(2 pi n_i x + theta_i), n_i = i / L_c, a_i = sqrt(4 S(n_i) dn),
// S(n) = A_r (n / n_0)^-2 with n_0 = 1 / (2 pi) cycles/m, two-sided. ISO 8608 gives the
// one-sided G_d(n) = 2 S(n) with G_d(n) = G_d(0.1) (n / 0.1)^-2, hence A_r = 0.02 pi^2 G_d(0.1).
#pragma once

#include <cstdint>
#include <string>
#include <vector>
#include "bridgemc/json_reader.hpp"

#include "bridgemc/measured_profile.hpp"

namespace bridgemc {

// A local defect on top of the random road, across the whole deck width (every wheel track, every
// lane): an expansion joint's step or a bump. x is where it starts (m, deck coordinates: the
// first support at 0; negative: on the approach), `length` how long it is.
enum class DefectShape {
  kRamp,    // a step of `height` spread linearly over `length`: a joint's misalignment
  kCosine,  // a bump (1 - cos) / 2 up and back down over `length`; negative height: a pothole
};
// One table of the shapes: JSON name and back (enum_names.hpp: ConfigError at `field` for a name
// not in it).
std::string DefectShapeName(DefectShape shape);
DefectShape DefectShapeFromName(const std::string& name, const std::string& field);

// The wheel tracks of a lane: one profile under both (the paper), two independent ones, or two
// whose coherence follows a given function of the wavenumber (a real road: long waves are common
// to both tracks, short ones are not, which excites roll and the deck's torsion).
enum class RoadTracks { kShared, kIndependent, kCoherent };
// One table of the track models: JSON name and back.
std::string RoadTracksName(RoadTracks tracks);
RoadTracks RoadTracksFromName(const std::string& name, const std::string& field);

// A point of the coherence function between the left and the right track: the magnitude-squared
// coherence gamma^2(n) = |G_lr(n)|^2 / (G_ll(n) G_rr(n)) in [0, 1] at wavenumber n (cycles/m).
struct CoherencePoint {
  double n = 0.0;
  double coherence = 0.0;
};

struct RoadDefect {
  double x = 0.0;
  double height = 0.02;  // m
  double length = 0.3;   // m
  DefectShape shape = DefectShape::kCosine;
  // Its height (m) and slope at x.
  void At(double at, double* r, double* drdx) const;
};

struct RoadConfig {
  // Spectral roughness coefficient A_r (m^3/cycle); 0 is a smooth road.
  double A_r = 0.0;
  // ISO 8608 class "A".."H"; when set, A_r is the class's geometric mean and `A_r` is ignored.
  std::string iso_class;
  // Number of terms N of the series; 0 means the smallest N with N / L_c >= n_max.
  int terms = 0;
  // Highest spatial frequency (cycles/m) that sets N when terms == 0.
  double n_max = 2.83;
  // Period L_c of the series (m); 0 means twice the deck length.
  double period = 0.0;
  // Seed of the random phases, used when no explicit phases are given.
  std::uint64_t seed = 1;
  // Explicit phases theta_i (rad) that replace the random draw: N values, or 2N (left track
  // first) with independent tracks.
  std::vector<double> phases;
  // Both wheel tracks see one profile (the paper), independent profiles, or coherent ones.
  RoadTracks tracks = RoadTracks::kShared;
  // With coherent tracks: gamma^2 at increasing n, interpolated linearly in log n, held constant
  // beyond the first and the last point.
  std::vector<CoherencePoint> coherence;
  // Local defects on top of the random profile (none by default).
  std::vector<RoadDefect> defects;
  // A measured profile instead of the random series (empty: the series). Its tracks are one or
  // two (`tracks` follows it); n_max low-passes it; A_r, class, terms, period, seed, phases and
  // coherence do not apply and are refused with it.
  MeasuredProfile profile;
  bool measured() const { return !profile.empty(); }

  // Two profiles per lane (independent or coherent tracks).
  bool two_tracks() const { return tracks != RoadTracks::kShared; }
  // gamma^2 at wavenumber n (cycles/m) of coherent tracks.
  double CoherenceAt(double n) const;

  bool IsValid(std::string* error) const;
  // IsValid, and the number of terms the deck's default period implies within its bound.
  bool IsValidFor(double deck_length, std::string* error, double cover = 0) const;
  // A_r in effect (from the class if one is set).
  double EffectiveAr() const;
  // The period: `period`, or by default twice the deck's length, longer if the vehicle drives
  // more than that (`cover`: its run-up, the deck and its own length), so that it never meets
  // the same profile twice.
  double EffectivePeriod(double deck_length, double cover = 0) const;
  int EffectiveTerms(double deck_length, double cover = 0) const;
};

struct IsoClass {
  char name;      // 'A'..'H'
  double gd_0_1;  // G_d(0.1 cycle/m), geometric mean of the class (m^3)
};

// The ISO 8608 class table; IsoClassByName returns nullptr for an unknown name.
const std::vector<IsoClass>& IsoClasses();
const IsoClass* IsoClassByName(const std::string& name);
// A_r of a one-sided G_d(0.1) (docs/model.md): A_r = 0.02 pi^2 G_d(0.1).
double ArFromGd(double gd_0_1);
double GdFromAr(double A_r);
// The class's A_r range: a factor 2 either side of its geometric mean in G_d.
void IsoClassArRange(const IsoClass& c, double* low, double* high);
// The class whose range holds A_r ("smooth" for 0, "beyond H" above it).
std::string ClassifyAr(double A_r);

// Reads the road object `r` (ConfigError naming the field).
RoadConfig ReadRoadConfig(ObjectReader r);

}  // namespace bridgemc

// A measured road profile: elevations (m) at stations x (m, deck coordinates: the first support
// at 0, negative on the approach) of one wheel track, or of the left and the right, used instead
// of eq. 5's random series.
//
// How it becomes the road the wheels meet (MeasuredSpectrum):
// 1. Each track's least-squares line is removed (a grade is the road's geometry, not its
//    unevenness; ISO 8608 analyses detrended profiles too; `detrend: false` keeps it). The
//    slopes removed are reported.
// 2. The stations are interpolated linearly onto a uniform fine grid (step <= half the median
//    station spacing) over one period P = the data's length + a closing stretch of
//    max(10 m, 5 %), on which the profile returns linearly from its last to its first value, so
//    that it is periodic without a jump. The closing stretch lies beyond the data, where no wheel
//    may go (CaseConfig refuses a run that would drive off the data, with a margin).
// 3. One FFT gives its Fourier series; the terms up to road.n_max (2.83 cycles/m, as the random
//    series) are kept, with the constant: r(x) = X_0 + sum_k Re(X_k exp(2 pi i k x / P)). The
//    constant matters: a run starts with the vehicle at rest on its tyres, so the road's height
//    under the wheels at the start is a jump the tyres meet (the paper's start; see the run-up).
//    From then on it is a series like eq. 5's with amplitudes and phases of its own, sampled by
//    RoadBatch::BuildSpectrum on the same grid, with the same tyre-patch average and the same
//    slope.
// Linear interpolation attenuates a wave of wavenumber n by sinc^2(pi n s) (s the station
// spacing): 6.5 % at 2.83 cycles/m for s = 5 cm, 1 % for s = 2 cm.
//
// Its unevenness (EstimateRoughness): the one-sided PSD G_d(n) of the detrended data (Hann window,
// periodogram), averaged in octave bands [0.1 2^(j - 1/2), 0.1 2^(j + 1/2)) cycles/m that lie
// wholly between 4 / (data length) and min(n_max, 1 / (4 s)), and fitted by ISO 8608's
// G_d(n) = G_d(0.1) (n / 0.1)^-2: for that spectrum a band's mean is G_d(0.1) 0.01 / (a b), so
// log G_d(0.1) is the mean over the bands of log(G_band) + 2 log(sqrt(a b) / 0.1), each band
// weighted by its periodogram bins (its log-mean's variance is ~ 1 / bins: the lowest octave of
// a 400 m profile holds 7 lines and scatters by tens of per cent). The waviness w of a free fit
// (log G_band against log n, the same weights) is reported beside it; ISO's classes assume w = 2.
#pragma once

#include <complex>
#include <string>
#include <vector>

namespace bridgemc {

struct MeasuredProfile {
  std::vector<double> x;      // stations (m), increasing
  std::vector<double> left;   // elevation (m) of the left track, or of both
  std::vector<double> right;  // of the right track; empty: one profile under both
  std::string source;         // where it was read from (a file name), for reports
  // Remove each track's least-squares line (its grade and level) before use (default). False:
  // the data as they are.
  bool detrend = true;

  bool empty() const { return x.empty(); }
  bool two_tracks() const { return !right.empty(); }
  // Sizes, finite values, increasing stations, the spacing and the point count within limits;
  // errors name road.profile's fields.
  bool IsValid(std::string* error) const;
  // The median spacing of the stations (m).
  double Spacing() const;
};

// The median gap between increasing stations x (m); 0 for fewer than two.
double MedianSpacing(const std::vector<double>& x);

// Reads a CSV of stations: a header naming the columns `x` and `left` (or `elevation`), and
// optionally `right`, then one row per station; '#' lines and blank lines skipped. Throws
// ConfigError naming `field` (and the line) for anything else.
MeasuredProfile ReadProfileCsv(const std::string& filename, const std::string& field);

// The roughness of one track's data, by the method above.
struct ProfileRoughness {
  double gd_0_1 = 0;             // G_d(0.1 cycle/m), m^3
  double A_r = 0;                // its A_r (0.02 pi^2 G_d(0.1))
  std::string iso_class;         // ClassifyAr(A_r)
  double waviness = 0;           // the free fit's w
  double n_low = 0, n_high = 0;  // cycles/m: the band the fit used
  int bands = 0;
};
ProfileRoughness EstimateRoughness(const std::vector<double>& x, const std::vector<double>& z,
                                   double n_max);

// The series of a measured profile (step 3 above): X_k, k = 1..terms, of each track (one, or left
// and right) for a period `period`.
struct MeasuredSpectrum {
  double period = 0;
  int terms = 0;
  std::vector<std::complex<double>> tracks[2];
  double mean[2] = {0, 0};  // the constant term X_0 (the data's level, after the line removed)
  double trend_slope[2] = {0, 0};  // the grade removed from each track
  double x_first = 0, x_last = 0;  // the data's range (m)
};
// Throws ConfigError (field road.profile) if the fine grid would exceed limits::kMaxProfileGrid.
MeasuredSpectrum MeasureSpectrum(const MeasuredProfile& profile, double n_max);
// Its period: the data's length and the closing stretch, max(10 m, 5 %).
double MeasuredPeriod(const MeasuredProfile& profile);

}  // namespace bridgemc

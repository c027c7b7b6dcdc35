// One sampled road profile: r(x) and r'(x) of eq. 5 on a fine periodic grid, built by one inverse
// FFT per sample, then read by cubic Hermite interpolation (exact values and slopes at the nodes).
//
// Why a grid: the series has N ~ 440 terms; summed under six wheels at every step it would cost
// more than all the dynamics. The grid holds >= 16 points per shortest wavelength, which keeps
// the interpolation within 1e-4 of the series' standard deviation (tests hold it to the direct
// sum).
//
// A tyre patch of length l averages the road under it: each term is multiplied by
// sinc(pi n_i l) = sin(pi n_i l) / (pi n_i l), exactly the moving average of a cosine.
//
// Invariants: after construction no member allocates; Build() may be called for every sample.
#pragma once

#include <complex>
#include <vector>

#include <unsupported/Eigen/FFT>

namespace bridgemc {

class RoadProfile {
 public:
  RoadProfile() = default;
  // terms N, period L_c (m), tyre patch length (m, 0 for a point contact).
  RoadProfile(int terms, double period, double patch_length);

  // Samples the series for A_r (m^3/cycle) and N phases (rad). A_r = 0 gives a flat road.
  void Build(double A_r, const double* phases);

  // r (m) and dr/dx at any x (the series is periodic, so the approach x < 0 is covered).
  void Evaluate(double x, double* r, double* drdx) const {
    double u = x * inv_step_;
    u -= static_cast<double>(grid_) * std::floor(u * inv_grid_);
    // Rounding can leave u == grid_ for x a hair below a multiple of the period (-1e-16, say):
    // wrap u itself, not only the index, or s would be grid_ and the cubic explode.
    if (u >= grid_) u -= grid_;
    int j = static_cast<int>(u);
    if (j >= grid_) j = grid_ - 1;
    const double s = u - j;
    const double s2 = s * s, s3 = s2 * s;
    const double r0 = r_[j], r1 = r_[j + 1];
    const double d0 = dr_[j] * step_, d1 = dr_[j + 1] * step_;
    *r = (1 - 3 * s2 + 2 * s3) * r0 + (s - 2 * s2 + s3) * d0 + (3 * s2 - 2 * s3) * r1 +
         (s3 - s2) * d1;
    *drdx = ((-6 * s + 6 * s2) * r0 + (1 - 4 * s + 3 * s2) * d0 + (6 * s - 6 * s2) * r1 +
             (3 * s2 - 2 * s) * d1) *
            inv_step_;
  }

  int terms() const { return terms_; }
  int grid_points() const { return grid_; }
  double period() const { return period_; }
  double patch_length() const { return patch_; }
  // a_i of term i = 1..N for the last Build (with the patch factor).
  double Amplitude(int i) const { return amplitude_[i - 1]; }
  // Variance of r over one period: sum of a_i^2 / 2.
  double Variance() const;

  // The series summed term by term: the reference that tests hold the grid to.
  static void DirectSum(double A_r, double period, double patch_length, const double* phases,
                        int terms, double x, double* r, double* drdx);

 private:
  int terms_ = 0;
  double period_ = 0, patch_ = 0;
  int grid_ = 0;
  double step_ = 0, inv_step_ = 0, inv_grid_ = 0;
  std::vector<double> unit_amplitude_;  // a_i for A_r = 1, with the patch factor
  std::vector<double> amplitude_;
  std::vector<double> r_, dr_;  // grid_ + 1 values, the last wraps to the first
  std::vector<std::complex<double>> spectrum_, signal_;
  Eigen::FFT<double> fft_;
};

// a_i / sqrt(A_r) for term i of the series: sqrt(4 (n_i / n_0)^-2 dn) times the patch factor.
double UnitAmplitude(int i, double period, double patch_length);

}  // namespace bridgemc

#include "road_profile.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace bridgemc {

double UnitAmplitude(int i, double period, double patch_length) {
  const double dn = 1.0 / period;
  const double n = i * dn;
  const double n0 = 1.0 / (2 * std::numbers::pi);
  double a = std::sqrt(4.0 * std::pow(n / n0, -2.0) * dn);
  if (patch_length > 0) {
    const double arg = std::numbers::pi * n * patch_length;
    a *= std::sin(arg) / arg;
  }
  return a;
}

RoadProfile::RoadProfile(int terms, double period, double patch_length)
    : terms_(terms), period_(period), patch_(patch_length) {
  if (terms < 0 || !(period > 0) || patch_length < 0)
    throw std::invalid_argument("RoadProfile: bad arguments");
  // At least 16 grid points per shortest wavelength L_c / N, and a power of two for the FFT.
  grid_ = 64;
  while (grid_ < 16 * terms + 2) grid_ *= 2;
  step_ = period / grid_;
  inv_step_ = 1.0 / step_;
  inv_grid_ = 1.0 / grid_;
  unit_amplitude_.resize(terms);
  for (int i = 1; i <= terms; ++i) unit_amplitude_[i - 1] = UnitAmplitude(i, period, patch_length);
  amplitude_.assign(terms, 0.0);
  r_.assign(grid_ + 1, 0.0);
  dr_.assign(grid_ + 1, 0.0);
  spectrum_.assign(grid_, {0.0, 0.0});
  signal_.assign(grid_, {0.0, 0.0});
  // Plan once, so that Build() does not allocate.
  fft_.inv(signal_.data(), spectrum_.data(), grid_);
}

void RoadProfile::Build(double A_r, const double* phases) {
  const double scale = std::sqrt(A_r);
  std::fill(spectrum_.begin(), spectrum_.end(), std::complex<double>(0.0, 0.0));
  // r + i r' is a complex signal whose spectrum at +k is (X_k + i Y_k) / 2 and at -k is
  // (conj X_k + i conj Y_k) / 2, with X_k = a_k e^{i theta_k} and Y_k = i K_k X_k (K_k = 2 pi n_k):
  // i Y_k = -K_k X_k and i conj Y_k = K_k conj X_k, so the two bins are real multiples of X_k and
  // its conjugate. One inverse FFT gives the profile (real part) and its slope (imaginary part).
  for (int i = 1; i <= terms_; ++i) {
    const double a = scale * unit_amplitude_[i - 1];
    amplitude_[i - 1] = a;
    const double K = 2 * std::numbers::pi * i / period_;
    const double re = a * std::cos(phases[i - 1]), im = a * std::sin(phases[i - 1]);
    spectrum_[i] += std::complex<double>(0.5 * (1 - K) * re, 0.5 * (1 - K) * im);
    spectrum_[grid_ - i] += std::complex<double>(0.5 * (1 + K) * re, -0.5 * (1 + K) * im);
  }
  fft_.inv(signal_.data(), spectrum_.data(), grid_);  // Eigen's inverse divides by grid_
  for (int j = 0; j < grid_; ++j) {
    r_[j] = signal_[j].real() * grid_;
    dr_[j] = signal_[j].imag() * grid_;
  }
  r_[grid_] = r_[0];
  dr_[grid_] = dr_[0];
}

double RoadProfile::Variance() const {
  double v = 0;
  for (double a : amplitude_) v += 0.5 * a * a;
  return v;
}

void RoadProfile::DirectSum(double A_r, double period, double patch_length, const double* phases,
                            int terms, double x, double* r, double* drdx) {
  double sr = 0, sd = 0;
  for (int i = 1; i <= terms; ++i) {
    const double a = std::sqrt(A_r) * UnitAmplitude(i, period, patch_length);
    const double k = 2 * std::numbers::pi * i / period;
    sr += a * std::cos(k * x + phases[i - 1]);
    sd -= a * k * std::sin(k * x + phases[i - 1]);
  }
  *r = sr;
  *drdx = sd;
}

}  // namespace bridgemc

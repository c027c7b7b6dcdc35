#include "road/road_batch.hpp"

#include <fftw3.h>

#include <algorithm>
#include <mutex>
#include <numbers>
#include <stdexcept>

namespace bridgemc::internal {

std::mutex& FftwPlanner() {
  // FFTW's planner is not thread-safe (its executor is): plans are made one at a time.
  static std::mutex m;
  return m;
}

double PatchFactor(double n, double patch_length) {
  if (!(patch_length > 0)) return 1.0;
  const double arg = std::numbers::pi * n * patch_length;
  return std::sin(arg) / arg;
}

double UnitAmplitude(int i, double period, double patch_length) {
  const double dn = 1.0 / period;
  const double n = i * dn;
  const double n0 = 1.0 / (2 * std::numbers::pi);
  double a = std::sqrt(4.0 * std::pow(n / n0, -2.0) * dn);
  if (patch_length > 0) a *= PatchFactor(n, patch_length);
  return a;
}

struct RoadBatch::Fft {
  fftw_complex* spectrum = nullptr;
  fftw_complex* signal = nullptr;
  fftw_plan plan = nullptr;
  explicit Fft(int n) {
    spectrum = fftw_alloc_complex(static_cast<std::size_t>(n));
    signal = fftw_alloc_complex(static_cast<std::size_t>(n));
    if (!spectrum || !signal) throw std::bad_alloc();
    std::lock_guard<std::mutex> lock(FftwPlanner());
    // ESTIMATE: the plan follows fixed rules, so every plan of this size computes the same bits.
    plan = fftw_plan_dft_1d(n, spectrum, signal, FFTW_BACKWARD, FFTW_ESTIMATE);
    if (!plan) throw std::runtime_error("FFTW could not plan a transform of " + std::to_string(n));
  }
  ~Fft() {
    {
      std::lock_guard<std::mutex> lock(FftwPlanner());
      fftw_destroy_plan(plan);
    }
    fftw_free(spectrum);
    fftw_free(signal);
  }
};

RoadBatch::RoadBatch(int terms, double period, double patch_length, int lanes)
    : terms_(terms), lanes_(lanes), period_(period), patch_(patch_length) {
  if (terms < 0 || !(period > 0) || patch_length < 0 || lanes < 1)
    throw std::invalid_argument("RoadBatch: bad arguments");
  // At least 16 grid points per shortest wavelength L_c / N, and a power of two for the FFT.
  grid_ = 64;
  while (grid_ < 16 * terms + 2) grid_ *= 2;
  step_ = period / grid_;
  inv_step_ = 1.0 / step_;
  inv_grid_ = 1.0 / grid_;
  unit_amplitude_.resize(terms);
  patch_factor_.resize(terms);
  for (int i = 1; i <= terms; ++i) {
    unit_amplitude_[i - 1] = internal::UnitAmplitude(i, period, patch_length);
    patch_factor_[i - 1] = PatchFactor(i / period, patch_length);
  }
  const std::size_t values = static_cast<std::size_t>(grid_ + 1) * lanes_;
  r_.assign(values, 0.0);
  dr_.assign(values, 0.0);
  fft_ = std::make_unique<Fft>(grid_);
}

RoadBatch::RoadBatch() = default;
RoadBatch::~RoadBatch() = default;
RoadBatch::RoadBatch(RoadBatch&&) noexcept = default;
RoadBatch& RoadBatch::operator=(RoadBatch&&) noexcept = default;

void RoadBatch::Flatten(int lane) {
  for (int j = 0; j <= grid_; ++j) {
    r_[static_cast<std::size_t>(j) * lanes_ + lane] = 0.0;
    dr_[static_cast<std::size_t>(j) * lanes_ + lane] = 0.0;
  }
}

void RoadBatch::Build(int lane, double A_r, const double* phases) {
  if (!(A_r > 0) || terms_ == 0) {
    Flatten(lane);
    return;
  }
  const double scale = std::sqrt(A_r);
  Fill(lane, [&](int i, double* re, double* im) {
    const double a = scale * unit_amplitude_[i - 1];
    *re = a * std::cos(phases[i - 1]), *im = a * std::sin(phases[i - 1]);
  });
}

void RoadBatch::BuildSpectrum(int lane, const std::complex<double>* X, double X0) {
  Fill(lane, [&](int i, double* re, double* im) {
    *re = patch_factor_[i - 1] * X[i - 1].real(), *im = patch_factor_[i - 1] * X[i - 1].imag();
  });
  for (int j = 0; j <= grid_; ++j) r_[static_cast<std::size_t>(j) * lanes_ + lane] += X0;
}

template <class Term>
void RoadBatch::Fill(int lane, Term term) {
  fftw_complex* spec = fft_->spectrum;
  std::fill(&spec[0][0], &spec[0][0] + 2 * static_cast<std::size_t>(grid_), 0.0);
  // r + i r' is a complex signal whose spectrum at +k is (X_k + i Y_k) / 2 and at -k is
  // (conj X_k + i conj Y_k) / 2, with X_k = a_k e^{i theta_k} and Y_k = i K_k X_k (K_k = 2 pi n_k):
  // i Y_k = -K_k X_k and i conj Y_k = K_k conj X_k, so the two bins are real multiples of X_k and
  // its conjugate. One inverse FFT gives the profile (real part) and its slope (imaginary part).
  for (int i = 1; i <= terms_; ++i) {
    double re, im;
    term(i, &re, &im);
    const double K = 2 * std::numbers::pi * i / period_;
    spec[i][0] += 0.5 * (1 - K) * re;
    spec[i][1] += 0.5 * (1 - K) * im;
    spec[grid_ - i][0] += 0.5 * (1 + K) * re;
    spec[grid_ - i][1] += -0.5 * (1 + K) * im;
  }
  fftw_execute(fft_->plan);  // unnormalised: exactly the sum over the bins
  const fftw_complex* sig = fft_->signal;
  for (int j = 0; j < grid_; ++j) {
    r_[static_cast<std::size_t>(j) * lanes_ + lane] = sig[j][0];
    dr_[static_cast<std::size_t>(j) * lanes_ + lane] = sig[j][1];
  }
  r_[static_cast<std::size_t>(grid_) * lanes_ + lane] = sig[0][0];
  dr_[static_cast<std::size_t>(grid_) * lanes_ + lane] = sig[0][1];
}

void RoadBatch::EvaluateLane(double x, int lane, double* r, double* drdx) const {
  const Node n = At(x);
  const std::size_t a = static_cast<std::size_t>(n.j) * lanes_ + lane, b = a + lanes_;
  *r = n.h[0] * r_[a] + n.h[1] * dr_[a] + n.h[2] * r_[b] + n.h[3] * dr_[b];
  *drdx = n.g[0] * r_[a] + n.g[1] * dr_[a] + n.g[2] * r_[b] + n.g[3] * dr_[b];
  if (defects_.empty()) return;
  double d, dd;
  DefectsAt(x, &d, &dd);
  *r += d, *drdx += dd;
}

}  // namespace bridgemc::internal

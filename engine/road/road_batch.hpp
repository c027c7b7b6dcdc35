// The sampled road profiles of a batch of runs: r(x) and r'(x) of eq. 5 for every lane on one fine
// periodic grid, built by one inverse FFT per lane, read by cubic Hermite interpolation (exact
// values and slopes at the nodes).
//
// Why a grid: the series has N ~ 440 terms; summed under six wheels at every step it would cost
// more than all the dynamics. The grid holds >= 16 points per shortest wavelength, which keeps
// the interpolation within 1e-4 of the series' standard deviation (tests hold it to the direct
// sum). Why lanes interleaved: the lanes of a batch run in lockstep, so every wheel reads every
// lane's road at the same x; the grid index and the Hermite weights are computed once, and the
// values of all lanes at a node are contiguous (one vector load).
//
// A tyre patch of length l averages the road under it: each term is multiplied by
// sinc(pi n_i l) = sin(pi n_i l) / (pi n_i l), exactly the moving average of a cosine.
//
// The FFT is FFTW's (a complex transform of the grid's size, planned with FFTW_ESTIMATE: the plan
// is chosen by fixed rules, never by timing, so every workspace of a build on a machine computes
// the same bits). It costs ~37 us for 8192 points, against ~290 us for Eigen's kissfft.
//
// Invariants: after construction nothing allocates; Build() may be called for every sample; a
// lane's values depend only on its own A_r and phases, never on the other lanes.
#pragma once

#include <cmath>
#include <complex>
#include <cstddef>
#include <memory>
#include <mutex>
#include <vector>

#include "bridgemc/road_config.hpp"

namespace bridgemc::internal {

class RoadBatch {
 public:
  RoadBatch();
  // terms N, period L_c (m), tyre patch length (m, 0 for a point contact), lanes of the batch.
  RoadBatch(int terms, double period, double patch_length, int lanes);
  ~RoadBatch();
  RoadBatch(RoadBatch&&) noexcept;
  RoadBatch& operator=(RoadBatch&&) noexcept;
  RoadBatch(const RoadBatch&) = delete;
  RoadBatch& operator=(const RoadBatch&) = delete;

  // Samples the series of lane `lane` for A_r (m^3/cycle) and N phases (rad). A_r = 0 (or no
  // phases, Flatten) gives a flat road.
  void Build(int lane, double A_r, const double* phases);
  // Samples a series of explicit complex amplitudes X_k (k = 1..N) and a constant X_0:
  // r = X_0 + sum Re(X_k e^{i K_k x}), a measured profile's (MeasureSpectrum), with the tyre
  // patch's average applied.
  void BuildSpectrum(int lane, const std::complex<double>* X, double X0);
  void Flatten(int lane);

  // r (m) and dr/dx of lanes 0..W-1 at x (the series is periodic: the approach x < 0 is covered).
  template <int W>
  void Evaluate(double x, double* __restrict r, double* __restrict drdx) const {
    const Node n = At(x);
    const double* __restrict r0 = r_.data() + static_cast<std::size_t>(n.j) * lanes_;
    const double* __restrict d0 = dr_.data() + static_cast<std::size_t>(n.j) * lanes_;
    const double* __restrict r1 = r0 + lanes_;
    const double* __restrict d1 = d0 + lanes_;
    for (int l = 0; l < W; ++l) {
      r[l] = n.h[0] * r0[l] + n.h[1] * d0[l] + n.h[2] * r1[l] + n.h[3] * d1[l];
      drdx[l] = n.g[0] * r0[l] + n.g[1] * d0[l] + n.g[2] * r1[l] + n.g[3] * d1[l];
    }
    if (defects_.empty()) return;
    double d, dd;
    DefectsAt(x, &d, &dd);
    for (int l = 0; l < W; ++l) r[l] += d, drdx[l] += dd;
  }
  // The local defects on top of every lane's profile (RoadConfig::defects; none by default).
  void SetDefects(std::vector<RoadDefect> defects) { defects_ = std::move(defects); }
  // Their height and slope at x, summed.
  void DefectsAt(double x, double* r, double* drdx) const {
    *r = *drdx = 0.0;
    for (const RoadDefect& d : defects_) {
      double h, s;
      d.At(x, &h, &s);
      *r += h, *drdx += s;
    }
  }
  // One lane's r and r' at x (the same arithmetic as Evaluate<W>).
  void EvaluateLane(double x, int lane, double* r, double* drdx) const;

  int lanes() const { return lanes_; }
  int terms() const { return terms_; }
  int grid_points() const { return grid_; }
  double period() const { return period_; }
  double patch_length() const { return patch_; }
  // a_i / sqrt(A_r) of term i = 1..N (with the patch factor).
  double UnitAmplitude(int i) const { return unit_amplitude_[i - 1]; }

 private:
  // Where x falls on the grid: the node j below it and the cubic Hermite weights of (r_j, r'_j,
  // r_j+1, r'_j+1) for the value (h) and the slope (g). The same for every lane.
  struct Node {
    int j;
    double h[4], g[4];
  };
  Node At(double x) const {
    double u = x * inv_step_;
    u -= static_cast<double>(grid_) * std::floor(u * inv_grid_);
    // Rounding can leave u == grid_ for x a hair below a multiple of the period (-1e-16, say):
    // wrap u itself, not only the index, or s would be grid_ and the cubic explode.
    if (u >= grid_) u -= grid_;
    Node n;
    n.j = static_cast<int>(u);
    if (n.j >= grid_) n.j = grid_ - 1;
    const double s = u - n.j;
    const double s2 = s * s, s3 = s2 * s;
    n.h[0] = 1 - 3 * s2 + 2 * s3, n.h[1] = (s - 2 * s2 + s3) * step_;
    n.h[2] = 3 * s2 - 2 * s3, n.h[3] = (s3 - s2) * step_;
    n.g[0] = (-6 * s + 6 * s2) * inv_step_, n.g[1] = 1 - 4 * s + 3 * s2;
    n.g[2] = (6 * s - 6 * s2) * inv_step_, n.g[3] = 3 * s2 - 2 * s;
    return n;
  }

  // Lane `lane`'s grid from the terms' complex amplitudes (with the patch factor): one FFT.
  template <class Term>
  void Fill(int lane, Term term);

  struct Fft;  // FFTW's plan and buffers
  int terms_ = 0, lanes_ = 0, grid_ = 0;
  double period_ = 0, patch_ = 0;
  double step_ = 0, inv_step_ = 0, inv_grid_ = 0;
  std::vector<double> unit_amplitude_;
  std::vector<double> patch_factor_;  // sinc(pi n_i l) of term i (1 for a point contact)
  // (grid_ + 1) x lanes_, lane fastest; node grid_ repeats node 0 (the period's wrap).
  std::vector<double> r_, dr_;
  std::vector<RoadDefect> defects_;
  std::unique_ptr<Fft> fft_;
};

// The lock every FFTW plan is made under (the planner is not thread-safe; plans run in parallel).
std::mutex& FftwPlanner();

// sinc(pi n l): the average of a cosine of wavenumber n (cycles/m) over a patch of length l (m).
double PatchFactor(double n, double patch_length);
// a_i / sqrt(A_r) for term i of the series: sqrt(4 (n_i / n_0)^-2 dn) times the patch factor.
double UnitAmplitude(int i, double period, double patch_length);

}  // namespace bridgemc::internal

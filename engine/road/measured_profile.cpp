#include "bridgemc/measured_profile.hpp"

#include <fftw3.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <mutex>
#include <numbers>
#include <sstream>

#include "bridgemc/config_error.hpp"
#include "bridgemc/input_file.hpp"
#include "bridgemc/limits.hpp"
#include "bridgemc/road_config.hpp"
#include "bridgemc/validation.hpp"
#include "road/road_batch.hpp"

namespace bridgemc {

bool MeasuredProfile::IsValid(std::string* error) const {
  namespace lim = limits;
  const std::string f = "road.profile";
  if (x.size() < 2) return Fail(error, f + ".x: needs at least 2 stations");
  if (x.size() > static_cast<std::size_t>(lim::kMaxProfilePoints))
    return Fail(error, f + ".x: " + std::to_string(x.size()) +
                           " stations, must be <= " + std::to_string(lim::kMaxProfilePoints));
  if (left.size() != x.size())
    return Fail(error, f + ".left: " + std::to_string(left.size()) + " elevations for " +
                           std::to_string(x.size()) + " stations");
  if (!right.empty() && right.size() != x.size())
    return Fail(error, f + ".right: " + std::to_string(right.size()) + " elevations for " +
                           std::to_string(x.size()) + " stations");
  for (std::size_t i = 0; i < x.size(); ++i) {
    std::string at = std::to_string(i);  // "[i]", built in steps (GCC 12's -Wrestrict)
    at.insert(0, 1, '[').push_back(']');
    if (!std::isfinite(x[i])) return Fail(error, f + ".x" + at + ": must be a finite number (m)");
    if (std::abs(x[i]) > lim::kMaxRoadPeriod)
      return Fail(error, f + ".x" + at + ": must be within " + Num(lim::kMaxRoadPeriod) + " m");
    if (i > 0 && !(x[i] > x[i - 1]))
      return Fail(error, f + ".x" + at + ": stations must increase (" + Num(x[i]) + " after " +
                             Num(x[i - 1]) + ")");
    if (i > 0 && x[i] - x[i - 1] > lim::kMaxProfileSpacing)
      return Fail(error, f + ".x" + at + ": a gap of " + Num(x[i] - x[i - 1]) +
                             " m after the station before, must be <= " +
                             Num(lim::kMaxProfileSpacing) + " m (ISO 8608 asks for 0.25 m)");
    for (const auto* track : {&left, &right}) {
      if (track->empty()) continue;
      const std::string name = track == &left ? ".left" : ".right";
      const double z = (*track)[i];
      if (!std::isfinite(z)) return Fail(error, f + name + at + ": must be a finite number (m)");
      if (!InMagnitude(error, f + name + at, z, lim::kMaxProfileElevation, "m",
                       "an elevation above or below any road"))
        return false;
      if (i > 0) {
        const double slope = (z - (*track)[i - 1]) / (x[i] - x[i - 1]);
        if (!InMagnitude(error, f + name + at, slope, lim::kMaxProfileSlope,
                         "rise per m from the station before",
                         "steeper than 45 degrees: no road; elevations in m?"))
          return false;
      }
    }
  }
  return true;
}

double MeasuredProfile::Spacing() const { return MedianSpacing(x); }

double MedianSpacing(const std::vector<double>& x) {
  std::vector<double> d;
  for (std::size_t i = 1; i < x.size(); ++i) d.push_back(x[i] - x[i - 1]);
  if (d.empty()) return 0;
  std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
  return d[d.size() / 2];
}

MeasuredProfile ReadProfileCsv(const std::string& filename, const std::string& field) {
  // A regular file of bounded size (input_file.hpp): /dev/zero or a FIFO is refused at once.
  std::istringstream in(ReadInputFile(filename, field, limits::kMaxProfileBytes));
  MeasuredProfile p;
  p.source = filename;
  std::string line;
  int line_no = 0, cx = -1, cl = -1, cr = -1;
  std::size_t columns = 0;
  auto split = [](const std::string& s) {
    std::vector<std::string> out;
    std::stringstream ss(s);
    std::string cell;
    while (std::getline(ss, cell, ',')) {
      const auto a = cell.find_first_not_of(" \t\r"), b = cell.find_last_not_of(" \t\r");
      out.push_back(a == std::string::npos ? "" : cell.substr(a, b - a + 1));
    }
    return out;
  };
  while (std::getline(in, line)) {
    ++line_no;
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    const std::vector<std::string> cells = split(line);
    const std::string at = field + " (" + filename + " line " + std::to_string(line_no) + ")";
    if (cx < 0) {
      for (std::size_t c = 0; c < cells.size(); ++c) {
        const std::string& n = cells[c];
        int* slot = n == "x"                            ? &cx
                    : (n == "left" || n == "elevation") ? &cl
                    : n == "right"                      ? &cr
                                                        : nullptr;
        if (!slot)
          throw ConfigError(at, "unknown column \"" + n + "\" (x, left or elevation, right)");
        if (*slot >= 0) throw ConfigError(at, "column \"" + n + "\" named twice");
        *slot = static_cast<int>(c);
      }
      if (cx < 0 || cl < 0)
        throw ConfigError(at, "the header must name the columns x and left (or elevation)");
      columns = cells.size();
      continue;
    }
    if (cells.size() != columns)
      throw ConfigError(
          at, std::to_string(cells.size()) + " fields, the header has " + std::to_string(columns));
    auto number = [&](int c) {
      const std::string& s = cells[static_cast<std::size_t>(c)];
      char* end = nullptr;
      const double v = std::strtod(s.c_str(), &end);
      if (s.empty() || *end != '\0' || !std::isfinite(v))
        throw ConfigError(at, "\"" + s + "\" is not a finite number");
      return v;
    };
    p.x.push_back(number(cx));
    p.left.push_back(number(cl));
    if (cr >= 0) p.right.push_back(number(cr));
    if (p.x.size() > static_cast<std::size_t>(limits::kMaxProfilePoints))
      throw ConfigError(at, "more than " + std::to_string(limits::kMaxProfilePoints) + " stations");
  }
  if (cx < 0) throw ConfigError(field, "\"" + filename + "\" has no header (x,left[,right])");
  if (p.x.size() < 2)
    throw ConfigError(field, "\"" + filename + "\" holds " + std::to_string(p.x.size()) +
                                 " stations below its header; a profile needs at least 2");
  return p;
}

namespace {

// The least-squares line a + b x of z over x.
void Trend(const std::vector<double>& x, const std::vector<double>& z, double* a, double* b) {
  const double n = static_cast<double>(x.size());
  double mx = 0, mz = 0;
  for (std::size_t i = 0; i < x.size(); ++i) mx += x[i] / n, mz += z[i] / n;
  double sxx = 0, sxz = 0;
  for (std::size_t i = 0; i < x.size(); ++i)
    sxx += (x[i] - mx) * (x[i] - mx), sxz += (x[i] - mx) * (z[i] - mz);
  *b = sxx > 0 ? sxz / sxx : 0.0;
  *a = mz - *b * mx;
}

// z - trend, linearly interpolated at x0 + j h for j = 0..count-1 (within the data).
std::vector<double> Resample(const std::vector<double>& x, const std::vector<double>& z, double a,
                             double b, double x0, double h, std::size_t count) {
  std::vector<double> out(count);
  std::size_t k = 0;
  for (std::size_t j = 0; j < count; ++j) {
    const double at = std::min(x0 + static_cast<double>(j) * h, x.back());
    while (k + 2 < x.size() && x[k + 1] < at) ++k;
    const double t = (at - x[k]) / (x[k + 1] - x[k]);
    const double zi = z[k] + std::clamp(t, 0.0, 1.0) * (z[k + 1] - z[k]);
    out[j] = zi - (a + b * at);
  }
  return out;
}

// A forward DFT of `in` (FFTW, planned under the shared lock): out_k = sum_j in_j e^{-2 pi i jk/n}.
std::vector<std::complex<double>> Forward(const std::vector<double>& in) {
  const int n = static_cast<int>(in.size());
  fftw_complex* buf = fftw_alloc_complex(static_cast<std::size_t>(n));
  if (!buf) throw std::bad_alloc();
  fftw_plan plan;
  {
    std::lock_guard<std::mutex> lock(internal::FftwPlanner());
    plan = fftw_plan_dft_1d(n, buf, buf, FFTW_FORWARD, FFTW_ESTIMATE);
  }
  for (int j = 0; j < n; ++j) buf[j][0] = in[static_cast<std::size_t>(j)], buf[j][1] = 0.0;
  fftw_execute(plan);
  std::vector<std::complex<double>> out(static_cast<std::size_t>(n));
  for (int j = 0; j < n; ++j) out[static_cast<std::size_t>(j)] = {buf[j][0], buf[j][1]};
  {
    std::lock_guard<std::mutex> lock(internal::FftwPlanner());
    fftw_destroy_plan(plan);
  }
  fftw_free(buf);
  return out;
}

std::size_t PowerOfTwoAtLeast(double v) {
  std::size_t n = 64;
  while (static_cast<double>(n) < v) n *= 2;
  return n;
}

}  // namespace

ProfileRoughness EstimateRoughness(const std::vector<double>& x, const std::vector<double>& z,
                                   double n_max) {
  ProfileRoughness r;
  const double s = MedianSpacing(x);
  const double length = x.back() - x.front();
  double a, b;
  Trend(x, z, &a, &b);
  // Uniform samples at half the station spacing over the data, Hann-windowed (at most
  // kMaxProfileGrid of them: a study estimates before MeasureSpectrum refuses a finer grid).
  const double h = std::max(s / 2, length / limits::kMaxProfileGrid);
  const auto m = static_cast<std::size_t>(std::floor(length / h)) + 1;
  std::vector<double> u = Resample(x, z, a, b, x.front(), h, m);
  double wsum = 0;
  for (std::size_t j = 0; j < m; ++j) {
    const double w = 0.5 * (1 - std::cos(2 * std::numbers::pi * j / (m - 1)));
    u[j] *= w;
    wsum += w * w;
  }
  const std::size_t nfft = PowerOfTwoAtLeast(static_cast<double>(m));
  u.resize(nfft, 0.0);
  const auto Y = Forward(u);
  const double dn = 1.0 / (nfft * h);
  // One-sided PSD: G(n_k) = 2 h |Y_k|^2 / sum w^2 (a white noise of variance s2 gives 2 h s2).
  auto G = [&](std::size_t k) { return 2 * h * std::norm(Y[k]) / wsum; };
  r.n_low = 4.0 / length;
  r.n_high = std::min(n_max, 1.0 / (4 * s));
  double sum_fixed = 0, sw = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (int j = -12; j <= 12; ++j) {
    const double lo = 0.1 * std::pow(2.0, j - 0.5), hi = 0.1 * std::pow(2.0, j + 0.5);
    if (lo < r.n_low || hi > r.n_high) continue;
    double sum = 0;
    int count = 0;
    for (auto k = static_cast<std::size_t>(std::ceil(lo / dn)); k * dn < hi && k < nfft / 2; ++k)
      sum += G(k), ++count;
    if (count < 2) continue;
    // Weighted by its bins: a band's log-mean has a variance ~ 1 / bins (the low bands hold few
    // lines, each periodogram bin scatters by its own size).
    const double band = sum / count, centre = std::sqrt(lo * hi), c = count;
    sum_fixed += c * (std::log(band) + 2 * std::log(centre / 0.1));
    const double lx = std::log(centre / 0.1), ly = std::log(band);
    sw += c, sx += c * lx, sy += c * ly, sxx += c * lx * lx, sxy += c * lx * ly;
    ++r.bands;
  }
  if (r.bands == 0) return r;
  r.gd_0_1 = std::exp(sum_fixed / sw);
  r.A_r = ArFromGd(r.gd_0_1);
  r.iso_class = ClassifyAr(r.A_r);
  r.waviness = r.bands >= 2 ? -(sw * sxy - sx * sy) / (sw * sxx - sx * sx) : 2.0;
  return r;
}

double MeasuredPeriod(const MeasuredProfile& profile) {
  const double length = profile.x.back() - profile.x.front();
  return length + std::max(10.0, 0.05 * length);
}

MeasuredSpectrum MeasureSpectrum(const MeasuredProfile& profile, double n_max) {
  MeasuredSpectrum m;
  m.x_first = profile.x.front();
  m.x_last = profile.x.back();
  const double length = m.x_last - m.x_first;
  m.period = MeasuredPeriod(profile);
  m.terms = static_cast<int>(std::ceil(n_max * m.period - 1e-9));
  // The fine grid: at most half the station spacing and 1 / (16 n_max), a power of two.
  const double target = std::min(profile.Spacing() / 2, 1.0 / (16 * n_max));
  const double points = m.period / target;
  if (!(points <= limits::kMaxProfileGrid))
    throw ConfigError("road.profile",
                      Num(m.period) + " m at a step of " + Num(target) + " m is " + Num(points) +
                          " grid points, must be <= " + std::to_string(limits::kMaxProfileGrid) +
                          " (a shorter profile, coarser stations, or a lower road.n_max)");
  const std::size_t F = PowerOfTwoAtLeast(points);
  const double h = m.period / static_cast<double>(F);
  const std::size_t inside = static_cast<std::size_t>(std::floor(length / h)) + 1;
  for (int side = 0; side < (profile.two_tracks() ? 2 : 1); ++side) {
    const std::vector<double>& z = side == 0 ? profile.left : profile.right;
    double a = 0, b = 0;
    if (profile.detrend) Trend(profile.x, z, &a, &b);
    m.trend_slope[side] = b;
    std::vector<double> u = Resample(profile.x, z, a, b, m.x_first, h, inside);
    // The closing stretch: linearly from the last value back to the first.
    const double last = u.back(), first = u.front();
    const double x_end = static_cast<double>(inside - 1) * h;
    u.resize(F);
    for (std::size_t j = inside; j < F; ++j) {
      const double t = (static_cast<double>(j) * h - x_end) / (m.period - x_end);
      u[j] = last + t * (first - last);
    }
    const auto Y = Forward(u);
    // u_j = sum_k Re(X_k e^{2 pi i k j / F}) with X_k = 2 Y_k / F about x_first; about x = 0 the
    // phase turns by -K_k x_first.
    m.mean[side] = Y[0].real() / double(F);
    auto& X = m.tracks[side];
    X.resize(static_cast<std::size_t>(m.terms));
    for (int k = 1; k <= m.terms; ++k) {
      const std::complex<double> c =
          k < static_cast<int>(F / 2) ? 2.0 * Y[static_cast<std::size_t>(k)] / double(F) : 0.0;
      X[static_cast<std::size_t>(k - 1)] =
          c * std::polar(1.0, -2 * std::numbers::pi * k * m.x_first / m.period);
    }
  }
  return m;
}

}  // namespace bridgemc

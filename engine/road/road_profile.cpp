#include "road/road_profile.hpp"

#include <cmath>
#include <numbers>

namespace bridgemc::internal {

double RoadProfile::Amplitude(int i) const {
  return A_r_ > 0 ? std::sqrt(A_r_) * batch_.UnitAmplitude(i) : 0.0;
}

double RoadProfile::Variance() const {
  double v = 0;
  for (int i = 1; i <= terms(); ++i) v += 0.5 * Amplitude(i) * Amplitude(i);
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

}  // namespace bridgemc::internal

// The vehicle's motion along the deck: a constant speed, or a constant acceleration (braking when
// negative) from its speed at the start of the run. Kinematics only: the longitudinal inertia
// forces of the vehicle (the axle-load transfer under braking) are neglected, and the wheels
// roll. A braking vehicle that comes to rest stays where it stopped.
//
// Invariant: with acceleration 0 every value is the constant-speed expression (Distance(t) is
// v0 * t, the step count distance / (v0 dt)), so a case without acceleration gives the bits it
// gave before acceleration existed.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

namespace bridgemc {

struct Motion {
  double v0 = 0;  // m/s at t = 0
  double a = 0;   // m/s^2

  // Distance driven by time t (m).
  double Distance(double t) const {
    if (a == 0) return v0 * t;
    if (a < 0 && t >= v0 / -a) return v0 * v0 / (-2 * a);  // at rest since t = v0 / -a
    return v0 * t + 0.5 * a * t * t;
  }
  double Speed(double t) const { return a == 0 ? v0 : std::max(0.0, v0 + a * t); }
  // Whether the vehicle drives `distance` before it stops.
  bool Reaches(double distance) const { return a >= 0 || v0 * v0 + 2 * a * distance > 0; }
  // Time to drive `distance` (infinite if it stops before).
  double TimeTo(double distance) const {
    if (a == 0) return distance / v0;
    if (!Reaches(distance)) return std::numeric_limits<double>::infinity();
    return (std::sqrt(v0 * v0 + 2 * a * distance) - v0) / a;
  }
  double SpeedAt(double distance) const { return Speed(TimeTo(distance)); }
};

// Time steps of a run that drives `distance` then lets the deck vibrate for `tail` seconds, in
// double (bounded by the caller before any cast; infinite if the vehicle stops before).
inline double RunSteps(const Motion& m, double distance, double dt, double tail) {
  const double drive = m.a == 0 ? std::ceil(distance / (m.v0 * dt) - 1e-9)
                                : std::ceil(m.TimeTo(distance) / dt - 1e-9);
  return drive + std::ceil(tail / dt - 1e-9);
}

}  // namespace bridgemc

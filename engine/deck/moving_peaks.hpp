// The largest |quasi-static value| of each effect as a vehicle's static wheel loads move along
// each path: the one loop of Deck::QuasiStaticPeaks for every deck model. The deck gives, for a
// wheel at (x, y) with its static load, what that wheel adds to each effect.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include "bridgemc/vehicle_model.hpp"

namespace bridgemc::internal {

// add(contact index, x, y, values) adds the contact's share to values[0 .. effects); it is called
// for every contact at every position, the vehicle's front moved by `step` from x = 0 to `end`.
template <class AddContact>
std::vector<std::vector<double>> MovingPeaks(const VehicleModel& vehicle,
                                             const std::vector<double>& paths_y, double step,
                                             double end, int effects, AddContact add) {
  std::vector<std::vector<double>> peaks;
  for (const double path_y : paths_y) {
    std::vector<double> peak(static_cast<std::size_t>(effects), 0.0),
        v(static_cast<std::size_t>(effects));
    for (double front = 0; front <= end; front += step) {
      std::fill(v.begin(), v.end(), 0.0);
      for (std::size_t ci = 0; ci < vehicle.contacts.size(); ++ci) {
        const VehicleContact& c = vehicle.contacts[ci];
        add(ci, front - c.behind_front, path_y + c.y_offset, v.data());
      }
      for (std::size_t i = 0; i < v.size(); ++i) peak[i] = std::max(peak[i], std::abs(v[i]));
    }
    peaks.push_back(std::move(peak));
  }
  return peaks;
}

}  // namespace bridgemc::internal

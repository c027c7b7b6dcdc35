// The random part of one run: roughness A_r and the phases of each wheel track.
#pragma once

#include <vector>

#include "road_config.hpp"
#include "road_phases.hpp"

namespace bridgemc {

struct RoadSample {
  double A_r = 0.0;
  std::vector<double> left;   // phases of the left track (or of the shared profile)
  std::vector<double> right;  // phases of the right track; empty when the tracks share one
};

// Phases of `terms` terms: the configuration's explicit list when it has one, else drawn from
// `random` (left and right streams for independent tracks).
RoadSample DrawRoadSample(const RoadConfig& road, int terms, double A_r,
                          const SampleRandom& random);

}  // namespace bridgemc

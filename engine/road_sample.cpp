#include "road_sample.hpp"

namespace bridgemc {

RoadSample DrawRoadSample(const RoadConfig& road, int terms, double A_r,
                          const SampleRandom& random) {
  RoadSample s;
  s.A_r = A_r;
  if (!road.phases.empty()) {
    s.left.assign(road.phases.begin(), road.phases.begin() + terms);
    if (road.independent_tracks)
      s.right.assign(road.phases.begin() + terms, road.phases.begin() + 2 * terms);
    return s;
  }
  s.left = random.Phases(SampleRandom::kPhaseLeft, terms);
  if (road.independent_tracks) s.right = random.Phases(SampleRandom::kPhaseRight, terms);
  return s;
}

}  // namespace bridgemc

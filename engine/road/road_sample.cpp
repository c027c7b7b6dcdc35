#include "bridgemc/road_sample.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace bridgemc {

double PhaseHalfWidth(double gamma) {
  if (!(gamma < 1)) return 0.0;
  if (!(gamma > 0)) return std::numbers::pi;
  // sin(w) / w falls from 1 to 0 on [0, pi]: bisect until the interval stops shrinking.
  double lo = 0, hi = std::numbers::pi;
  for (int k = 0; k < 200; ++k) {
    const double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) break;
    (std::sin(mid) / mid > gamma ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

TrackCoherence TrackCoherence::For(const RoadConfig& road, int terms, double period) {
  TrackCoherence c;
  if (road.tracks != RoadTracks::kCoherent) return c;
  c.half_width.resize(terms);
  for (int i = 1; i <= terms; ++i)
    c.half_width[i - 1] = PhaseHalfWidth(std::sqrt(road.CoherenceAt(i / period)));
  return c;
}

namespace {
// The right track of a coherent pair: the left's phases turned by delta_i = w_i (2 u_i - 1), u_i
// number i of the right track's stream.
std::vector<double> CoherentTrack(const std::vector<double>& left, const TrackCoherence& c,
                                  const SampleRandom& random, SampleRandom::Purpose stream) {
  std::vector<double> right(left.size());
  for (std::size_t i = 0; i < left.size(); ++i)
    right[i] =
        left[i] + c.half_width[i] * (2 * random.Uniform(stream, static_cast<std::uint32_t>(i)) - 1);
  return right;
}
}  // namespace

RoadSample DrawRoadSample(const RoadConfig& road, int terms, double A_r, const SampleRandom& random,
                          int lanes, const TrackCoherence* coherence) {
  RoadSample s;
  s.A_r = A_r;
  if (!road.phases.empty()) {
    s.left.assign(road.phases.begin(), road.phases.begin() + terms);
    if (road.two_tracks())
      s.right.assign(road.phases.begin() + terms, road.phases.begin() + 2 * terms);
    return s;
  }
  const bool coherent = road.tracks == RoadTracks::kCoherent;
  if (coherent && (!coherence || static_cast<int>(coherence->half_width.size()) != terms))
    throw std::logic_error("DrawRoadSample: coherent tracks need their TrackCoherence");
  // A lane's right track: its own stream, independent or turned from the left.
  auto right_of = [&](const std::vector<double>& left, SampleRandom::Purpose stream) {
    return coherent ? CoherentTrack(left, *coherence, random, stream)
                    : random.Phases(stream, terms);
  };
  s.left = random.Phases(SampleRandom::kPhaseLeft, terms);
  if (road.two_tracks()) s.right = right_of(s.left, SampleRandom::kPhaseRight);
  for (int k = 1; k < lanes; ++k) {
    s.lanes_left.push_back(random.Phases(SampleRandom::LaneTrack(k, false), terms));
    if (road.two_tracks())
      s.lanes_right.push_back(right_of(s.lanes_left.back(), SampleRandom::LaneTrack(k, true)));
  }
  return s;
}

}  // namespace bridgemc

// The random part of one run: roughness A_r and the phases of each wheel track.
//
// Coherent tracks (RoadTracks::kCoherent): the right track's term i has the left's amplitude and
// the phase theta_R,i = theta_L,i + delta_i, delta_i uniform on [-w_i, w_i]. Then every track
// keeps eq. 5's amplitudes exactly (its PSD is the model's in every sample), and the cross
// spectrum is a_i^2 E[exp(-i delta_i)] = a_i^2 sin(w_i) / w_i, so the magnitude-squared
// coherence is (sin w_i / w_i)^2: w_i solves sin(w) / w = sqrt(gamma^2(n_i)). gamma^2 = 1 gives
// w = 0, the right track equal to the left (a shared road); gamma^2 = 0 gives w = pi, a phase
// uniform on the circle and independent of the left (independent tracks).
#pragma once

#include <vector>

#include "bridgemc/road_config.hpp"
#include "bridgemc/road_phases.hpp"

namespace bridgemc {

struct RoadSample {
  double A_r = 0.0;
  std::vector<double> left;   // phases of the left track (or of the shared profile)
  std::vector<double> right;  // phases of the right track; empty when the tracks share one
  // Traffic in several lanes: lane 1, 2, ...'s tracks (the first lane is left and right above).
  std::vector<std::vector<double>> lanes_left, lanes_right;
};

// The half-widths w_i of the phase differences of coherent tracks, term by term (n_i = i / L_c).
struct TrackCoherence {
  std::vector<double> half_width;
  // For `terms` terms of period `period` (m); empty unless the road's tracks are coherent.
  static TrackCoherence For(const RoadConfig& road, int terms, double period);
};
// w in [0, pi] with sin(w) / w = gamma (0 <= gamma <= 1), by bisection to the last bit.
double PhaseHalfWidth(double gamma);

// Phases of `terms` terms: the configuration's explicit list when it has one, else drawn from
// `random` (left and right streams for two tracks), for `lanes` traffic lanes (lane k's
// streams are SampleRandom::LaneTrack(k, side); the first lane's are those of a one-lane road,
// so a one-vehicle case keeps its roads). Explicit phases give one lane only. Coherent tracks
// need `coherence` (TrackCoherence::For the same road, terms and period).
RoadSample DrawRoadSample(const RoadConfig& road, int terms, double A_r, const SampleRandom& random,
                          int lanes = 1, const TrackCoherence* coherence = nullptr);

}  // namespace bridgemc

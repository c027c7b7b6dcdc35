// Counter-based random numbers for road samples (Random123's Philox4x32-10).
//
// A sample's numbers depend on (seed, cell, sample) and on what they are for, never on the
// thread, the order of samples or how often a study was resumed: each number is a pure function
// of its counter, so no generator state travels between samples.
#pragma once

#include <cstdint>
#include <vector>

namespace bridgemc {

class SampleRandom {
 public:
  // What a number is drawn for; part of the counter, so streams never overlap.
  enum Purpose : std::uint32_t { kPhaseLeft = 1, kPhaseRight = 2, kRoughness = 3, kSpeed = 4 };
  // Traffic lane k's track (lane 0: kPhaseLeft, kPhaseRight; lane k >= 1: 16 + 2k (+ 1 right),
  // clear of the purposes above).
  static Purpose LaneTrack(int lane, bool right) {
    if (lane == 0) return right ? kPhaseRight : kPhaseLeft;
    return static_cast<Purpose>(16 + 2 * lane + (right ? 1 : 0));
  }

  // The drawn parameters of traffic vehicle v (0-based): 64 + v, clear of the lanes' tracks
  // (limits::kMaxTrafficVehicles lanes at most).
  static Purpose VehicleParameters(int vehicle) { return static_cast<Purpose>(64 + vehicle); }

  SampleRandom(std::uint64_t seed, std::uint32_t cell, std::uint32_t sample)
      : seed_(seed), cell_(cell), sample_(sample) {}

  // A uniform double in [0, 1) with 53 random bits: number `index` of stream `purpose`.
  double Uniform(Purpose purpose, std::uint32_t index) const;
  // N phases uniform on [0, 2 pi) for one wheel track.
  void Phases(Purpose track, int count, double* out) const;
  std::vector<double> Phases(Purpose track, int count) const;

 private:
  std::uint64_t seed_;
  std::uint32_t cell_;
  std::uint32_t sample_;
};

}  // namespace bridgemc

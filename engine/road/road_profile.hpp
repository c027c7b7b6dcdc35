// One sampled road profile: a RoadBatch of one lane (road_batch.hpp has the method and its
// invariants), with the amplitudes and the variance of the last Build, and the series summed term
// by term, the reference that tests hold the grid to.
#pragma once

#include <vector>

#include "road/road_batch.hpp"

namespace bridgemc::internal {

class RoadProfile {
 public:
  RoadProfile() = default;
  // terms N, period L_c (m), tyre patch length (m, 0 for a point contact).
  RoadProfile(int terms, double period, double patch_length)
      : batch_(terms, period, patch_length, 1) {}

  // Samples the series for A_r (m^3/cycle) and N phases (rad). A_r = 0 gives a flat road.
  void Build(double A_r, const double* phases) {
    A_r_ = A_r;
    batch_.Build(0, A_r, phases);
  }
  // r (m) and dr/dx at any x (periodic).
  void Evaluate(double x, double* r, double* drdx) const { batch_.EvaluateLane(x, 0, r, drdx); }

  int terms() const { return batch_.terms(); }
  int grid_points() const { return batch_.grid_points(); }
  double period() const { return batch_.period(); }
  // a_i of term i = 1..N for the last Build (with the patch factor).
  double Amplitude(int i) const;
  // Variance of r over one period: sum of a_i^2 / 2.
  double Variance() const;
  const RoadBatch& batch() const { return batch_; }

  // The series summed term by term: the reference that tests hold the grid to.
  static void DirectSum(double A_r, double period, double patch_length, const double* phases,
                        int terms, double x, double* r, double* drdx);

 private:
  RoadBatch batch_;
  double A_r_ = 0;
};

}  // namespace bridgemc::internal

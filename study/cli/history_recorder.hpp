// Keeps a run's time history in memory (reserved before the time loop) and writes it as CSV:
// time, foremost contact position, deflection at every point, every contact force.
#pragma once

#include <string>
#include <vector>

#include "crossing.hpp"

namespace bridgemc::cli {

class HistoryRecorder : public StepObserver {
 public:
  HistoryRecorder(const std::vector<EvalPoint>& points, const VehicleModel& vehicle);
  void Begin(long steps, int points, int contacts) override;
  void Step(double t, double front_x, const double* w_points, const double* forces) override;
  // Throws std::runtime_error naming the file if it cannot be written.
  void WriteCsv(const std::string& filename) const;

 private:
  std::vector<std::string> header_;
  std::vector<double> rows_;
  int points_ = 0, contacts_ = 0;
};

}  // namespace bridgemc::cli

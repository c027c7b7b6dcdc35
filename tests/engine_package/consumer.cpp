// Runs the case in argv[1] at 1 km/h on a smooth road through the engine's public face, and
// checks what such a crossing must give: quasi-static, so every effect's DAF is 1 within 1 %
// (at 1 km/h the paper's truck takes 45 s over a deck whose first mode is 3 Hz: its dynamic
// part is far below that; measured: the 58 default effects within 0.13 %, the worst R:P4).
// Prints each effect and its DAF; exit 1 if one is off or the run failed.
#include <cmath>
#include <cstdio>

#include "bridgemc/case_config.hpp"
#include "bridgemc/case_runner.hpp"
#include "bridgemc/config_error.hpp"
#include "bridgemc/road_sample.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: consumer case.json\n");
    return 2;
  }
  try {
    const bridgemc::CaseConfig config = bridgemc::LoadCaseConfig(argv[1]);
    const bridgemc::CaseRunner runner(config);
    const double speed_kmh = 1.0;
    const auto crossing =
        runner.MakeCrossingFor(0, config.load_paths[config.run.load_case - 1].y, speed_kmh);
    bridgemc::RunWorkspace ws;
    const bridgemc::RoadSample road =
        runner.DrawRoad(0.0, bridgemc::SampleRandom(1, 0, 0), crossing->road_tracks() / 2);
    const bridgemc::RunSummary s = runner.Run(*crossing, speed_kmh, road, &ws);
    if (!s.ok) {
      std::fprintf(stderr, "the run failed: %s\n", s.error.c_str());
      return 1;
    }
    int off = 0;
    for (const bridgemc::EffectResult& e : s.effects) {
      std::printf("%s %.6f\n", e.label.c_str(), e.daf);
      if (!(std::abs(e.daf - 1) <= 0.01)) ++off;
    }
    std::printf("modes %d, first frequency %.4f Hz\n", runner.modes()->count(),
                runner.modes()->frequencies_hz()(0));
    return off == 0 && !s.effects.empty() ? 0 : 1;
  } catch (const bridgemc::ConfigError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
}

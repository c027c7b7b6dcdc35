#include "case_runner.hpp"

namespace bridgemc {

CaseRunner::CaseRunner(const CaseConfig& config)
    : CaseRunner(config, std::make_shared<const DeckModes>(config.deck)) {}

CaseRunner::CaseRunner(const CaseConfig& config, std::shared_ptr<const DeckModes> modes)
    : config_(config), modes_(std::move(modes)) {
  RequireValid(config_);
  terms_ = config_.road.EffectiveTerms(config_.deck.length());
  period_ = config_.road.EffectivePeriod(config_.deck.length());
}

std::shared_ptr<Crossing> CaseRunner::MakeCrossingFor(double mass, double path_y) const {
  const VehicleConfig vehicle = mass > 0 ? config_.vehicle.WithMass(mass) : config_.vehicle;
  return MakeCrossing(config_, modes_, vehicle, path_y);
}

RunSummary CaseRunner::Run(const Crossing& crossing, double speed_kmh, const RoadSample& road,
                           RunWorkspace* ws, StepObserver* observer) const {
  const double patch = config_.contact.patch_length;
  if (ws->terms != terms_ || ws->period != period_ || ws->patch != patch) {
    ws->left = RoadProfile(terms_, period_, patch);
    ws->right = RoadProfile(terms_, period_, patch);
    ws->terms = terms_, ws->period = period_, ws->patch = patch;
  }
  ws->left.Build(road.A_r, road.left.data());
  const bool independent = !road.right.empty();
  if (independent) ws->right.Build(road.A_r, road.right.data());
  RunSummary s = crossing.Run(speed_kmh / 3.6, ws->left, independent ? ws->right : ws->left,
                              &ws->crossing, observer);
  s.A_r = road.A_r;
  return s;
}

}  // namespace bridgemc

#include "residual_coupling.hpp"

namespace bridgemc {

ResidualCoupling::ResidualCoupling(const DeckModes& deck, const std::vector<double>& track_y)
    : tracks_(static_cast<int>(track_y.size())) {
  for (int a = 0; a < tracks_; ++a) {
    for (int b = a; b < tracks_; ++b) pairs_.push_back(deck.ResidualPair(track_y[a], track_y[b]));
  }
}

}  // namespace bridgemc

#include "deck/residual_coupling.hpp"

namespace bridgemc::internal {

ResidualCoupling::ResidualCoupling(const Deck& deck, const std::vector<double>& track_y, bool on)
    : tracks_(static_cast<int>(track_y.size())) {
  if (on) {
    pairs_ = deck.ResidualPairs(track_y);
    return;
  }
  const int ndof = 2 * deck.line_mesh().node_count();
  pairs_.assign(static_cast<std::size_t>(tracks_) * (tracks_ + 1) / 2,
                Eigen::MatrixXd::Zero(ndof, ndof));
}

}  // namespace bridgemc::internal

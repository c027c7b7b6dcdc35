// What every deck model shares: the frequencies in Hz, a mode's description from its values,
// and the factories (deck.hpp).
#include <cmath>
#include <numbers>

#include "bridgemc/config_error.hpp"
#include "bridgemc/deck.hpp"
#include "deck/fe/fe_deck.hpp"
#include "deck/ritz_plate.hpp"

namespace bridgemc {

Eigen::VectorXd DeckModes::frequencies_hz() const { return omega() / (2 * std::numbers::pi); }

ModeShapeInfo DeckModes::Describe(int mode) const {
  // Sample the shape on lines along the deck (each from where it enters the deck), find its
  // largest deflection, and count sign changes through it.
  const int nxs = 400, nys = 60;
  double best = -1, bu = 0, by = 0;
  auto w = [&](double u, double y) { return Value(mode, LineStart(y) + u, y); };
  for (int i = 0; i <= nxs; ++i) {
    for (int j = 0; j <= 12; ++j) {
      const double u = length() * i / nxs, y = width() * j / 12;
      const double v = std::abs(w(u, y));
      if (v > best) best = v, bu = u, by = y;
    }
  }
  auto count_changes = [&](auto&& f, int samples) {
    int changes = 0;
    double prev = 0;
    for (int i = 0; i <= samples; ++i) {
      const double v = f(i);
      if (std::abs(v) < 1e-6 * best) continue;  // on a node line or a support
      if (prev != 0 && (v > 0) != (prev > 0)) ++changes;
      prev = v;
    }
    return changes;
  };
  ModeShapeInfo info;
  info.longitudinal_half_waves =
      1 + count_changes([&](int i) { return w(length() * i / nxs, by); }, nxs);
  // Across at the same distance from the support line as the largest deflection.
  info.transverse_nodal_lines = count_changes([&](int j) { return w(bu, width() * j / nys); }, nys);
  info.kind = info.transverse_nodal_lines == 0   ? "bending"
              : info.transverse_nodal_lines == 1 ? "torsion"
                                                 : "transverse bending";
  return info;
}

std::shared_ptr<const Deck> MakeDeck(const DeckConfig& config) {
  if (config.model == DeckModel::kFiniteElement)
    return std::make_shared<const internal::FeDeck>(config);
  return std::make_shared<const internal::RitzPlate>(config);
}

std::shared_ptr<const DeckModes> MakeDeckModes(const DeckConfig& config) {
  if (config.model == DeckModel::kFiniteElement)
    return std::make_shared<const internal::FeDeck>(config);
  return std::make_shared<const internal::RitzPlate>(config);
}

}  // namespace bridgemc

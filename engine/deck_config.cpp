#include "deck_config.hpp"

#include <cmath>
#include <numeric>
#include "validation.hpp"

namespace bridgemc {

bool ModeSelection::IsValid(std::string* error) const {
  if (!(fmax_hz >= 0) || !std::isfinite(fmax_hz)) return Fail(error, "modes.fmax_hz: must be >= 0");
  if (fmax_hz == 0 && count < 1) return Fail(error, "modes.count: must be >= 1");
  return true;
}

bool RitzBasis::IsValid(std::string* error) const {
  if (beam_modes < 1) return Fail(error, "basis.beam_modes: must be >= 1");
  if (transverse_terms < 1) return Fail(error, "basis.transverse_terms: must be >= 1");
  if (elements_per_span < 2) return Fail(error, "basis.elements_per_span: must be >= 2");
  return true;
}

double DeckConfig::length() const { return std::accumulate(spans.begin(), spans.end(), 0.0); }

bool DeckConfig::IsValid(std::string* error) const {
  if (spans.empty()) return Fail(error, "deck.spans: must hold at least one span");
  for (std::size_t i = 0; i < spans.size(); ++i) {
    if (!Positive(spans[i]))
      return Fail(error, "deck.spans[" + std::to_string(i) + "]: must be > 0");
  }
  if (!Positive(width)) return Fail(error, "deck.width: must be > 0");
  if (!Positive(thickness)) return Fail(error, "deck.thickness: must be > 0");
  if (!Positive(density)) return Fail(error, "deck.density: must be > 0");
  if (!Positive(D_x)) return Fail(error, "deck.D_x: must be > 0");
  if (!Positive(D_y)) return Fail(error, "deck.D_y: must be > 0");
  if (!Positive(D_xy)) return Fail(error, "deck.D_xy: must be > 0");
  if (!std::isfinite(nu_xy) || nu_xy < 0 || nu_xy >= 0.5)
    return Fail(error, "deck.nu_xy: must be in [0, 0.5)");
  // Positive definiteness of the strain energy needs nu_xy^2 D_y < D_x.
  if (nu_xy * nu_xy * D_y >= D_x) return Fail(error, "deck.nu_xy: nu_xy^2 D_y must be < D_x");
  if (!std::isfinite(damping_ratio) || damping_ratio < 0 || damping_ratio >= 1)
    return Fail(error, "deck.damping_ratio: must be in [0, 1)");
  std::string sub;
  if (!modes.IsValid(&sub)) return Fail(error, "deck." + sub);
  if (!basis.IsValid(&sub)) return Fail(error, "deck." + sub);
  return true;
}

}  // namespace bridgemc

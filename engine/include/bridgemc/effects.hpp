// Load effects: what a crossing computes at every step besides the contact forces, each with its
// quasi-static reference and its DAF. One table of kinds (name, unit, what it is) serves JSON,
// the command line, printing and the study file.
//
// Signs: w upward positive; moments sagging-positive (with w upward, M_x = D_x w_xx + nu_xy D_y
// w_yy and M_y = D_y w_yy + nu_xy D_y w_xx; plate texts write the same with a minus sign because
// they take w positive downward); reactions upward positive; shear V = dM/dx (positive on the
// span side right of a support whose reaction lifts it).
//
// Every effect is linear in the deck's state and the contact forces:
//   E(t) = sum_n c_n q_n + sum_k (lambda(x_k, y_k) - r(x_k)) P_k + sum_n mu_n (q''_n + 2 xi w_n
//   q'_n)
// with c the effect of each kept mode in the consistent form omega_n^2 g^T K^-1 M phi_n
// (Deck::ModalCoefficients: it makes the reactions balance loads and inertia exactly), r its
// residual static flexibility along the wheel's line
// (the static correction), and, for the effects taken as the end forces of the elements next to
// a node (reactions, shears, section and strip moments at a node), the loads on those elements
// (lambda) and their inertia and modal damping forces (mu). Those end forces are the virtual work
// of the element stiffness, exact for a beam whatever the load inside the element (the Hermite
// element is nodally exact), and they make the reactions of a static position sum to the load.
#pragma once

#include <Eigen/Dense>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "bridgemc/deck_config.hpp"
#include "bridgemc/effect_kind.hpp"
#include "bridgemc/json_reader.hpp"

namespace bridgemc {

struct EffectConfig {
  EffectKind kind = EffectKind::kDeflection;
  std::string label;
  double x = 0, y = 0;    // deflection, moments: the point; strips and sections: x
  double y0 = 0, y1 = 0;  // strips: [y0, y1]
  int support = 0;        // reactions, shears: the support line, 1..spans + 1 from x = 0
  // Section shear: just left or right of the support; auto (the default) takes the span side
  // with the larger static value under the case's own vehicle and load path.
  ShearSide side = ShearSide::kAuto;

  // `field` names it in messages ("effects[3]").
  bool IsValid(const DeckConfig& deck, const std::string& field, std::string* error) const;
};

// The x of support line `support` (1-based).
double SupportX(const DeckConfig& deck, int support);

// The default set: deflection and moment_x at every point (labels "S1G1" and "Mx:S1G1"), the
// strip moments of `girders` strips at every midspan ("M:S1G1"; on a deck with girders each
// girder's moment there and over every inner support, "M:S1G1", "M:P2G1"), the section moment
// at every midspan ("M:S1") and over every inner support ("M:P2"), the reaction of every support
// line ("R:P1", and of each of its bearings, "R:P1B1"), the section shear beside every support
// ("V:P1", side auto).
std::vector<EffectConfig> DefaultEffects(const DeckConfig& deck, const std::vector<double>& point_x,
                                         const std::vector<double>& point_y,
                                         const std::vector<std::string>& point_labels, int girders);

std::vector<EffectConfig> ReadEffects(const Json& j, const std::string& path);

}  // namespace bridgemc

// The effects as the engine computes them over the Ritz plate's static basis: each effect a
// linear functional of the static basis's coefficients (its deflection, moment, strip or section
// integral), its inertia functional for the effects taken as end forces, and the load terms of
// the wheels standing on those elements (effects.hpp gives the formula every effect follows).
//
// Internal: the Ritz plate (deck/ritz_plate.cpp) compiles the effects it is asked for; the
// crossing sees them through the Deck interface only.
#pragma once

#include <Eigen/Dense>
#include <vector>

#include "bridgemc/deck_config.hpp"
#include "bridgemc/effects.hpp"
#include "deck/static_basis.hpp"

namespace bridgemc::internal {

struct EffectFunctionals {
  Eigen::MatrixXd G;     // size x ne: the functional of each effect
  Eigen::MatrixXd Mass;  // size x ne: its inertia functional (zero for most kinds)
  // A load term: a wheel on `element` adds sign x N_local(x) x psi(y) to the effect per unit
  // (downward) force.
  struct LoadTerm {
    int effect, element, local;
    double sign;
    Eigen::VectorXd psi;
  };
  std::vector<LoadTerm> loads;
};
// A section shear's side must be resolved (left or right) before its functional is compiled;
// throws ConfigError for one still "auto" (CaseRunner resolves them).
void RequireResolvedSide(const EffectConfig& effect);

EffectFunctionals CompileEffects(const StaticBasis& statics, const DeckConfig& deck,
                                 const std::vector<EffectConfig>& effects);

}  // namespace bridgemc::internal

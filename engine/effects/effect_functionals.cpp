#include "effects/effect_functionals.hpp"

#include <cmath>

#include "bridgemc/config_error.hpp"

namespace bridgemc::internal {

void RequireResolvedSide(const EffectConfig& c) {
  if (c.side == ShearSide::kAuto)
    throw ConfigError("effects", "the side of section shear " + c.label +
                                     " is still \"auto\": the case runner resolves it");
}

EffectFunctionals CompileEffects(const StaticBasis& st, const DeckConfig& deck,
                                 const std::vector<EffectConfig>& effects) {
  const int ne = static_cast<int>(effects.size());
  const int elements = st.mesh().element_count();
  EffectFunctionals f;
  f.G = Eigen::MatrixXd::Zero(st.size(), ne);
  f.Mass = Eigen::MatrixXd::Zero(st.size(), ne);
  const Eigen::VectorXd full = st.StripWeights(0, deck.width);
  // An end-force term: element e's virtual work with its local shape `local` and weight psi,
  // times sign, in the functional, the loads and the inertia alike.
  auto end = [&](int i, int e, int local, double sign, const Eigen::VectorXd& psi) {
    if (e < 0 || e >= elements) return;
    f.G.col(i) += sign * st.EndForce(e, local, psi);
    f.Mass.col(i) += sign * st.EndMass(e, local, psi);
    f.loads.push_back({i, e, local, sign, psi});
  };
  for (int i = 0; i < ne; ++i) {
    const EffectConfig& c = effects[i];
    switch (c.kind) {
      case EffectKind::kDeflection:
        f.G.col(i) = st.Value(c.x, c.y);
        break;
      case EffectKind::kMomentX:
      case EffectKind::kMomentY:
        f.G.col(i) = st.Moment(c.x, c.y, c.kind == EffectKind::kMomentX);
        break;
      case EffectKind::kStripMoment:
      case EffectKind::kSectionMoment: {
        const double y0 = c.kind == EffectKind::kSectionMoment ? 0 : c.y0;
        const double y1 = c.kind == EffectKind::kSectionMoment ? deck.width : c.y1;
        const int node = st.mesh().NodeAt(c.x);
        if (node < 0) {
          f.G.col(i) = st.StripMomentDirect(c.x, y0, y1);
          break;
        }
        // At a node: M(x_j) = +G_left(N'_j) from the element ending there and -G_right(N'_j)
        // from the one starting there (virtual work with the slope's shape); their mean.
        const Eigen::VectorXd psi = st.StripWeights(y0, y1);
        const bool both = node > 0 && node < elements;
        end(i, node - 1, 3, both ? 0.5 : 1.0, psi);
        end(i, node, 1, both ? -0.5 : -1.0, psi);
        break;
      }
      case EffectKind::kReaction:
      case EffectKind::kStripReaction: {
        const int node = st.mesh().support_nodes()[c.support - 1];
        const Eigen::VectorXd psi =
            c.kind == EffectKind::kReaction ? full : st.StripWeights(c.y0, c.y1);
        end(i, node - 1, 2, 1.0, psi);  // R_j = G_left(N_j) + G_right(N_j)
        end(i, node, 0, 1.0, psi);
        break;
      }
      case EffectKind::kSectionShear: {
        const int node = st.mesh().support_nodes()[c.support - 1];
        RequireResolvedSide(c);
        if (c.side == ShearSide::kRight) {
          end(i, node, 0, 1.0, full);  // V(x_j+) = G_right(N_j)
        } else {
          end(i, node - 1, 2, -1.0, full);  // V(x_j-) = -G_left(N_j)
        }
        break;
      }
      case EffectKind::kGirderMoment:
      case EffectKind::kBearingReaction:
        // EffectConfig::IsValid refuses them on the plate; a caller that skipped it is told.
        throw ConfigError("effects", c.label + ": a " + Info(c.kind).name +
                                         " needs a finite-element deck with girders or bearings");
    }
  }
  return f;
}

}  // namespace bridgemc::internal

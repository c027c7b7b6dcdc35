// The effects on the finite-element deck as functionals of its DOFs (fe_deck.hpp, invariant 7;
// effects.hpp gives the formula every effect follows):
//  - a deflection: the element's bilinear weights at the point;
//  - moments per width: Db times the curvatures of the element's rotations at the point (on an
//    element boundary the mean of the elements meeting there: at a node column the central
//    difference of the rotations, second-order accurate);
//  - reactions, strip reactions and section shears: the forces of the elements beside the node
//    column (both sides for a reaction, one for a shear) on its w DOFs, with their inertia, and
//    the share of a wheel's load on those elements that goes to the column's nodes (the load
//    terms): the element's virtual work, so that the reactions of a static position sum to the
//    load exactly;
//  - section and strip moments at a node column: the mean of the moment the elements on either
//    side put on the column's rotations about the section's own line (along the supports on a
//    skewed deck), with their rotary inertia; between node columns, the moment per width normal
//    to the section integrated along it (two Gauss points per element row: exact for the
//    elements' linear moments along the line).
#include <algorithm>
#include <cmath>

#include "bridgemc/config_error.hpp"
#include "deck/fe/fe_deck.hpp"

namespace bridgemc::internal {

std::vector<double> FeDeck::StripRowWeights(double y0, double y1) const {
  const std::vector<double>& ry = mesh_.y;
  const int rows = mesh_.rows();
  std::vector<double> w(static_cast<std::size_t>(rows), 0.0);
  // The integral over [y0, y1] of the hat rising from a to b (or falling), over its own integral.
  auto part = [&](double a, double b, bool rising) {
    const double lo = std::clamp(y0, a, b), hi = std::clamp(y1, a, b), h = b - a;
    const auto F = [&](double t) {
      const double s = (t - a) / h;
      return rising ? s * s / 2 : s - s * s / 2;
    };
    return h * (F(hi) - F(lo));
  };
  for (int j = 0; j < rows; ++j) {
    double in = 0, total = 0;
    if (j > 0) in += part(ry[j - 1], ry[j], true), total += (ry[j] - ry[j - 1]) / 2;
    if (j + 1 < rows) in += part(ry[j], ry[j + 1], false), total += (ry[j + 1] - ry[j]) / 2;
    w[static_cast<std::size_t>(j)] = in / total;
  }
  return w;
}

void FeDeck::ColumnForces(int c, bool left, const std::vector<double>& weights,
                          const double comp[3], double sign, Eigen::Ref<Eigen::VectorXd> G,
                          Eigen::Ref<Eigen::VectorXd> mass) const {
  const int ic = left ? c - 1 : c, per_row = mesh_.columns() - 1;
  if (ic < 0 || ic >= per_row) return;
  const std::size_t k = static_cast<std::size_t>(span_of_column_[static_cast<std::size_t>(ic)]);
  const Eigen::Matrix<double, 12, 12>& Ke = span_K_[k];
  const Eigen::Matrix<double, 12, 12>& Me = span_M_[k];
  // The element's corners on the column (plate_mesh.hpp, invariant 3) and their node rows.
  const int on[2] = {left ? 1 : 0, left ? 2 : 3};
  for (int j = 0; j + 1 < mesh_.rows(); ++j) {
    int nodes[4];
    mesh_.ElementNodes(j * per_row + ic, nodes);
    for (int side = 0; side < 2; ++side) {
      const int a = on[side];
      const double wr = weights[static_cast<std::size_t>(j + side)];
      for (int d = 0; d < kPerNode; ++d) {
        const double coef = sign * wr * comp[d];
        if (coef == 0) continue;
        for (int b = 0; b < 12; ++b) {
          const int dof = kPerNode * nodes[b / 3] + b % 3;
          G(dof) += coef * Ke(3 * a + d, b);
          mass(dof) += coef * Me(3 * a + d, b);
        }
      }
    }
  }
}

void FeDeck::MomentFunctionals(double x, double y, Eigen::Ref<Eigen::MatrixXd> m) const {
  m.setZero();
  const double d = 1e-9 * std::max(config_.length(), config_.width);
  std::vector<int> seen;
  for (double dx : {-d, d})
    for (double dy : {-d, d}) {
      int e = 0;
      double r = 0, s = 0;
      if (mesh_.Locate(x + dx, y + dy, &e, &r, &s) &&
          std::find(seen.begin(), seen.end(), e) == seen.end())
        seen.push_back(e);
    }
  if (seen.empty()) throw ConfigError("effects", "a moment's point is off the deck");
  const int per_row = mesh_.columns() - 1;
  const double share = 1.0 / static_cast<double>(seen.size());
  for (int e : seen) {
    // The point's own local coordinates in this element (on its boundary for all but one).
    double r = 0, s = 0;
    mesh_.Local(e, x, y, &r, &s);
    r = std::clamp(r, -1.0, 1.0), s = std::clamp(s, -1.0, 1.0);
    double N[4], dNr[4], dNs[4], xe[4], ye[4];
    Mitc4Shape(r, s, N, dNr, dNs);
    int nodes[4];
    mesh_.ElementNodes(e, nodes);
    mesh_.Corners(e, xe, ye);
    const Eigen::Matrix2d Ji = Mitc4Jacobian(xe, ye, dNr, dNs).inverse();
    const Eigen::Matrix3d& Db =
        sections_[static_cast<std::size_t>(span_of_column_[e % per_row])].Db;
    for (int a = 0; a < 4; ++a) {
      const double nx = Ji(0, 0) * dNr[a] + Ji(0, 1) * dNs[a];
      const double ny = Ji(1, 0) * dNr[a] + Ji(1, 1) * dNs[a];
      // Curvatures k = (bx,x, by,y, bx,y + by,x) (mitc4.hpp) per unit bx (nx, 0, ny) and by
      // (0, ny, nx) of node a, times Db.
      for (int row = 0; row < 3; ++row) {
        m(row, kPerNode * nodes[a] + 1) += share * (Db(row, 0) * nx + Db(row, 2) * ny);
        m(row, kPerNode * nodes[a] + 2) += share * (Db(row, 1) * ny + Db(row, 2) * nx);
      }
    }
  }
}

EffectFunctionals FeDeck::CompileEffects(const std::vector<EffectConfig>& effects) const {
  const int ne = static_cast<int>(effects.size());
  EffectFunctionals f;
  f.G = Eigen::MatrixXd::Zero(dofs(), ne);
  f.Mass = Eigen::MatrixXd::Zero(dofs(), ne);
  const double b = config_.width;
  const double cs = 1 / std::sqrt(1 + mesh_.tan_skew * mesh_.tan_skew), sn = mesh_.tan_skew * cs;
  const double w_dof[3] = {1, 0, 0};
  const double normal[3] = {0, cs, -sn};  // the unit slope normal to a (skewed) section
  const std::vector<double> whole(static_cast<std::size_t>(mesh_.rows()), 1.0);
  auto weights_of = [&](double y0, double y1) {
    return y0 <= 0 && y1 >= b ? whole : StripRowWeights(y0, y1);
  };
  auto psi_of = [](const std::vector<double>& w) {
    return Eigen::Map<const Eigen::VectorXd>(w.data(), static_cast<Eigen::Index>(w.size()));
  };
  Eigen::MatrixXd m(3, dofs());
  for (int i = 0; i < ne; ++i) {
    const EffectConfig& c = effects[static_cast<std::size_t>(i)];
    switch (c.kind) {
      case EffectKind::kDeflection: {
        PointWeights p;
        if (!WeightsAt(c.x, c.y, &p))
          throw ConfigError("effects", "deflection " + c.label + " is off the deck");
        for (int a = 0; a < 4; ++a) f.G(WDof(p.nodes[a]), i) += p.N[a];
        break;
      }
      case EffectKind::kMomentX:
      case EffectKind::kMomentY:
        MomentFunctionals(c.x, c.y, m);
        f.G.col(i) = m.row(c.kind == EffectKind::kMomentX ? 0 : 1).transpose();
        break;
      case EffectKind::kStripMoment:
      case EffectKind::kSectionMoment: {
        const double y0 = c.kind == EffectKind::kSectionMoment ? 0 : c.y0;
        const double y1 = c.kind == EffectKind::kSectionMoment ? b : c.y1;
        const double u = c.x - LineStart(b / 2);  // the section's node column coordinate
        const int column = line_.NodeAt(u);
        if (column >= 0) {
          const std::vector<double> w = weights_of(y0, y1);
          const bool both = column > 0 && column + 1 < mesh_.columns();
          ColumnForces(column, true, w, normal, both ? 0.5 : 1.0, f.G.col(i), f.Mass.col(i));
          ColumnForces(column, false, w, normal, both ? -0.5 : -1.0, f.G.col(i), f.Mass.col(i));
          break;
        }
        // Between columns: M_nn = n^T M n integrated along the section, ds = dy / cos(skew).
        const double g[2] = {-1 / std::sqrt(3.0), 1 / std::sqrt(3.0)};
        for (int j = 0; j + 1 < mesh_.rows(); ++j) {
          const double lo = std::max(y0, mesh_.y[j]), hi = std::min(y1, mesh_.y[j + 1]);
          if (!(hi > lo)) continue;
          for (double t : g) {
            const double y = 0.5 * (lo + hi) + 0.5 * (hi - lo) * t;
            MomentFunctionals(u + LineStart(y), y, m);
            const double weight = 0.5 * (hi - lo) / cs;
            f.G.col(i) +=
                weight *
                (cs * cs * m.row(0) + sn * sn * m.row(1) - 2 * sn * cs * m.row(2)).transpose();
          }
        }
        break;
      }
      case EffectKind::kReaction:
      case EffectKind::kStripReaction: {
        const int column = mesh_.support_column[static_cast<std::size_t>(c.support - 1)];
        const std::vector<double> w =
            c.kind == EffectKind::kReaction ? whole : weights_of(c.y0, c.y1);
        // R = the elements' forces on the column's w DOFs on both sides, plus the wheel's load
        // on those elements' column nodes (effects.hpp).
        ColumnForces(column, true, w, w_dof, 1.0, f.G.col(i), f.Mass.col(i));
        ColumnForces(column, false, w, w_dof, 1.0, f.G.col(i), f.Mass.col(i));
        if (column > 0) f.loads.push_back({i, column - 1, 2, 1.0, psi_of(w)});
        if (column + 1 < mesh_.columns()) f.loads.push_back({i, column, 0, 1.0, psi_of(w)});
        break;
      }
      case EffectKind::kSectionShear: {
        const int column = mesh_.support_column[static_cast<std::size_t>(c.support - 1)];
        RequireResolvedSide(c);
        if (c.side == ShearSide::kRight) {
          ColumnForces(column, false, whole, w_dof, 1.0, f.G.col(i), f.Mass.col(i));
          if (column + 1 < mesh_.columns()) f.loads.push_back({i, column, 0, 1.0, psi_of(whole)});
        } else {
          ColumnForces(column, true, whole, w_dof, -1.0, f.G.col(i), f.Mass.col(i));
          if (column > 0) f.loads.push_back({i, column - 1, 2, -1.0, psi_of(whole)});
        }
        break;
      }
    }
  }
  return f;
}

}  // namespace bridgemc::internal

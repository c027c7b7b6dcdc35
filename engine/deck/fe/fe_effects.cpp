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
//  - a girder's moment (GirderMoment, below): the forces on the column's nodes of its share of the
//    width, about its composite centroid;
//  - a bearing's reaction: a rigid bearing's node as a reaction's column (the forces of the
//    elements beside it, plates and girders, and the load terms), an elastic one's -k w;
//  - section and strip moments at a node column: the mean of the moment the elements on either
//    side put on the column's rotations about the section's own line (along the supports on a
//    skewed deck), with their rotary inertia; between node columns, the moment per width normal
//    to the section integrated along it (two Gauss points per element row: exact for the
//    elements' linear moments along the line).
#include <algorithm>
#include <cmath>

#include "bridgemc/config_error.hpp"
#include "bridgemc/validation.hpp"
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

Eigen::MatrixXd FeDeck::Coefficients(const std::vector<double>& weights, const double* comp,
                                     double sign) const {
  Eigen::MatrixXd coef(mesh_.rows(), per_node_);
  for (int j = 0; j < mesh_.rows(); ++j)
    for (int d = 0; d < per_node_; ++d)
      coef(j, d) = sign * weights[static_cast<std::size_t>(j)] * comp[d];
  return coef;
}

void FeDeck::NodeRows(const Eigen::MatrixXd& Ke, const Eigen::MatrixXd& Me, const int* nodes,
                      int count, int local, int row, const Eigen::MatrixXd& coef,
                      Eigen::Ref<Eigen::VectorXd> G, Eigen::Ref<Eigen::VectorXd> mass) const {
  const int pn = per_node_;
  for (int d = 0; d < pn; ++d) {
    const double cf = coef(row, d);
    if (cf == 0) continue;
    for (int b = 0; b < count * pn; ++b) {
      const int dof = pn * nodes[b / pn] + b % pn;
      G(dof) += cf * Ke(pn * local + d, b);
      mass(dof) += cf * Me(pn * local + d, b);
    }
  }
}

void FeDeck::ColumnForces(int c, bool left, const Eigen::MatrixXd& coef,
                          Eigen::Ref<Eigen::VectorXd> G, Eigen::Ref<Eigen::VectorXd> mass) const {
  const int ic = left ? c - 1 : c, per_row = mesh_.columns() - 1;
  if (ic < 0 || ic >= per_row) return;
  // The plates' corners on the column (plate_mesh.hpp, invariant 3) and their node rows.
  const int on[2] = {left ? 1 : 0, left ? 2 : 3};
  for (int j = 0; j + 1 < mesh_.rows(); ++j) {
    const int e = j * per_row + ic;
    int nodes[4];
    mesh_.ElementNodes(e, nodes);
    const std::size_t type = static_cast<std::size_t>(PlateType(e));
    for (int side = 0; side < 2; ++side)
      NodeRows(plate_K_[type], plate_M_[type], nodes, 4, on[side], j + side, coef, G, mass);
  }
  const std::size_t span = static_cast<std::size_t>(span_of_column_[static_cast<std::size_t>(ic)]);
  for (std::size_t g = 0; g < girder_row_.size(); ++g) {
    const int j = girder_row_[g];
    const int nodes[2] = {mesh_.Node(ic, j), mesh_.Node(ic + 1, j)};
    const std::size_t type = g * config_.spans.size() + span;
    NodeRows(beam_K_[type], beam_M_[type], nodes, 2, left ? 1 : 0, j, coef, G, mass);
  }
}

std::pair<double, double> FeDeck::GirderShare(int g) const {
  const std::vector<Girder>& gs = config_.fe.girders;
  const std::size_t k = static_cast<std::size_t>(g);
  const double y0 = k == 0 ? 0.0 : 0.5 * (gs[k - 1].y + gs[k].y);
  const double y1 = k + 1 == gs.size() ? config_.width : 0.5 * (gs[k].y + gs[k + 1].y);
  return {y0, y1};
}

double FeDeck::CompositeCentroid(int g, int span) const {
  const Girder& girder =
      config_.fe.girders[static_cast<std::size_t>(g)].In(static_cast<std::size_t>(span));
  const SlabSection& slab = config_.fe.slabs[static_cast<std::size_t>(span)];
  const GirderSection sec = SectionOf(girder, slab);
  const auto [y0, y1] = GirderShare(g);
  // The axial rigidities' centroid: the slab's share at the mid-plane, the girder at -offset.
  const double girder_ea = sec.E * sec.area, slab_ea = slab.E * slab.thickness * (y1 - y0);
  return sec.offset * girder_ea / (girder_ea + slab_ea);
}

// A girder's moment at node column c: the moment, about the horizontal axis across the deck
// through the composite centroid (CompositeCentroid: z0 below the mid-plane) on the girder's axis
// at the section, of every force the elements left of the column (plates, membranes and
// girders) put on the column's nodes within the girder's share of the width (GirderShare; a
// node row's weight its hat's share in it, StripRowWeights), less the wheels' loads on those
// elements at those nodes (the load terms): by virtual work the generalised force of a rigid
// rotation theta of the cut about that axis, w = theta (x - x_g), bx = theta, u = -z0 theta at
// the mid-plane nodes. Sagging positive. The shares tile the width, so that the girders'
// moments of a deck whose girders share one centroid sum to the section's moment (and on a
// simply supported span, statically, to the beam's moment).
void FeDeck::GirderMoment(int g, int c, double share, int effect, EffectFunctionals* f) const {
  const int j_g = girder_row_[static_cast<std::size_t>(g)];
  const bool left = c > 0;
  const int ic = left ? c - 1 : c;
  const int span = span_of_column_[static_cast<std::size_t>(ic)];
  const double z0 = CompositeCentroid(g, span), xg = mesh_.X(c, j_g);
  const auto [y0, y1] = GirderShare(g);
  const std::vector<double> w = StripRowWeights(y0, y1);
  const double sign = left ? share : -share;
  Eigen::MatrixXd coef = Eigen::MatrixXd::Zero(mesh_.rows(), per_node_);
  Eigen::VectorXd psi = Eigen::VectorXd::Zero(mesh_.rows());
  for (int j = 0; j < mesh_.rows(); ++j) {
    const double wj = w[static_cast<std::size_t>(j)], lever = mesh_.X(c, j) - xg;
    coef(j, kW) = sign * wj * lever;
    coef(j, kBx) = sign * wj;
    coef(j, kU) = -sign * wj * z0;
    psi(j) = wj * lever;
  }
  ColumnForces(c, left, coef, f->G.col(effect), f->Mass.col(effect));
  if (psi.cwiseAbs().maxCoeff() > 0)
    f->loads.push_back({effect, left ? c - 1 : c, left ? 2 : 0, sign, psi});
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
        m(row, per_node_ * nodes[a] + kBx) += share * (Db(row, 0) * nx + Db(row, 2) * ny);
        m(row, per_node_ * nodes[a] + kBy) += share * (Db(row, 1) * ny + Db(row, 2) * nx);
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
  const double cs = mesh_.cos_skew(), sn = mesh_.sin_skew();
  const double w_dof[5] = {1, 0, 0, 0, 0};
  const double normal[5] = {0, cs, -sn, 0, 0};  // the unit slope normal to a (skewed) section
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
          ColumnForces(column, true, Coefficients(w, normal, both ? 0.5 : 1.0), f.G.col(i),
                       f.Mass.col(i));
          ColumnForces(column, false, Coefficients(w, normal, both ? -0.5 : -1.0), f.G.col(i),
                       f.Mass.col(i));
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
      case EffectKind::kGirderMoment: {
        const int g = GirderAt(c.y);
        if (g < 0)
          throw ConfigError("effects", "girder moment " + c.label +
                                           ": no girder at y = " + Num(c.y) + " (deck.girders)");
        // At a node column of the girder's line its moment there; between two, the columns'
        // moments interpolated linearly (the elements' own end forces, which a load between the
        // columns makes piecewise linear).
        const double u = c.x - LineStart(c.y);
        const int column = line_.NodeAt(u);
        if (column >= 0) {
          GirderMoment(g, column, 1.0, i, &f);
          break;
        }
        int left = 0;
        double t = 0;
        line_.Locate(u, &left, &t);  // the element between columns left and left + 1
        GirderMoment(g, left, 1 - t, i, &f);
        GirderMoment(g, left + 1, t, i, &f);
        break;
      }
      case EffectKind::kBearingReaction:
      case EffectKind::kReaction:
      case EffectKind::kStripReaction: {
        const int column = mesh_.support_column[static_cast<std::size_t>(c.support - 1)];
        std::vector<double> w = c.kind == EffectKind::kReaction ? whole : weights_of(c.y0, c.y1);
        const std::vector<Bearing> bearings = config_.fe.BearingsOf(c.support);
        if (!bearings.empty()) {
          // On bearings: the rigid ones' held nodes (the elements' forces and the loads, as a
          // line's), the elastic ones' -k w; one of them, or all (a reaction).
          if (c.kind == EffectKind::kStripReaction)
            throw ConfigError("effects", "strip reaction " + c.label + ": support " +
                                             std::to_string(c.support) +
                                             " rests on bearings: take their bearing_reaction");
          std::fill(w.begin(), w.end(), 0.0);
          bool any = false;
          for (const Bearing& b : bearings) {
            if (c.kind == EffectKind::kBearingReaction &&
                std::abs(b.y - c.y) > 1e-9 * config_.width)
              continue;
            any = true;
            const int row = RowAt(b.y);
            if (b.rigid())
              w[static_cast<std::size_t>(row)] = 1.0;
            else
              f.G(WDof(mesh_.Node(column, row)), i) -= b.stiffness;
          }
          if (!any)
            throw ConfigError("effects", "bearing reaction " + c.label + ": support " +
                                             std::to_string(c.support) +
                                             " has no bearing at y = " + Num(c.y));
          if (std::all_of(w.begin(), w.end(), [](double v) { return v == 0; })) break;
        } else if (c.kind == EffectKind::kBearingReaction) {
          throw ConfigError("effects", "bearing reaction " + c.label + ": support " +
                                           std::to_string(c.support) +
                                           " is a line support (deck.bearings names none on it)");
        }
        // R = the elements' forces on the column's w DOFs on both sides, plus the wheel's load
        // on those elements' column nodes (effects.hpp).
        const Eigen::MatrixXd coef = Coefficients(w, w_dof, 1.0);
        ColumnForces(column, true, coef, f.G.col(i), f.Mass.col(i));
        ColumnForces(column, false, coef, f.G.col(i), f.Mass.col(i));
        // A diaphragm on the support line rests on it too.
        ColumnMembers(column, coef, f.G.col(i), f.Mass.col(i));
        if (column > 0) f.loads.push_back({i, column - 1, 2, 1.0, psi_of(w)});
        if (column + 1 < mesh_.columns()) f.loads.push_back({i, column, 0, 1.0, psi_of(w)});
        break;
      }
      case EffectKind::kSectionShear: {
        const int column = mesh_.support_column[static_cast<std::size_t>(c.support - 1)];
        RequireResolvedSide(c);
        if (c.side == ShearSide::kRight) {
          ColumnForces(column, false, Coefficients(whole, w_dof, 1.0), f.G.col(i), f.Mass.col(i));
          if (column + 1 < mesh_.columns()) f.loads.push_back({i, column, 0, 1.0, psi_of(whole)});
        } else {
          ColumnForces(column, true, Coefficients(whole, w_dof, -1.0), f.G.col(i), f.Mass.col(i));
          if (column > 0) f.loads.push_back({i, column - 1, 2, -1.0, psi_of(whole)});
        }
        break;
      }
    }
  }
  return f;
}

}  // namespace bridgemc::internal

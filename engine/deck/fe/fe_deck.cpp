#include "deck/fe/fe_deck.hpp"

#include "deck/fe/block_solve.hpp"
#include "deck/fe/girder_beam.hpp"
#include "deck/fe/membrane_q4.hpp"

#include <Spectra/MatOp/SparseSymMatProd.h>
#include <Spectra/SymGEigsShiftSolver.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>

#include "bridgemc/config_error.hpp"
#include "bridgemc/limits.hpp"
#include "bridgemc/validation.hpp"
#include "deck/fixed_blocking.hpp"

namespace bridgemc::internal {

namespace {

// Spectra's shift-invert operator y = (K - sigma M)^-1 x over a sparse Cholesky (LDL^T) factor:
// K - sigma M is symmetric positive definite for the sigma < 0 the deck uses (the supports hold
// every rigid motion), so it needs no pivoting LU (Spectra's SymShiftInvert uses Eigen's SparseLU
// for two sparse matrices). Half the factor to store and to traverse at every Lanczos step.
class LdltShiftInvert {
 public:
  using Scalar = double;
  LdltShiftInvert(const Eigen::SparseMatrix<double>& K, const Eigen::SparseMatrix<double>& M)
      : K_(K), M_(M) {}
  Eigen::Index rows() const { return K_.rows(); }
  Eigen::Index cols() const { return K_.cols(); }
  void set_shift(double sigma) {
    const Eigen::SparseMatrix<double> A = K_ - sigma * M_;
    factor_.compute(A);
    if (factor_.info() != Eigen::Success)
      throw ConfigError("deck", "the shifted finite-element stiffness is not positive definite");
  }
  void perform_op(const double* x, double* y) const {
    Eigen::Map<Eigen::VectorXd>(y, rows()) =
        factor_.solve(Eigen::Map<const Eigen::VectorXd>(x, rows()));
  }

 private:
  const Eigen::SparseMatrix<double>& K_;
  const Eigen::SparseMatrix<double>& M_;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> factor_;
};

}  // namespace

}  // namespace bridgemc::internal

namespace bridgemc {

namespace {

double ElementSize(const DeckConfig& config) {
  return config.fe.element_size > 0 ? config.fe.element_size
                                    : internal::StartingElementSize(config);
}

// Elements of at most h over a length: ceil(length / h), held to 1e9 (a hostile size, 1e-300 m,
// must reach the node limit's refusal as a count, not overflow an int into a coarse mesh).
int Elements(double length, double h) {
  return static_cast<int>(std::min(1e9, std::ceil(length / h - 1e-9)));
}

// Per gap between the girder deck's required rows: its elements (the fewest of at most h, then
// one more in the widest until there are kMinFeElementsAcross).
std::vector<int> GapDivisions(const std::vector<double>& required, double h) {
  std::vector<int> n;
  for (std::size_t k = 0; k + 1 < required.size(); ++k)
    n.push_back(std::max(1, Elements(required[k + 1] - required[k], h)));
  auto total = [&] { return std::accumulate(n.begin(), n.end(), 0L); };
  while (total() < limits::kMinFeElementsAcross) {
    std::size_t widest = 0;
    for (std::size_t k = 1; k < n.size(); ++k)
      if ((required[k + 1] - required[k]) / n[k] >
          (required[widest + 1] - required[widest]) / n[widest])
        widest = k;
    ++n[widest];
  }
  return n;
}

}  // namespace

void FeMeshDivisions(const DeckConfig& config, std::vector<int>* per_span, int* across) {
  const double h = ElementSize(config);
  // Even counts: a node column at every mid-span (the default sections' moments are then the
  // elements' end forces there, fe_effects.cpp) and a node row on the centreline.
  const auto even = [](int n) { return n + n % 2; };
  per_span->clear();
  for (double l : config.spans) per_span->push_back(std::max(2, even(Elements(l, h))));
  const std::vector<double> required = config.fe.RequiredRows(config.width);
  if (!required.empty()) {
    const std::vector<int> n = GapDivisions(required, h);
    *across = static_cast<int>(
        std::min(1e9, static_cast<double>(std::accumulate(n.begin(), n.end(), 0L))));
    return;
  }
  *across = std::max(limits::kMinFeElementsAcross, even(Elements(config.width, h)));
}

std::vector<double> FeMeshRows(const DeckConfig& config) {
  const double b = config.width;
  const std::vector<double> required = config.fe.RequiredRows(b);
  std::vector<double> rows;
  if (required.empty()) {
    std::vector<int> per_span;
    int across = 0;
    FeMeshDivisions(config, &per_span, &across);
    for (int j = 0; j <= across; ++j) rows.push_back(j == across ? b : b * j / across);
    return rows;
  }
  const std::vector<int> n = GapDivisions(required, ElementSize(config));
  for (std::size_t k = 0; k + 1 < required.size(); ++k)
    for (int i = 0; i < n[k]; ++i)
      rows.push_back(required[k] + (required[k + 1] - required[k]) * i / n[k]);
  rows.push_back(b);
  return rows;
}

void FeMeshSize(const DeckConfig& config, long* columns, long* rows) {
  std::vector<int> per_span;
  int across = 0;
  FeMeshDivisions(config, &per_span, &across);
  *columns = 1;
  for (int n : per_span) *columns += n;
  *rows = across + 1;
}

}  // namespace bridgemc

namespace bridgemc::internal {

PlateSection Section(const DeckConfig& c, int span, const std::vector<int>& per_span,
                     double row_height) {
  if (c.fe.from_material) {
    const SlabSection& s = c.fe.slabs[static_cast<std::size_t>(span)];
    return IsotropicSlab(s.E, s.nu, s.thickness, s.density, s.shear_factor);
  }
  PlateSection p;
  p.Db << c.D_x, c.nu_xy * c.D_y, 0, c.nu_xy * c.D_y, c.D_y, 0, 0, 0, c.D_xy;
  double shear = c.fe.shear_rigidity;
  if (!(shear > 0)) {
    // Invariant 5: no shear deformation given, a penalty 1e4 times the bending rigidity at the
    // smallest element's scale, so that a mode of wavelength L deforms in shear by about
    // 1e-4 (2 pi h / L)^2 of its bending: nothing measurable, and the MITC4 element does not
    // lock under it.
    double h = row_height;
    for (std::size_t k = 0; k < c.spans.size(); ++k) h = std::min(h, c.spans[k] / per_span[k]);
    shear = 1e4 * std::max(c.D_x, c.D_y) / (h * h);
  }
  p.Ds = shear * Eigen::Matrix2d::Identity();
  p.mass = c.mass_per_area();
  p.rotary = c.mass_per_area() * c.thickness * c.thickness / 12;
  return p;
}

double StartingElementSize(const DeckConfig& c) {
  const double shortest = *std::min_element(c.spans.begin(), c.spans.end());
  return std::min(shortest / 60, c.width / 30);
}

namespace {

long NodesAt(const DeckConfig& c, double h) {
  DeckConfig sized = c;
  sized.fe.element_size = h;
  long columns = 0, rows = 0;
  FeMeshSize(sized, &columns, &rows);
  return columns * rows;
}

}  // namespace

// Invariant 4: a deck that gives no element_size is built at the starting size; that mesh and one
// twice as coarse give every kept mode's error by Richardson's rule (MITC4's frequencies converge
// as h^2: f_h - f = (f_2h - f_h) / 3); if the worst is above kMeshTolerance the deck is built
// again at the size that meets it (h sqrt(tolerance / error), and 10 % more), within kMaxFeNodes.
FeDeck::FeDeck(const DeckConfig& config) : config_(config) {
  // deck.hpp's invariant 4: Spectra's dense steps (its restarts' products) block like every
  // other Eigen product of the engine, whatever the CPU's caches.
  PinEigenBlocking();
  if (config_.fe.element_size > 0) {
    Build();
    return;
  }
  const double h0 = StartingElementSize(config_);
  config_.fe.element_size = h0;
  Build();
  // The coarse mesh solves for as many modes as this one keeps; one too coarse to hold them
  // gives no estimate, and the starting size stands.
  DeckConfig coarse = config_;
  coarse.fe.element_size = 2 * h0;
  coarse.modes.count = count(), coarse.modes.fmax_hz = 0;
  Eigen::VectorXd g;
  try {
    g = FeDeck(coarse).frequencies_hz();
  } catch (const ConfigError&) {
    return;
  }
  const Eigen::VectorXd f = frequencies_hz();
  double error = 0;
  for (int i = 0; i < std::min<int>(static_cast<int>(f.size()), static_cast<int>(g.size())); ++i)
    error = std::max(error, std::abs(g(i) - f(i)) / (3 * f(i)));
  if (error <= kMeshTolerance) return;
  double h = 0.9 * h0 * std::sqrt(kMeshTolerance / error);
  while (NodesAt(config_, h) > limits::kMaxFeNodes) h *= 1.05;
  config_.fe.element_size = std::min(h, h0);
  Build();
}

void FeDeck::Build() {
  std::vector<int>& per_span = per_span_;
  int across = 0;
  FeMeshDivisions(config_, &per_span, &across);
  // The node count first (in doubles: a hostile element size asks for more nodes than an int).
  const double nodes =
      (1.0 + std::accumulate(per_span.begin(), per_span.end(), 0.0)) * (across + 1.0);
  if (nodes > limits::kMaxFeNodes)
    throw ConfigError("deck.mesh.element_size",
                      "the mesh would have " + Num(nodes) + " nodes, must be <= " +
                          std::to_string(limits::kMaxFeNodes) + " (give a larger element_size)");
  mesh_ = MakePlateMesh(config_.spans, config_.width, config_.fe.skew_deg, per_span,
                        FeMeshRows(config_));
  line_ = LineMesh(config_.spans, per_span, LineMesh::Shape::kLinear);
  // Row types (Assemble): one on a slab's uniform rows, one per row on a girder deck's.
  row_types_ = config_.fe.RequiredRows(config_.width).empty() ? 1 : mesh_.rows() - 1;
  // The rows' least height: a slab's uniform rows' width / across (its bits: invariant 8).
  double row_height = config_.width / across;
  if (row_types_ > 1)
    for (int j = 0; j + 1 < mesh_.rows(); ++j)
      row_height = std::min(row_height, mesh_.y[j + 1] - mesh_.y[j]);
  sections_.clear();
  for (std::size_t k = 0; k < config_.spans.size(); ++k)
    sections_.push_back(Section(config_, static_cast<int>(k), per_span, row_height));
  Assemble();
  SolveModes();
}

int FeDeck::PlateType(int e) const {
  const int per_row = mesh_.columns() - 1;
  const int row = row_types_ == 1 ? 0 : e / per_row;
  return span_of_column_[static_cast<std::size_t>(e % per_row)] * row_types_ + row;
}

// The slab over a web's width (a girder by its dimensions) is the top of the web: across the
// deck it bends as the web's whole depth with the slab (E (t + d)^3 / 12 (1 - nu^2) for D_y), so
// that the slab spans the clear distance between the webs, as in the solid deck; along the deck
// and in torsion it is the slab (the web's own bending and torsion are the girder's). Elsewhere
// (and on row type t of a slab) the span's section.
PlateSection FeDeck::JointSection(int span, int t) const {
  PlateSection s = sections_[static_cast<std::size_t>(span)];
  if (row_types_ == 1) return s;
  const double y0 = mesh_.y[t], y1 = mesh_.y[t + 1], tol = 1e-9 * config_.width;
  const SlabSection& slab = config_.fe.slabs[static_cast<std::size_t>(span)];
  for (const Girder& girder : config_.fe.girders) {
    const Girder& g = girder.In(static_cast<std::size_t>(span));
    if (!g.by_dimensions) continue;
    if (y0 >= girder.y - g.web_width / 2 - tol && y1 <= girder.y + g.web_width / 2 + tol) {
      const GirderSection web = SectionOf(g, slab);
      const double depth = slab.thickness + g.web_depth, nu = slab.nu;
      s.Db(1, 1) = std::max(s.Db(1, 1),
                            std::min(web.E, slab.E) * depth * depth * depth / (12 * (1 - nu * nu)));
    }
  }
  return s;
}

int FeDeck::RowAt(double y) const {
  for (int j = 0; j < mesh_.rows(); ++j)
    if (std::abs(mesh_.y[j] - y) <= 1e-9 * config_.width) return j;
  return -1;
}

// A diaphragm runs along its node column, the direction t = (sin, cos) of the skew (from
// (X, 0) towards (X + b tan, b)); the beam's own axes are x' = t and y' = (-cos, sin) (t turned
// left), so that its DOFs are w, the slopes along x' and y', and the displacements along them:
// per node, local = T global with T's rows (1, 0, 0, 0, 0), (0, sin, cos, 0, 0),
// (0, -cos, sin, 0, 0), (0, 0, 0, sin, cos), (0, 0, 0, -cos, sin); K = T^T K' T.
void FeDeck::AssembleDiaphragms() {
  diaphragms_.clear();
  const Diaphragms& dia = config_.fe.diaphragms;
  if (!dia.given()) return;
  const double cs = mesh_.cos_skew(), sn = mesh_.sin_skew();
  Eigen::Matrix<double, 10, 10> T = Eigen::Matrix<double, 10, 10>::Zero();
  for (int a = 0; a < 2; ++a) {
    const int o = 5 * a;
    T(o + kW, o + kW) = 1;
    T(o + kBx, o + kBx) = sn, T(o + kBx, o + kBy) = cs;
    T(o + kBy, o + kBx) = -cs, T(o + kBy, o + kBy) = sn;
    T(o + kU, o + kU) = sn, T(o + kU, o + kV) = cs;
    T(o + kV, o + kU) = -cs, T(o + kV, o + kV) = sn;
  }
  // The columns: every support line's and (or) every mid-span's (FeMeshDivisions' even counts).
  std::vector<std::pair<int, int>> columns;  // (column, the span whose slab it takes)
  const int spans = static_cast<int>(config_.spans.size());
  for (int k = 0; k <= spans; ++k) {
    const int c = mesh_.support_column[static_cast<std::size_t>(k)];
    if (dia.at_supports) columns.push_back({c, std::min(k, spans - 1)});
    if (dia.at_midspans && k < spans)
      columns.push_back({c + per_span_[static_cast<std::size_t>(k)] / 2, k});
  }
  const Girder& g = dia.section;
  for (const auto& [c, span] : columns) {
    const GirderSection sec = SectionOf(g, config_.fe.slabs[static_cast<std::size_t>(span)]);
    for (int j = 0; j + 1 < mesh_.rows(); ++j) {
      BeamMatrix Kb, Mb;
      GirderMatrices((mesh_.y[j + 1] - mesh_.y[j]) / cs, sec, &Kb, &Mb);
      diaphragms_.push_back({c, j, T.transpose() * Kb * T, T.transpose() * Mb * T});
    }
  }
}

void FeDeck::ColumnMembers(int c, const Eigen::MatrixXd& coef, Eigen::Ref<Eigen::VectorXd> G,
                           Eigen::Ref<Eigen::VectorXd> mass) const {
  for (const DiaphragmElement& d : diaphragms_) {
    if (d.column != c) continue;
    const int nodes[2] = {mesh_.Node(c, d.row), mesh_.Node(c, d.row + 1)};
    for (int local = 0; local < 2; ++local)
      NodeRows(d.K, d.M, nodes, 2, local, d.row + local, coef, G, mass);
  }
}

int FeDeck::GirderAt(double y) const {
  const std::vector<Girder>& gs = config_.fe.girders;
  for (std::size_t g = 0; g < gs.size(); ++g)
    if (std::abs(gs[g].y - y) <= 1e-9 * config_.width) return static_cast<int>(g);
  return -1;
}

void FeDeck::Assemble() {
  const FiniteElementSlab& fe = config_.fe;
  const bool girders = !fe.girders.empty();
  per_node_ = girders ? 5 : 3;  // invariant 8
  const int pn = per_node_, spans = static_cast<int>(config_.spans.size());
  const int per_row = mesh_.columns() - 1;
  span_of_column_.clear();
  for (std::size_t k = 0; k + 1 < mesh_.support_column.size(); ++k)
    for (int i = mesh_.support_column[k]; i < mesh_.support_column[k + 1]; ++i)
      span_of_column_.push_back(static_cast<int>(k));

  // Invariant 1: per support line its held w DOFs (a line support's every node, a bearing
  // line's rigid bearings) and its springs; on a girder deck the in-plane restraint.
  free_.assign(dofs(), 0);
  held_.assign(mesh_.support_column.size(), {});
  springs_.assign(mesh_.support_column.size(), {});
  std::vector<std::pair<int, double>> rotational;  // (node, stiffness), about the support line
  for (std::size_t k = 0; k < mesh_.support_column.size(); ++k) {
    const int column = mesh_.support_column[k];
    const std::vector<Bearing> bearings = fe.BearingsOf(static_cast<int>(k) + 1);
    if (bearings.empty()) {
      for (int j = 0; j < mesh_.rows(); ++j) held_[k].push_back(WDof(mesh_.Node(column, j)));
      continue;
    }
    for (const Bearing& b : bearings) {
      const int node = mesh_.Node(column, RowAt(b.y));
      if (b.rigid())
        held_[k].push_back(WDof(node));
      else
        springs_[k].push_back({WDof(node), b.stiffness});
      if (b.rotational_stiffness > 0) rotational.push_back({node, b.rotational_stiffness});
    }
  }
  for (const auto& line : held_)
    for (int d : line) free_[d] = -1;
  slaves_.clear();
  if (girders) {
    // Statically determinate in plan: u, v at the first support line's first bearing on a
    // girder's axis (or its first bearing; or its node on y = 0, a line support), v at the last
    // line's; held at the bearing's level h below
    // the mid-plane (Bearing::depth, 0 by default): there a fibre moves by u + h bx, v + h by, so
    // the held in-plane DOF is the slave of its rotation, u = -h bx (h = 0: held outright). A
    // bearing at a girder's soffit lets the deck's mid-plane slide as its girders bend, as a
    // solid deck's does (docs/fe_deck.md: a longitudinal mode appears).
    auto first = [&](std::size_t k, int* node, double* h) {
      const std::vector<Bearing> bearings = fe.BearingsOf(static_cast<int>(k) + 1);
      const int column = mesh_.support_column[k];
      *node = mesh_.Node(column, 0), *h = 0;
      if (bearings.empty()) return;
      // The first bearing on a girder's axis (whose section is the arm to its level), or the
      // first.
      const Bearing* pick = &bearings.front();
      for (const Bearing& q : bearings)
        if (GirderAt(q.y) >= 0) {
          pick = &q;
          break;
        }
      const Bearing& b = *pick;
      *node = mesh_.Node(column, RowAt(b.y));
      *h = b.depth;
    };
    int a = 0, b = 0;
    double ha = 0, hb = 0;
    first(0, &a, &ha);
    first(held_.size() - 1, &b, &hb);
    slaves_.push_back({pn * a + kU, pn * a + kBx, -ha});
    slaves_.push_back({pn * a + kV, pn * a + kBy, -ha});
    slaves_.push_back({pn * b + kV, pn * b + kBy, -hb});
    for (const Slave& sl : slaves_) free_[sl.dof] = -1;
  }
  free_count_ = 0;
  for (int& f : free_) f = f < 0 ? -1 : free_count_++;

  // The elements of one span and row type are congruent parallelograms of one section: their
  // matrices are those of the first such element, computed once (an element's matrices depend
  // on its corners' differences only). On a slab every row is one type, its first (invariant
  // 8: the bits of a slab's deck). The largest element eigenvalue bounds the assembled
  // problem's (the element eigenvalue theorem): the condition's numerator.
  const int ne = 4 * pn;
  plate_K_.assign(static_cast<std::size_t>(spans * row_types_), Eigen::MatrixXd::Zero(ne, ne));
  plate_M_ = plate_K_;
  element_bound_ = 0;
  auto bound = [&](const Eigen::MatrixXd& K, const Eigen::MatrixXd& M) {
    Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> ge(K, M, Eigen::EigenvaluesOnly);
    element_bound_ = std::max(element_bound_, ge.eigenvalues().maxCoeff());
  };
  for (int k = 0; k < spans; ++k) {
    for (int t = 0; t < row_types_; ++t) {
      double x[4], y[4];
      mesh_.Corners(t * per_row + mesh_.support_column[static_cast<std::size_t>(k)], x, y);
      Eigen::Matrix<double, 12, 12> Kp, Mp;
      Mitc4Matrices(x, y, JointSection(k, t), &Kp, &Mp);
      Eigen::MatrixXd& K = plate_K_[static_cast<std::size_t>(k * row_types_ + t)];
      Eigen::MatrixXd& M = plate_M_[static_cast<std::size_t>(k * row_types_ + t)];
      for (int a = 0; a < 12; ++a)
        for (int b = 0; b < 12; ++b) {
          K(pn * (a / 3) + a % 3, pn * (b / 3) + b % 3) = Kp(a, b);
          M(pn * (a / 3) + a % 3, pn * (b / 3) + b % 3) = Mp(a, b);
        }
      if (girders) {
        const SlabSection& slab = fe.slabs[static_cast<std::size_t>(k)];
        MembraneMatrix Km, Mm;
        MembraneMatrices(x, y, slab.E, slab.nu, slab.thickness, slab.density, &Km, &Mm);
        for (int a = 0; a < 8; ++a)
          for (int b = 0; b < 8; ++b) {
            K(pn * (a / 2) + kU + a % 2, pn * (b / 2) + kU + b % 2) = Km(a, b);
            M(pn * (a / 2) + kU + a % 2, pn * (b / 2) + kU + b % 2) = Mm(a, b);
          }
      }
      bound(K, M);
    }
  }
  // The girders: per girder and span one element's matrices (a span's columns are uniform).
  girder_row_.clear();
  beam_K_.clear(), beam_M_.clear();
  for (const Girder& girder : fe.girders) {
    girder_row_.push_back(RowAt(girder.y));
    for (int k = 0; k < spans; ++k) {
      const int i = mesh_.support_column[static_cast<std::size_t>(k)];
      const SlabSection& slab = fe.slabs[static_cast<std::size_t>(k)];
      const Girder& g = girder.In(static_cast<std::size_t>(k));  // its section in span k
      BeamMatrix Kb, Mb;
      GirderMatrices(mesh_.u[i + 1] - mesh_.u[i], SectionOf(g, slab), &Kb, &Mb);
      beam_K_.push_back(Kb), beam_M_.push_back(Mb);
      bound(Kb, Mb);
    }
  }

  AssembleDiaphragms();
  for (const DiaphragmElement& d : diaphragms_) bound(d.K, d.M);

  // Every element's matrices into the full DOFs' triplets (the held rows kept for the reactions).
  std::vector<Eigen::Triplet<double>> kt, mt;
  kt.reserve(static_cast<std::size_t>(mesh_.elements()) * ne * ne);
  mt.reserve(kt.capacity());
  // An element's matrices over its `count` nodes (per_node() DOFs each, node by node).
  auto scatter = [&](const int* nodes, int count, const auto& Ke, const auto& Me) {
    for (int a = 0; a < count * pn; ++a)
      for (int b = 0; b < count * pn; ++b) {
        const int da = pn * nodes[a / pn] + a % pn, db = pn * nodes[b / pn] + b % pn;
        kt.emplace_back(da, db, Ke(a, b));
        mt.emplace_back(da, db, Me(a, b));
      }
  };
  for (int e = 0; e < mesh_.elements(); ++e) {
    int nodes[4];
    mesh_.ElementNodes(e, nodes);
    const std::size_t type = static_cast<std::size_t>(PlateType(e));
    scatter(nodes, 4, plate_K_[type], plate_M_[type]);
  }
  for (std::size_t g = 0; g < girder_row_.size(); ++g)
    for (int i = 0; i < per_row; ++i) {
      const std::size_t type =
          g * static_cast<std::size_t>(spans) +
          static_cast<std::size_t>(span_of_column_[static_cast<std::size_t>(i)]);
      const int nodes[2] = {mesh_.Node(i, girder_row_[g]), mesh_.Node(i + 1, girder_row_[g])};
      scatter(nodes, 2, beam_K_[type], beam_M_[type]);
    }
  for (const DiaphragmElement& d : diaphragms_) {
    const int nodes[2] = {mesh_.Node(d.column, d.row), mesh_.Node(d.column, d.row + 1)};
    scatter(nodes, 2, d.K, d.M);
  }
  for (const auto& line : springs_)
    for (const auto& [d, k] : line) kt.emplace_back(d, d, k);
  {
    // A rotational bearing resists the slope normal to the support line, n = (cos, -sin) of
    // the skew (the rotation about the line).
    const double cs = mesh_.cos_skew(), sn = mesh_.sin_skew();
    const double n[2] = {cs, -sn};
    for (const auto& [node, k] : rotational)
      for (int a = 0; a < 2; ++a)
        for (int b = 0; b < 2; ++b)
          kt.emplace_back(pn * node + kBx + a, pn * node + kBx + b, k * n[a] * n[b]);
  }

  // The slaves' rows and columns onto their masters' (T^T K T for u_slave = factor u_master).
  if (!slaves_.empty()) {
    std::vector<int> slave_of(static_cast<std::size_t>(dofs()), -1);
    for (std::size_t q = 0; q < slaves_.size(); ++q)
      slave_of[static_cast<std::size_t>(slaves_[q].dof)] = static_cast<int>(q);
    for (auto* list : {&kt, &mt}) {
      std::vector<Eigen::Triplet<double>> mapped;
      mapped.reserve(list->size());
      for (const auto& t : *list) {
        int r = t.row(), c = t.col();
        double v = t.value();
        if (const int q = slave_of[static_cast<std::size_t>(r)]; q >= 0)
          r = slaves_[static_cast<std::size_t>(q)].master,
          v *= slaves_[static_cast<std::size_t>(q)].factor;
        if (const int q = slave_of[static_cast<std::size_t>(c)]; q >= 0)
          c = slaves_[static_cast<std::size_t>(q)].master,
          v *= slaves_[static_cast<std::size_t>(q)].factor;
        if (v != 0) mapped.emplace_back(r, c, v);
      }
      list->swap(mapped);
    }
  }

  Eigen::SparseMatrix<double> Kfull(dofs(), dofs()), Mfull(dofs(), dofs());
  Kfull.setFromTriplets(kt.begin(), kt.end());
  Mfull.setFromTriplets(mt.begin(), mt.end());
  // The free block, and the held rows (in held order) for the reactions.
  std::vector<Eigen::Triplet<double>> fk, fm, hr;
  held_row_of_.assign(dofs(), -1);
  int held_rows = 0;
  for (const auto& line : held_)
    for (int d : line) held_row_of_[d] = held_rows++;
  for (int c = 0; c < Kfull.outerSize(); ++c)
    for (Eigen::SparseMatrix<double>::InnerIterator it(Kfull, c); it; ++it) {
      const int r = static_cast<int>(it.row());
      if (free_[r] >= 0 && free_[c] >= 0) fk.emplace_back(free_[r], free_[c], it.value());
      if (held_row_of_[r] >= 0) hr.emplace_back(held_row_of_[r], c, it.value());
    }
  for (int c = 0; c < Mfull.outerSize(); ++c)
    for (Eigen::SparseMatrix<double>::InnerIterator it(Mfull, c); it; ++it) {
      const int r = static_cast<int>(it.row());
      if (free_[r] >= 0 && free_[c] >= 0) fm.emplace_back(free_[r], free_[c], it.value());
    }
  K_.resize(free_count_, free_count_);
  M_.resize(free_count_, free_count_);
  K_.setFromTriplets(fk.begin(), fk.end());
  M_.setFromTriplets(fm.begin(), fm.end());
  held_rows_.resize(held_rows, dofs());
  held_rows_.setFromTriplets(hr.begin(), hr.end());
  factor_.compute(K_);
  if (factor_.info() != Eigen::Success)
    throw ConfigError("deck", "the finite-element stiffness is singular (check the supports)");
}

std::vector<double> FeDeck::SupportForces(const Eigen::VectorXd& u,
                                          const Eigen::VectorXd& f) const {
  const Eigen::VectorXd r = held_rows_ * u;
  std::vector<double> out(held_.size(), 0.0);
  for (std::size_t k = 0; k < held_.size(); ++k) {
    for (int d : held_[k]) out[k] += r(held_row_of_[d]) - f(d);
    for (const auto& [d, stiffness] : springs_[k]) out[k] -= stiffness * u(d);
  }
  return out;
}

void FeDeck::SolveModes() {
  const ModeSelection& sel = config_.modes;
  if (sel.count <= 0 && !(sel.fmax_hz > 0))
    throw ConfigError("deck.modes", "a finite-element deck needs modes.count or modes.fmax_hz");
  const int n = free_count_;
  // The solver finds at most n - 2 eigenpairs of n unknowns; asking for more is refused, not
  // answered with fewer.
  if (sel.count > n - 2)
    throw ConfigError("deck.modes.count", std::to_string(sel.count) +
                                              " modes asked, the mesh has " + std::to_string(n) +
                                              " unknowns (at most " + std::to_string(n - 2) +
                                              " modes): give a smaller mesh.element_size");
  using Op = LdltShiftInvert;
  using BOp = Spectra::SparseSymMatProd<double>;
  // Shift-invert about sigma < 0 (K is positive definite: the supports hold every rigid motion):
  // the eigenvalues nearest it are the lowest.
  const double sigma = -1.0;
  Op op(K_, M_);
  BOp bop(M_);
  const double wmax = 2 * std::numbers::pi * sel.fmax_hz;
  int nev = sel.count > 0 ? sel.count : 24;
  Eigen::VectorXd lambda;
  Eigen::MatrixXd vectors;
  for (;;) {
    nev = std::min(nev, n - 2);
    const int ncv = std::min(n, std::max(2 * nev + 1, nev + 20));
    Spectra::SymGEigsShiftSolver<Op, BOp, Spectra::GEigsMode::ShiftInvert> eigs(op, bop, nev, ncv,
                                                                                sigma);
    eigs.init();
    eigs.compute(Spectra::SortRule::LargestMagn, 1000, 1e-12, Spectra::SortRule::SmallestAlge);
    if (eigs.info() != Spectra::CompInfo::Successful)
      throw ConfigError("deck.modes", "the sparse eigen-solver did not converge for " +
                                          std::to_string(nev) + " modes");
    lambda = eigs.eigenvalues();
    vectors = eigs.eigenvectors();
    // fmax: enough modes found once the highest is beyond it (or the mesh has no more).
    const double top = std::sqrt(std::max(0.0, lambda.maxCoeff()));
    if (sel.count > 0 || top > wmax || nev >= n - 2) break;
    // A plate's mode count grows about in proportion to the frequency (Weyl: N ~ area omega
    // sqrt(m / D) / 4 pi): ask for that many, 15 % more, in one more solve (doubling took up to
    // three: the paper deck's 110 modes 3 min against 49 s).
    nev = std::max(nev + 8, static_cast<int>(std::ceil(1.15 * nev * wmax / std::max(top, 1e-9))));
  }
  // Ascending (Spectra's SmallestAlge order), every eigenvalue positive.
  std::vector<int> order(static_cast<std::size_t>(lambda.size()));
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return lambda(a) < lambda(b); });
  int keep = 0;
  for (int i : order) {
    if (!(lambda(i) > 0))
      throw ConfigError("deck", "a finite-element mode has a non-positive eigenvalue");
    if (sel.count > 0 ? keep < sel.count : std::sqrt(lambda(i)) <= wmax) ++keep;
  }
  if (keep == 0)
    throw ConfigError("deck.modes.fmax_hz", "no mode is below " + Num(sel.fmax_hz) + " Hz");
  all_hz_.resize(lambda.size());
  omega_.resize(keep);
  modes_.setZero(dofs(), keep);
  for (std::size_t r = 0; r < order.size(); ++r) {
    const int i = order[r];
    all_hz_(static_cast<int>(r)) = std::sqrt(lambda(i)) / (2 * std::numbers::pi);
    if (static_cast<int>(r) >= keep) continue;
    omega_(static_cast<int>(r)) = std::sqrt(lambda(i));
    // Invariant 2: the largest nodal deflection positive (the first of equal ones).
    int at = -1;
    double best = -1;
    for (int d = 0; d < dofs(); d += per_node_) {
      if (free_[d] < 0) continue;
      const double v = std::abs(vectors(free_[d], i));
      if (v > best * (1 + 1e-9)) best = v, at = d;
    }
    const double sign = vectors(free_[at], i) < 0 ? -1.0 : 1.0;
    for (int d = 0; d < dofs(); ++d)
      if (free_[d] >= 0) modes_(d, static_cast<int>(r)) = sign * vectors(free_[d], i);
    for (const Slave& sl : slaves_)
      modes_(sl.dof, static_cast<int>(r)) = sl.factor * modes_(sl.master, static_cast<int>(r));
  }
  condition_ = element_bound_ / (omega_(0) * omega_(0));
}

Eigen::MatrixXd FeDeck::SolveAll(const Eigen::MatrixXd& G) const {
  Eigen::MatrixXd rhs(free_count_, G.cols());
  for (int d = 0; d < dofs(); ++d)
    if (free_[d] >= 0) rhs.row(free_[d]) = G.row(d);
  const Eigen::MatrixXd u = BlockSolve(factor_, rhs);
  Eigen::MatrixXd all = Eigen::MatrixXd::Zero(dofs(), G.cols());
  for (int d = 0; d < dofs(); ++d)
    if (free_[d] >= 0) all.row(d) = u.row(free_[d]);
  for (const Slave& sl : slaves_) all.row(sl.dof) = sl.factor * all.row(sl.master);
  return all;
}

Eigen::VectorXd FeDeck::Solve(const Eigen::VectorXd& f) const {
  Eigen::VectorXd rhs(free_count_);
  for (int d = 0; d < dofs(); ++d)
    if (free_[d] >= 0) rhs(free_[d]) = f(d);
  const Eigen::VectorXd u = factor_.solve(rhs);
  Eigen::VectorXd all = Eigen::VectorXd::Zero(dofs());
  for (int d = 0; d < dofs(); ++d)
    if (free_[d] >= 0) all(d) = u(free_[d]);
  for (const Slave& sl : slaves_) all(sl.dof) = sl.factor * all(sl.master);
  return all;
}

bool FeDeck::WeightsAt(double x, double y, PointWeights* p) const {
  double r = 0, s = 0;
  if (!mesh_.Locate(x, y, &p->element, &r, &s)) return false;
  Mitc4Shape(r, s, p->N, p->dNr, p->dNs);
  mesh_.ElementNodes(p->element, p->nodes);
  return true;
}

Eigen::VectorXd FeDeck::PointLoad(double x, double y, double P) const {
  Eigen::VectorXd f = Eigen::VectorXd::Zero(dofs());
  PointWeights p;
  if (!WeightsAt(x, y, &p)) return f;
  for (int a = 0; a < 4; ++a) f(WDof(p.nodes[a])) -= P * p.N[a];
  return f;
}

double FeDeck::DeflectionAt(const Eigen::Ref<const Eigen::VectorXd>& u, double x, double y) const {
  PointWeights p;
  if (!WeightsAt(x, y, &p)) return 0.0;
  double w = 0;
  for (int a = 0; a < 4; ++a) w += p.N[a] * u(WDof(p.nodes[a]));
  return w;
}

void FeDeck::Evaluate(double x, double y, double* phi, double* dphidx, double* dphidy) const {
  const int nm = count();
  PointWeights p;
  if (!WeightsAt(x, y, &p)) {
    for (int m = 0; m < nm; ++m) {
      phi[m] = dphidx[m] = 0;
      if (dphidy) dphidy[m] = 0;
    }
    return;
  }
  double xe[4], ye[4];
  mesh_.Corners(p.element, xe, ye);
  const Eigen::Matrix2d Ji = Mitc4Jacobian(xe, ye, p.dNr, p.dNs).inverse();
  for (int m = 0; m < nm; ++m) {
    double w = 0, wx = 0, wy = 0;
    for (int a = 0; a < 4; ++a) {
      const double v = modes_(WDof(p.nodes[a]), m);
      w += p.N[a] * v;
      wx += (Ji(0, 0) * p.dNr[a] + Ji(0, 1) * p.dNs[a]) * v;
      wy += (Ji(1, 0) * p.dNr[a] + Ji(1, 1) * p.dNs[a]) * v;
    }
    phi[m] = w, dphidx[m] = wx;
    if (dphidy) dphidy[m] = wy;
  }
}

double FeDeck::Value(int mode, double x, double y) const {
  return DeflectionAt(modes_.col(mode), x, y);
}

}  // namespace bridgemc::internal

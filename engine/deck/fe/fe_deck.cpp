#include "deck/fe/fe_deck.hpp"

#include "deck/fe/block_solve.hpp"

#include <Spectra/MatOp/SparseSymMatProd.h>
#include <Spectra/SymGEigsShiftSolver.h>

#include <algorithm>
#include <cmath>
#include <numbers>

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

void FeMeshDivisions(const DeckConfig& config, std::vector<int>* per_span, int* across) {
  const double h =
      config.fe.element_size > 0 ? config.fe.element_size : internal::StartingElementSize(config);
  // Even counts: a node column at every mid-span (the default sections' moments are then the
  // elements' end forces there, fe_effects.cpp) and a node row on the centreline.
  const auto even = [](int n) { return n + n % 2; };
  per_span->clear();
  for (double l : config.spans)
    per_span->push_back(std::max(2, even(static_cast<int>(std::ceil(l / h - 1e-9)))));
  *across = std::max(limits::kMinFeElementsAcross,
                     even(static_cast<int>(std::ceil(config.width / h - 1e-9))));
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

PlateSection Section(const DeckConfig& c, int span, const std::vector<int>& per_span, int across) {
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
    double h = c.width / across;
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
  mesh_ = MakePlateMesh(config_.spans, config_.width, config_.fe.skew_deg, per_span, across);
  line_ = LineMesh(config_.spans, per_span, LineMesh::Shape::kLinear);
  if (mesh_.nodes() > limits::kMaxFeNodes)
    throw ConfigError("deck.mesh.element_size",
                      "the mesh would have " + std::to_string(mesh_.nodes()) +
                          " nodes, must be <= " + std::to_string(limits::kMaxFeNodes) +
                          " (give a larger element_size)");
  sections_.clear();
  for (std::size_t k = 0; k < config_.spans.size(); ++k)
    sections_.push_back(Section(config_, static_cast<int>(k), per_span, across));
  Assemble();
  SolveModes();
}

void FeDeck::Assemble() {
  const int pn = kPerNode;
  // Invariant 1: the held DOFs (-1), then the free ones numbered in order.
  free_.assign(dofs(), 0);
  held_.assign(mesh_.support_column.size(), {});
  for (std::size_t k = 0; k < mesh_.support_column.size(); ++k)
    for (int j = 0; j < mesh_.rows(); ++j)
      held_[k].push_back(WDof(mesh_.Node(mesh_.support_column[k], j)));
  for (const auto& line : held_)
    for (int d : line) free_[d] = -1;
  free_count_ = 0;
  for (int& f : free_) f = f < 0 ? -1 : free_count_++;

  // The elements of one span are congruent parallelograms (plate_mesh.hpp: uniform columns in a
  // span, uniform rows, one skew) of one section: their matrices are those of the span's first
  // element, computed once (the element's matrices depend on its corners' differences only).
  // The largest element eigenvalue bounds the assembled problem's (the element eigenvalue
  // theorem): the condition's numerator.
  const int per_row = mesh_.columns() - 1;
  std::vector<Eigen::Matrix<double, 12, 12>>& span_K = span_K_;
  std::vector<Eigen::Matrix<double, 12, 12>>& span_M = span_M_;
  span_K.assign(sections_.size(), {});
  span_M.assign(sections_.size(), {});
  element_bound_ = 0;
  for (std::size_t k = 0; k < sections_.size(); ++k) {
    double x[4], y[4];
    mesh_.Corners(mesh_.support_column[k], x, y);
    Mitc4Matrices(x, y, sections_[k], &span_K[k], &span_M[k]);
    Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::Matrix<double, 12, 12>> ge(
        span_K[k], span_M[k], Eigen::EigenvaluesOnly);
    element_bound_ = std::max(element_bound_, ge.eigenvalues().maxCoeff());
  }
  std::vector<int>& span_of_column = span_of_column_;
  span_of_column.clear();
  for (std::size_t k = 0; k + 1 < mesh_.support_column.size(); ++k)
    for (int i = mesh_.support_column[k]; i < mesh_.support_column[k + 1]; ++i)
      span_of_column.push_back(static_cast<int>(k));
  // Every element's matrices into the full DOFs' triplets (the held rows kept for the reactions).
  std::vector<Eigen::Triplet<double>> kt, mt;
  kt.reserve(static_cast<std::size_t>(mesh_.elements()) * 144);
  mt.reserve(kt.capacity());
  for (int e = 0; e < mesh_.elements(); ++e) {
    int nodes[4];
    mesh_.ElementNodes(e, nodes);
    const std::size_t k = static_cast<std::size_t>(span_of_column[e % per_row]);
    const Eigen::Matrix<double, 12, 12>& Ke = span_K[k];
    const Eigen::Matrix<double, 12, 12>& Me = span_M[k];
    for (int a = 0; a < 12; ++a)
      for (int b = 0; b < 12; ++b) {
        const int da = pn * nodes[a / 3] + a % 3, db = pn * nodes[b / 3] + b % 3;
        kt.emplace_back(da, db, Ke(a, b));
        mt.emplace_back(da, db, Me(a, b));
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
  for (std::size_t k = 0; k < held_.size(); ++k)
    for (int d : held_[k]) out[k] += r(held_row_of_[d]) - f(d);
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
    for (int d = 0; d < dofs(); d += kPerNode) {
      if (free_[d] < 0) continue;
      const double v = std::abs(vectors(free_[d], i));
      if (v > best * (1 + 1e-9)) best = v, at = d;
    }
    const double sign = vectors(free_[at], i) < 0 ? -1.0 : 1.0;
    for (int d = 0; d < dofs(); ++d)
      if (free_[d] >= 0) modes_(d, static_cast<int>(r)) = sign * vectors(free_[d], i);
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

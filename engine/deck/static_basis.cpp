#include "deck/static_basis.hpp"

#include <Eigen/Sparse>
#include <algorithm>
#include <cmath>

#include "bridgemc/config_error.hpp"
#include "deck/fe/block_solve.hpp"

namespace bridgemc::internal {

namespace {

// Five-point Gauss-Legendre on [0, 1]: exact for the degree-6 products of two cubics.
struct Gauss5 {
  double s[5], w[5];
  Gauss5() {
    Eigen::VectorXd x, wt;
    GaussLegendre(5, &x, &wt);
    for (int i = 0; i < 5; ++i) s[i] = 0.5 * (1 + x(i)), w[i] = 0.5 * wt(i);
  }
};

}  // namespace

TransverseBasis StaticTransverse(const DeckConfig& deck) {
  const RitzBasis& b = deck.basis;
  if (b.StaticLegendre()) return TransverseBasis(deck.width, b.StaticTerms());
  return TransverseBasis::Elements(deck.width, b.StaticElements(deck.width));
}

StaticBasis::StaticBasis(const DeckConfig& deck, const BeamBasis& mesh, TransverseBasis across)
    : mesh_(mesh),
      transverse_(std::move(across)),
      x_dofs_(2 * mesh.node_count()),
      terms_(transverse_.count()),
      Dx_(deck.D_x),
      Dy_(deck.D_y),
      nuDy_(deck.nu_xy * deck.D_y),
      Dxy_(deck.D_xy),
      m_(deck.mass_per_area()) {
  static const Gauss5 gauss;
  const int ne = mesh.element_count();
  elements_.resize(ne);
  for (int e = 0; e < ne; ++e) {
    Element& el = elements_[e];
    el.h = mesh.element_length(e);
    for (auto* m : {&el.E22, &el.E00, &el.E20, &el.E11})
      for (auto& row : *m) row.fill(0.0);
    for (int q = 0; q < 5; ++q) {
      const HermiteShape hs = HermiteShape::At(gauss.s[q], el.h);
      const double w = gauss.w[q] * el.h;
      for (int a = 0; a < 4; ++a) {
        for (int b = 0; b < 4; ++b) {
          el.E22[a][b] += w * hs.ddn[a] * hs.ddn[b];
          el.E00[a][b] += w * hs.n[a] * hs.n[b];
          el.E20[a][b] += w * hs.ddn[a] * hs.n[b];
          el.E11[a][b] += w * hs.dn[a] * hs.dn[b];
        }
      }
    }
  }
  // Free DOFs: all but the deflection of a support node, for every transverse term.
  free_.assign(size(), -1);
  std::vector<bool> support(x_dofs_, false);
  for (int n : mesh.support_nodes()) support[2 * n] = true;
  for (int d = 0; d < x_dofs_; ++d) {
    if (support[d]) continue;
    for (int k = 0; k < terms_; ++k) free_[Index(d, k)] = free_count_++;
  }
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(static_cast<std::size_t>(ne) * 16 * terms_ * terms_);
  for (int e = 0; e < ne; ++e) {
    for (int a = 0; a < 4; ++a) {
      for (int b = 0; b < 4; ++b) {
        for (int k = 0; k < terms_; ++k) {
          const int i = free_[Index(2 * e + a, k)];
          if (i < 0) continue;
          for (int l : transverse_.couples(k)) {
            const int j = free_[Index(2 * e + b, l)];
            if (j < 0) continue;
            entries.emplace_back(i, j, Stiffness(elements_[e], a, k, b, l));
          }
        }
      }
    }
  }
  Eigen::SparseMatrix<double> K(free_count_, free_count_);
  K.setFromTriplets(entries.begin(), entries.end());
  chol_.compute(K);
  if (chol_.info() != Eigen::Success)
    throw ConfigError("deck", "the static stiffness is not positive definite");
}

double StaticBasis::Stiffness(const Element& e, int a, int k, int b, int l) const {
  // 1/2 [D_x w_xx^2 + 2 nu_xy D_y w_xx w_yy + D_y w_yy^2 + 4 D_xy w_xy^2] for w = N_a Y_k and
  // v = N_b Y_l (for Legendre the value Gram is the identity: transverse_basis.hpp, 2).
  const TransverseBasis& t = transverse_;
  double v =
      Dy_ * e.E00[a][b] * t.curvature_gram()(k, l) +
      nuDy_ * (e.E20[a][b] * t.curvature_value()(l, k) + e.E20[b][a] * t.curvature_value()(k, l)) +
      4 * Dxy_ * e.E11[a][b] * t.slope_gram()(k, l);
  const double g = t.value_gram()(k, l);
  if (g != 0) v += Dx_ * e.E22[a][b] * g;
  return v;
}

Eigen::VectorXd StaticBasis::Value(double x, double y) const {
  Eigen::VectorXd g = Eigen::VectorXd::Zero(size());
  const MeshPoint p = mesh_.At(std::clamp(x, 0.0, mesh_.length()));
  std::vector<double> Y(terms_);
  transverse_.Evaluate(y, Y.data(), nullptr, nullptr);
  for (int a = 0; a < 4; ++a)
    for (int k = 0; k < terms_; ++k) g(Index(2 * p.element + a, k)) += p.n[a] * Y[k];
  return g;
}

Eigen::VectorXd StaticBasis::Moment(double x, double y, bool along_x) const {
  Eigen::VectorXd g = Eigen::VectorXd::Zero(size());
  std::vector<double> Y(terms_), Ydd(terms_);
  transverse_.Evaluate(y, Y.data(), nullptr, Ydd.data());
  // The element(s) of x, at a node each with weight 1/2 (LineMesh::ElementsAt).
  const std::vector<std::pair<int, double>> at = mesh_.ElementsAt(x);
  const double share = 1.0 / static_cast<double>(at.size());
  for (const auto& [e, s] : at) {
    const HermiteShape hs = HermiteShape::At(s, mesh_.element_length(e));
    for (int a = 0; a < 4; ++a) {
      for (int k = 0; k < terms_; ++k) {
        const double wxx = hs.ddn[a] * Y[k], wyy = hs.n[a] * Ydd[k];
        const double m = along_x ? Dx_ * wxx + nuDy_ * wyy : Dy_ * wyy + nuDy_ * wxx;
        g(Index(2 * e + a, k)) += share * m;
      }
    }
  }
  return g;
}

Eigen::VectorXd StaticBasis::StripMomentDirect(double x, double y0, double y1) const {
  Eigen::VectorXd g = Eigen::VectorXd::Zero(size());
  const Eigen::VectorXd I0 = transverse_.Integrals(y0, y1);
  std::vector<double> d0(terms_), d1(terms_), v(terms_);
  transverse_.Evaluate(y0, v.data(), d0.data(), nullptr);
  transverse_.Evaluate(y1, v.data(), d1.data(), nullptr);
  const std::vector<std::pair<int, double>> at = mesh_.ElementsAt(x);
  const double share = 1.0 / static_cast<double>(at.size());
  for (const auto& [e, s] : at) {
    const HermiteShape hs = HermiteShape::At(s, mesh_.element_length(e));
    for (int a = 0; a < 4; ++a) {
      for (int k = 0; k < terms_; ++k)
        g(Index(2 * e + a, k)) +=
            share * (Dx_ * hs.ddn[a] * I0(k) + nuDy_ * hs.n[a] * (d1[k] - d0[k]));
    }
  }
  return g;
}

Eigen::VectorXd StaticBasis::EndForce(int element, int local, const Eigen::VectorXd& psi) const {
  Eigen::VectorXd g = Eigen::VectorXd::Zero(size());
  const Element& e = elements_[element];
  for (int a = 0; a < 4; ++a) {
    for (int k = 0; k < terms_; ++k) {
      double v = 0;
      for (int l = 0; l < terms_; ++l) {
        if (psi(l) != 0) v += Stiffness(e, a, k, local, l) * psi(l);
      }
      g(Index(2 * element + a, k)) += v;
    }
  }
  return g;
}

Eigen::VectorXd StaticBasis::EndMass(int element, int local, const Eigen::VectorXd& psi) const {
  Eigen::VectorXd g = Eigen::VectorXd::Zero(size());
  const Element& e = elements_[element];
  const Eigen::VectorXd mpsi = ValueGramTimes(psi);
  for (int a = 0; a < 4; ++a)
    for (int k = 0; k < terms_; ++k) g(Index(2 * element + a, k)) += m_ * e.E00[a][local] * mpsi(k);
  return g;
}

Eigen::VectorXd StaticBasis::StripWeights(double y0, double y1) const {
  return transverse_.Project(transverse_.Integrals(y0, y1));
}

Eigen::VectorXd StaticBasis::ValueGramTimes(const Eigen::VectorXd& psi) const {
  if (transverse_.legendre()) return psi;  // the identity (transverse_basis.hpp, 2)
  return transverse_.value_gram() * psi;
}

double StaticBasis::Transverse(const Eigen::VectorXd& psi, double y) const {
  std::vector<double> Y(terms_);
  transverse_.Evaluate(y, Y.data(), nullptr, nullptr);
  return Transverse(psi, Y.data());
}

double StaticBasis::Transverse(const Eigen::VectorXd& psi, const double* Y) const {
  double v = 0;
  for (int k = 0; k < terms_; ++k) v += psi(k) * Y[k];
  return v;
}

Eigen::MatrixXd StaticBasis::MassTimes(const Eigen::MatrixXd& X) const {
  Eigen::MatrixXd Y = Eigen::MatrixXd::Zero(X.rows(), X.cols());
  for (std::size_t el = 0; el < elements_.size(); ++el) {
    const Element& e = elements_[el];
    const int d0 = 2 * static_cast<int>(el);
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b)
        for (int k = 0; k < terms_; ++k)
          for (int l : transverse_.couples(k)) {
            const double g = transverse_.value_gram()(k, l);
            if (g != 0) Y.row(Index(d0 + a, k)) += m_ * e.E00[a][b] * g * X.row(Index(d0 + b, l));
          }
  }
  return Y;
}

Eigen::MatrixXd StaticBasis::Solve(const Eigen::MatrixXd& f) const {
  Eigen::MatrixXd rhs(free_count_, f.cols());
  for (int i = 0; i < size(); ++i) {
    if (free_[i] >= 0) rhs.row(free_[i]) = f.row(i);
  }
  // Legendre's keeps Eigen's own solve, so its numbers stay those of 0.9 (transverse_basis.hpp, 2);
  // the elements' many unknowns solve a block of right-hand sides per traversal of L.
  const Eigen::MatrixXd x =
      transverse_.legendre() ? Eigen::MatrixXd(chol_.solve(rhs)) : BlockSolve(chol_, rhs);
  Eigen::MatrixXd u = Eigen::MatrixXd::Zero(size(), f.cols());
  for (int i = 0; i < size(); ++i) {
    if (free_[i] >= 0) u.row(i) = x.row(free_[i]);
  }
  return u;
}

Eigen::MatrixXd StaticBasis::HalfSolve(const Eigen::MatrixXd& f) const {
  Eigen::MatrixXd rhs(free_count_, f.cols());
  for (int i = 0; i < size(); ++i) {
    if (free_[i] >= 0) rhs.row(free_[i]) = f.row(i);
  }
  Eigen::MatrixXd z = chol_.permutationP() * rhs;
  chol_.matrixL().solveInPlace(z);
  const Eigen::VectorXd scale = chol_.vectorD().cwiseSqrt().cwiseInverse();
  return scale.asDiagonal() * z;
}

}  // namespace bridgemc::internal

// The deck's static solver: the plate in its finest basis, every Hermite DOF of the element mesh
// along x times the transverse functions across (transverse_basis.hpp: by default cubic Hermite
// elements, a conforming C1 plate basis; Legendre polynomials where static_transverse_terms is
// stated), assembled exactly and factored once (sparse Cholesky). The quasi-static reference and
// the static correction of every effect come from it.
//
// Why a basis of its own: the dynamics keep the lowest modes of the Ritz basis (continuous-beam
// modes x Legendre terms), whose 30 beam modes and 14 terms converge frequencies, but not a point
// load's static response: a deflection at the far girders is 0.3-0.6 % off with 14 terms, and a
// moment converges like 1/N in the beam modes. Here every x DOF of the mesh is kept (the Hermite
// beam element is nodally exact for any load), and across, where a wheel's moment field has a
// kink under the load, elements follow it: the paper deck's M_x 0.9 m beside the wheels is within
// 0.1 % of twice the elements with 36 (Legendre's 20 terms: 3.8 % high, 40 terms 1 %;
// tests/test_effects.cpp shows both).
//
// A functional is a vector g over the basis with L(w) = g . u for w = sum u(d, k) N_d(x) Y_k(y),
// d every Hermite DOF (2 per node, value then slope), k < terms. The kept modes are expressed in
// it too (RitzPlate::static_modes): exactly for Legendre (its terms include the dynamics'), by
// their Hermite interpolant across for elements (transverse_basis.hpp, Represent).
//
// Invariants: the stiffness is the exact integral of the strain energy density of DeckConfig over
// the piecewise cubics and the transverse functions (Gauss quadrature of sufficient order); the
// response is zero on every support line; Solve() is K^-1 on the DOFs off the supports; with
// Legendre terms every operation is the one bridgemc 0.9 did (transverse_basis.hpp, 2), so a case
// that states them keeps its bits.
#pragma once

#include <Eigen/Dense>
#include <Eigen/SparseCholesky>
#include <array>
#include <utility>
#include <vector>

#include "bridgemc/deck_config.hpp"
#include "deck/beam_basis.hpp"
#include "deck/transverse_basis.hpp"

namespace bridgemc::internal {

// The static basis's transverse functions for a deck: Legendre when
// deck.basis.static_transverse_terms is stated, else cubic Hermite elements across
// (RitzBasis::StaticElements).
TransverseBasis StaticTransverse(const DeckConfig& deck);

class StaticBasis {
 public:
  StaticBasis(const DeckConfig& deck, const BeamBasis& mesh, TransverseBasis across);

  int x_dofs() const { return x_dofs_; }
  int terms() const { return terms_; }
  int size() const { return x_dofs_ * terms_; }
  int Index(int d, int k) const { return d * terms_ + k; }
  const TransverseBasis& transverse() const { return transverse_; }
  const BeamBasis& mesh() const { return mesh_; }

  // Functionals (sagging-positive moments with w upward: M_x = D_x w_xx + nu_xy D_y w_yy,
  // M_y = D_y w_yy + nu_xy D_y w_xx; at a node the mean of its two elements' curvatures).
  Eigen::VectorXd Value(double x, double y) const;
  Eigen::VectorXd Moment(double x, double y, bool along_x) const;
  // Integral of M_x over [y0, y1] at x, from the curvatures (any x).
  Eigen::VectorXd StripMomentDirect(double x, double y0, double y1) const;
  // The end force of element e conjugate to its local shape `local` (0..3: w_a, w'_a, w_b, w'_b)
  // with transverse weight psi (Legendre coefficients): a_e(w, N_local psi), and its mass
  // counterpart m integral over the element of w N_local psi.
  Eigen::VectorXd EndForce(int element, int local, const Eigen::VectorXd& psi) const;
  Eigen::VectorXd EndMass(int element, int local, const Eigen::VectorXd& psi) const;
  // Transverse coefficients of the indicator of [y0, y1]: its L2 projection onto the terms
  // (exactly 1 over the whole width in either kind of basis).
  Eigen::VectorXd StripWeights(double y0, double y1) const;
  // sum_k psi_k Y_k(y); or with the terms already evaluated at y (Y: TransverseBasis::Evaluate's).
  double Transverse(const Eigen::VectorXd& psi, double y) const;
  double Transverse(const Eigen::VectorXd& psi, const double* Y) const;

  // M X for the consistent mass matrix M (rho h N_a N_b over the elements times the orthonormal
  // transverse terms), X size x any.
  Eigen::MatrixXd MassTimes(const Eigen::MatrixXd& X) const;
  // u = K^-1 f on the DOFs off the supports (f's entries on support DOFs are ignored, u's are 0).
  Eigen::MatrixXd Solve(const Eigen::MatrixXd& f) const;
  // Z = D^-1/2 L^-1 P f for K = P^T L D L^T P: f_a^T K^-1 f_b = Z_a^T Z_b, at half a solve's cost.
  Eigen::MatrixXd HalfSolve(const Eigen::MatrixXd& f) const;

 private:
  // Integrals over element e of N_a^(p) N_b^(q): E22 (p = q = 2), E00, E20 (p = 2, q = 0), E11.
  struct Element {
    double h;
    std::array<std::array<double, 4>, 4> E22, E00, E20, E11;
  };
  // The value Gram matrix times transverse coefficients (psi itself for Legendre).
  Eigen::VectorXd ValueGramTimes(const Eigen::VectorXd& psi) const;
  // Ke((a, k), (b, l)) of element e.
  double Stiffness(const Element& e, int a, int k, int b, int l) const;

  const BeamBasis& mesh_;
  TransverseBasis transverse_;
  int x_dofs_ = 0, terms_ = 0;
  double Dx_, Dy_, nuDy_, Dxy_, m_;
  std::vector<Element> elements_;
  std::vector<int> free_;  // global index -> free index, or -1 on a support
  int free_count_ = 0;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> chol_;
};

}  // namespace bridgemc::internal

// Transverse bases of the deck: functions of y on [0, b] that multiply the along-x shapes.
//
// Two kinds, one interface:
//  1. Legendre polynomials, orthonormal on [0, b] (the Ritz basis of the modes, and the static
//     basis when `deck.basis.static_transverse_terms` is stated). Polynomials converge spectrally
//     for the smooth transverse shapes of a plate strip's modes, and their Gram matrices are exact
//     with Gauss-Legendre quadrature of (count + 1) points. They do not converge for a wheel's
//     local field: a moment per width 0.9 m beside a point load is 12.6 % off with 20 terms and
//     -5.6 % with 40 (the series rings about the load's kink).
//  2. Cubic Hermite elements across (the static basis by default, static_basis.hpp): n equal
//     elements, at node j = 0..n a value function (index 2j) and a slope function (2j + 1), C1
//     like the plate's deflection; the moment field beside a load converges as h^2 wherever the
//     load stands. Gram matrices exact by five Gauss points per element.
//
// Invariants (cited as transverse_basis.hpp, n):
//  1. The long edges are free: no function carries a boundary condition; the rigid translation
//     and rotation of a cross-section lie in every basis (P_0, P_1; the elements' sum of value
//     functions and y times it).
//  2. For Legendre, value_gram() is exactly the identity and couples(k) lists every l, so a
//     static basis built from it does the same floating-point operations as before the elements
//     existed (its results are bit-identical).
//  3. Where d2 jumps (an element node), Evaluate gives the mean of the two sides, as the
//     along-x mesh does for curvatures at its nodes.
#pragma once

#include <Eigen/Dense>
#include <vector>

#include "deck/line_mesh.hpp"

namespace bridgemc::internal {

class TransverseBasis {
 public:
  // Legendre polynomials: `count` of them (degree < count).
  TransverseBasis(double width, int count);
  // Cubic Hermite elements: `elements` equal elements, 2 (elements + 1) functions.
  static TransverseBasis Elements(double width, int elements);

  bool legendre() const { return elements_ == 0; }
  int elements() const { return elements_; }
  int count() const { return count_; }
  double width() const { return width_; }

  // Values, d/dy and d2/dy2 of every basis function at y (0 <= y <= b; invariant 3).
  void Evaluate(double y, double* value, double* d1, double* d2) const;

  // Exact integrals over [0, b]: Y_k Y_l (identity for Legendre), Y_k'' Y_l'', Y_k'' Y_l,
  // Y_k' Y_l'.
  const Eigen::MatrixXd& value_gram() const { return b0_; }
  const Eigen::MatrixXd& curvature_gram() const { return b2_; }
  const Eigen::MatrixXd& curvature_value() const { return b20_; }
  const Eigen::MatrixXd& slope_gram() const { return b11_; }
  // The l whose function overlaps function k's support (every l for Legendre; invariant 2).
  const std::vector<int>& couples(int k) const { return couples_[k]; }

  // Integral of every function over [y0, y1] (clipped to [0, b]; zero when y1 <= y0).
  Eigen::VectorXd Integrals(double y0, double y1) const;
  // The coefficients of the L2 projection of a function whose Integrals against the basis are
  // `integrals`: value_gram^-1 integrals (for Legendre, integrals themselves).
  Eigen::VectorXd Project(const Eigen::VectorXd& integrals) const;
  // Coefficients (count x other.count) of `other`'s Legendre functions in this basis: the
  // embedding for Legendre (exact: the first min(count, other.count) terms), the Hermite
  // interpolant for elements (nodal values and slopes; error O(h^4) in value).
  Eigen::MatrixXd Represent(const TransverseBasis& other) const;

 private:
  TransverseBasis() = default;
  void EvaluateLegendre(double y, double* value, double* d1, double* d2) const;
  void EvaluateElements(double y, double* value, double* d1, double* d2) const;
  // The Gram matrices by quadrature: Gauss points (y, weight).
  void Integrate(const std::vector<std::pair<double, double>>& points);

  double width_ = 0;
  int count_ = 0;
  int elements_ = 0;  // 0: Legendre
  LineMesh mesh_;     // the elements across (one span of `elements_`, Hermite shapes)
  Eigen::MatrixXd b0_, b2_, b20_, b11_;
  Eigen::LLT<Eigen::MatrixXd> b0_factor_;  // elements only
  std::vector<std::vector<int>> couples_;
};

// Gauss-Legendre nodes and weights on [-1, 1].
void GaussLegendre(int n, Eigen::VectorXd* nodes, Eigen::VectorXd* weights);

}  // namespace bridgemc::internal

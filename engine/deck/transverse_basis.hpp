// Transverse basis of the deck: Legendre polynomials across the width, orthonormal on [0, b].
//
// The long edges are free, so the basis carries no boundary condition: P_0 and P_1 are the rigid
// translation and rotation of a cross-section, the rest bend it. Polynomials converge spectrally
// for the smooth transverse shapes of a plate strip, and their Gram matrices are exact with
// Gauss-Legendre quadrature of (count + 1) points.
#pragma once

#include <Eigen/Dense>

namespace bridgemc::internal {

class TransverseBasis {
 public:
  TransverseBasis(double width, int count);

  int count() const { return count_; }
  double width() const { return width_; }

  // Values, d/dy and d2/dy2 of every basis function at y (0 <= y <= b).
  void Evaluate(double y, double* value, double* d1, double* d2) const;

  // Exact integrals over [0, b]: Y_k Y_l (identity), Y_k'' Y_l'', Y_k'' Y_l, Y_k' Y_l'.
  const Eigen::MatrixXd& curvature_gram() const { return b2_; }
  const Eigen::MatrixXd& curvature_value() const { return b20_; }
  const Eigen::MatrixXd& slope_gram() const { return b11_; }

 private:
  double width_;
  int count_;
  Eigen::MatrixXd b2_, b20_, b11_;
};

// Gauss-Legendre nodes and weights on [-1, 1].
void GaussLegendre(int n, Eigen::VectorXd* nodes, Eigen::VectorXd* weights);

}  // namespace bridgemc::internal

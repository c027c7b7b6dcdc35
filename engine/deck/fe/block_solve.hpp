// K^-1 B for many right-hand sides at once with the factors of Eigen's SimplicialLDLT
// (K = P^T L D L^T P): the residual pairs of a finite-element deck solve a unit force at every
// node column of every wheel line, hundreds of solves on tens of thousands of unknowns. Eigen's own
// solve traverses L once per right-hand side; this traverses it once per block of right-hand
// sides held row by row, so each nonzero of L does a block's multiply-adds from one load (about
// four times faster on the paper deck). The order of operations is fixed: the same bits on every
// run and CPU (deck.hpp, invariant 4).
#pragma once

#include <Eigen/Dense>
#include <Eigen/SparseCholesky>

namespace bridgemc::internal {

// X = K^-1 B, B n x any.
inline Eigen::MatrixXd BlockSolve(const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>>& f,
                                  const Eigen::MatrixXd& B) {
  using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  const Eigen::SparseMatrix<double>& L = f.matrixL().nestedExpression();  // strictly lower, CSC
  const Eigen::VectorXd& D = f.vectorD();
  const Eigen::Index n = B.rows(), r = B.cols();
  RowMajor Y = f.permutationP() * B;
  double* y = Y.data();
  // Forward: L z = y (unit lower), column by column.
  for (Eigen::Index j = 0; j < n; ++j) {
    const double* yj = y + j * r;
    for (Eigen::SparseMatrix<double>::InnerIterator it(L, j); it; ++it) {
      double* yi = y + it.row() * r;
      const double l = it.value();
      for (Eigen::Index c = 0; c < r; ++c) yi[c] -= l * yj[c];
    }
  }
  for (Eigen::Index j = 0; j < n; ++j) {
    const double inv = 1 / D(j);
    for (Eigen::Index c = 0; c < r; ++c) y[j * r + c] *= inv;
  }
  // Backward: L^T x = z.
  for (Eigen::Index j = n - 1; j >= 0; --j) {
    double* yj = y + j * r;
    for (Eigen::SparseMatrix<double>::InnerIterator it(L, j); it; ++it) {
      const double* yi = y + it.row() * r;
      const double l = it.value();
      for (Eigen::Index c = 0; c < r; ++c) yj[c] -= l * yi[c];
    }
  }
  return f.permutationPinv() * Eigen::MatrixXd(Y);
}

}  // namespace bridgemc::internal

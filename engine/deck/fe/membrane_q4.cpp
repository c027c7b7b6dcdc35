#include "deck/fe/membrane_q4.hpp"

#include <cmath>

#include "deck/fe/mitc4.hpp"

namespace bridgemc::internal {

void MembraneMatrices(const double x[4], const double y[4], double E, double nu, double thickness,
                      double density, MembraneMatrix* K, MembraneMatrix* M) {
  K->setZero();
  M->setZero();
  Eigen::Matrix3d D;
  D << 1, nu, 0, nu, 1, 0, 0, 0, (1 - nu) / 2;
  D *= E * thickness / (1 - nu * nu);
  const double g = 1 / std::sqrt(3.0);
  for (int gr = 0; gr < 2; ++gr) {
    for (int gs = 0; gs < 2; ++gs) {
      double N[4], dNr[4], dNs[4];
      Mitc4Shape(gr ? g : -g, gs ? g : -g, N, dNr, dNs);
      const Eigen::Matrix2d J = Mitc4Jacobian(x, y, dNr, dNs);
      const Eigen::Matrix2d Ji = J.inverse();
      Eigen::Matrix<double, 3, 8> B = Eigen::Matrix<double, 3, 8>::Zero();
      for (int a = 0; a < 4; ++a) {
        const double dx = Ji(0, 0) * dNr[a] + Ji(0, 1) * dNs[a];
        const double dy = Ji(1, 0) * dNr[a] + Ji(1, 1) * dNs[a];
        B(0, 2 * a) = dx;
        B(1, 2 * a + 1) = dy;
        B(2, 2 * a) = dy;
        B(2, 2 * a + 1) = dx;
      }
      const double w = J.determinant();
      *K += w * B.transpose() * D * B;
      for (int a = 0; a < 4; ++a)
        for (int b = 0; b < 4; ++b) {
          const double m = w * density * thickness * N[a] * N[b];
          (*M)(2 * a, 2 * b) += m;
          (*M)(2 * a + 1, 2 * b + 1) += m;
        }
    }
  }
}

}  // namespace bridgemc::internal

#include "deck/fe/mitc4.hpp"

#include <cmath>

namespace bridgemc::internal {

namespace {

constexpr double kR[4] = {-1, 1, 1, -1}, kS[4] = {-1, -1, 1, 1};

// The row of the covariant shear strain along r (along = 0) or s (1) at (r, s).
Eigen::Matrix<double, 1, 12> CovariantShear(const double x[4], const double y[4], double r,
                                            double s, int along) {
  double N[4], dNr[4], dNs[4];
  Mitc4Shape(r, s, N, dNr, dNs);
  const double* d = along == 0 ? dNr : dNs;
  double xr = 0, yr = 0;
  for (int a = 0; a < 4; ++a) xr += d[a] * x[a], yr += d[a] * y[a];
  Eigen::Matrix<double, 1, 12> row;
  for (int a = 0; a < 4; ++a) {
    row(3 * a) = d[a];
    row(3 * a + 1) = -N[a] * xr;
    row(3 * a + 2) = -N[a] * yr;
  }
  return row;
}

}  // namespace

Eigen::Matrix2d Mitc4Jacobian(const double x[4], const double y[4], const double dNr[4],
                              const double dNs[4]) {
  Eigen::Matrix2d J = Eigen::Matrix2d::Zero();
  for (int a = 0; a < 4; ++a) {
    J(0, 0) += dNr[a] * x[a], J(0, 1) += dNr[a] * y[a];
    J(1, 0) += dNs[a] * x[a], J(1, 1) += dNs[a] * y[a];
  }
  return J;
}

void Mitc4Shape(double r, double s, double N[4], double dNr[4], double dNs[4]) {
  for (int a = 0; a < 4; ++a) {
    N[a] = 0.25 * (1 + kR[a] * r) * (1 + kS[a] * s);
    dNr[a] = 0.25 * kR[a] * (1 + kS[a] * s);
    dNs[a] = 0.25 * kS[a] * (1 + kR[a] * r);
  }
}

PlateSection IsotropicSlab(double E, double nu, double thickness, double density,
                           double shear_factor) {
  PlateSection p;
  const double D = E * thickness * thickness * thickness / (12 * (1 - nu * nu));
  p.Db << D, nu * D, 0, nu * D, D, 0, 0, 0, D * (1 - nu) / 2;
  const double G = E / (2 * (1 + nu));
  p.Ds = shear_factor * G * thickness * Eigen::Matrix2d::Identity();
  p.mass = density * thickness;
  p.rotary = density * thickness * thickness * thickness / 12;
  return p;
}

void Mitc4Matrices(const double x[4], const double y[4], const PlateSection& section,
                   Eigen::Matrix<double, 12, 12>* K, Eigen::Matrix<double, 12, 12>* M) {
  K->setZero();
  M->setZero();
  // The tying points' covariant shear rows: e_r at A (0, 1) and C (0, -1), e_s at D (1, 0) and
  // B (-1, 0).
  const Eigen::Matrix<double, 1, 12> eA = CovariantShear(x, y, 0, 1, 0);
  const Eigen::Matrix<double, 1, 12> eC = CovariantShear(x, y, 0, -1, 0);
  const Eigen::Matrix<double, 1, 12> eD = CovariantShear(x, y, 1, 0, 1);
  const Eigen::Matrix<double, 1, 12> eB = CovariantShear(x, y, -1, 0, 1);
  const double g = 1 / std::sqrt(3.0);
  for (int gr = 0; gr < 2; ++gr) {
    for (int gs = 0; gs < 2; ++gs) {
      const double r = gr ? g : -g, s = gs ? g : -g;
      double N[4], dNr[4], dNs[4];
      Mitc4Shape(r, s, N, dNr, dNs);
      const Eigen::Matrix2d J = Mitc4Jacobian(x, y, dNr, dNs);
      const Eigen::Matrix2d Jinv = J.inverse();
      // Bending: the rotations' Cartesian derivatives.
      Eigen::Matrix<double, 3, 12> Bb = Eigen::Matrix<double, 3, 12>::Zero();
      for (int a = 0; a < 4; ++a) {
        const double dx = Jinv(0, 0) * dNr[a] + Jinv(0, 1) * dNs[a];
        const double dy = Jinv(1, 0) * dNr[a] + Jinv(1, 1) * dNs[a];
        Bb(0, 3 * a + 1) = dx;
        Bb(1, 3 * a + 2) = dy;
        Bb(2, 3 * a + 1) = dy;
        Bb(2, 3 * a + 2) = dx;
      }
      // Shear: the covariant strains interpolated from the tying points, then g = J^-1 e.
      Eigen::Matrix<double, 2, 12> E;
      E.row(0) = 0.5 * (1 + s) * eA + 0.5 * (1 - s) * eC;
      E.row(1) = 0.5 * (1 + r) * eD + 0.5 * (1 - r) * eB;
      const Eigen::Matrix<double, 2, 12> Bs = Jinv * E;
      const double w = J.determinant();  // Gauss weights 1 x 1
      *K += w * (Bb.transpose() * section.Db * Bb + Bs.transpose() * section.Ds * Bs);
      for (int a = 0; a < 4; ++a) {
        for (int b = 0; b < 4; ++b) {
          const double nn = w * N[a] * N[b];
          (*M)(3 * a, 3 * b) += section.mass * nn;
          (*M)(3 * a + 1, 3 * b + 1) += section.rotary * nn;
          (*M)(3 * a + 2, 3 * b + 2) += section.rotary * nn;
        }
      }
    }
  }
}

}  // namespace bridgemc::internal

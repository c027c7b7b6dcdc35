// The slab's element: a four-node Reissner-Mindlin plate with the MITC4 shear interpolation
// (Bathe and Dvorkin 1985), so that it bends without shear locking as the slab gets thin and keeps
// the transverse shear deformation of a thick one.
//
// Per node three DOFs, in this order: w (deflection, upward), bx and by (the rotations of the
// normal, as slopes: bx -> dw/dx as the shear strain vanishes). Strains: curvatures
// k = (bx,x, by,y, bx,y + by,x), transverse shear g = (w,x - bx, w,y - by). Energy density
// 1/2 k^T Db k + 1/2 g^T Ds g; kinetic 1/2 (rho h w'^2 + rho h^3/12 (bx'^2 + by'^2)).
//
// MITC4: the covariant shear strains e_r = w,r - b . x,r and e_s = w,s - b . x,s are taken at the
// midpoints of the element's edges (e_r at (0, +-1), e_s at (+-1, 0)) and interpolated linearly
// between them; g = J^-1 (e_r, e_s). Bending and shear are integrated by 2 x 2 Gauss points, the
// mass too (exact for a parallelogram's consistent mass).
#pragma once

#include <Eigen/Dense>

namespace bridgemc::internal {

struct PlateSection {
  Eigen::Matrix3d Db;  // bending rigidities (N m): M = Db k
  Eigen::Matrix2d Ds;  // transverse shear rigidities (N/m): Q = Ds g
  double mass = 0;     // rho h (kg/m^2)
  double rotary = 0;   // rho h^3 / 12 (kg)
};

// An isotropic slab: Db = D [[1, nu, 0], [nu, 1, 0], [0, 0, (1 - nu) / 2]], D = E h^3 / 12 (1 -
// nu^2), Ds = kappa G h I, G = E / 2 (1 + nu).
PlateSection IsotropicSlab(double E, double nu, double thickness, double density,
                           double shear_factor);

// Element stiffness and mass (12 x 12, node by node) of the quadrilateral with corners
// (x[a], y[a]), a = 0..3 counter-clockwise.
void Mitc4Matrices(const double x[4], const double y[4], const PlateSection& section,
                   Eigen::Matrix<double, 12, 12>* K, Eigen::Matrix<double, 12, 12>* M);

// Bilinear shape functions at (r, s) and their r, s derivatives.
void Mitc4Shape(double r, double s, double N[4], double dNr[4], double dNs[4]);
// The Jacobian [[x,r, y,r], [x,s, y,s]] of the corners (x[a], y[a]) for the shape derivatives
// dNr, dNs at a point.
Eigen::Matrix2d Mitc4Jacobian(const double x[4], const double y[4], const double dNr[4],
                              const double dNs[4]);

}  // namespace bridgemc::internal

// The slab's membrane on a girder deck: a four-node bilinear plane-stress element (u, v per node,
// the mid-plane's displacements along x and y), 2 x 2 Gauss points for stiffness and consistent
// mass. A flat slab's membrane and bending do not interact (its mid-plane is the reference); a
// girder's offset couples them (girder_beam.hpp), which is what makes the slab the girders'
// compression flange, with its shear lag.
#pragma once

#include <Eigen/Dense>

namespace bridgemc::internal {

using MembraneMatrix = Eigen::Matrix<double, 8, 8>;

// Stiffness and mass (node by node: u, v) of the quadrilateral with corners (x[a], y[a]),
// counter-clockwise, of an isotropic slab (E, nu, thickness, density).
void MembraneMatrices(const double x[4], const double y[4], double E, double nu, double thickness,
                      double density, MembraneMatrix* K, MembraneMatrix* M);

}  // namespace bridgemc::internal

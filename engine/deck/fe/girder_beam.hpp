// A girder of the finite-element deck: a two-node Timoshenko beam along x on the slab's node row
// at its axis, its centroid `offset` below the slab's mid-plane and rigidly tied to the slab's
// nodes (plane sections of the composite girder stay plane: the girder acts compositely).
//
// DOFs per node, the finite-element deck's five in its order: w (up), bx, by (the rotations of
// the normal as slopes, mitc4.hpp), u, v (the mid-plane's in-plane displacements along x and y,
// membrane_q4.hpp). The centroid moves by u_c = u + e bx along x and v_c = v + e by across
// (e = offset: a fibre at height z moves by -z bx, -z by). Strains, linear shapes over the
// element:
//   axial      u_c'           EA
//   bending    bx'            EI (about the girder's own centroid)
//   shear      w' - bx        kGA (one Gauss point: the linear element's reduced integration,
//                             which keeps it from locking as MITC4 does the slab)
//   torsion    by'            GJ (St Venant)
// Kinetic energy: rho A (w'^2 + u_c'^2 + v_c'^2) + rho I bx'^2 + rho I_p by'^2, consistent
// (exact for the linear shapes); I_p the polar moment about the centroid (GirderSection::polar).
// The web's bending across (in plan) is not modelled: the slab's membrane, tied to the web, is
// stiffer across by orders of magnitude.
#pragma once

#include <Eigen/Dense>

#include "bridgemc/deck_config.hpp"

namespace bridgemc::internal {

using BeamMatrix = Eigen::Matrix<double, 10, 10>;

// Stiffness and mass (node 0 then node 1, five DOFs each) of a girder element of length L (m)
// with section s.
void GirderMatrices(double L, const GirderSection& s, BeamMatrix* K, BeamMatrix* M);

}  // namespace bridgemc::internal

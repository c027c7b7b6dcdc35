// Longitudinal basis of the deck: the mass-normalised modes of a continuous beam over the deck's
// spans (simply supported ends, rigid inner supports), discretised by cubic Hermite elements.
//
// Invariants:
//  - every span is cut into elements of equal length; nodes carry (w, dw/dx);
//  - w = 0 at every support node, so each mode vanishes exactly on the support lines;
//  - the modes are orthonormal under the exact integral of X_i X_j (consistent mass), and the
//    returned matrices are the exact integrals of the piecewise cubics, not approximations of them.
#pragma once

#include <Eigen/Dense>
#include <vector>

#include "deck/line_mesh.hpp"

namespace bridgemc::internal {

// The beam basis is a Hermite line mesh (line_mesh.hpp) with the beam's modes on it.
class BeamBasis : public LineMesh {
 public:
  // spans: span lengths (m); elements_per_span: elements in each span; count: modes kept.
  BeamBasis(const std::vector<double>& spans, int elements_per_span, int count);

  int count() const { return static_cast<int>(lambda_.size()); }

  // lambda_i = integral of X_i''^2 (= beta_i^4 for unit EI and unit mass per length).
  const Eigen::VectorXd& lambda() const { return lambda_; }
  // integral of X_i' X_j' over the beam.
  const Eigen::MatrixXd& slope_gram() const { return slope_gram_; }
  // Hermite nodal values: row 2n is w at node n, row 2n+1 is dw/dx at node n; one column per mode.
  const Eigen::MatrixXd& nodal() const { return nodal_; }

 private:
  Eigen::VectorXd lambda_;
  Eigen::MatrixXd slope_gram_;
  Eigen::MatrixXd nodal_;
};

}  // namespace bridgemc::internal

#include "deck/beam_basis.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "deck/fixed_blocking.hpp"

namespace bridgemc::internal {

BeamBasis::BeamBasis(const std::vector<double>& spans, int elements_per_span, int count)
    : LineMesh(spans, std::vector<int>(spans.size(), std::max(1, elements_per_span)),
               Shape::kHermite) {
  PinEigenBlocking();
  if (elements_per_span < 1 || count < 1) {
    throw std::invalid_argument("BeamBasis: empty spans or non-positive sizes");
  }
  const std::vector<double>& xs = node_x();
  const int nodes = static_cast<int>(xs.size());
  const int ndof = 2 * nodes;

  // Free DOFs: every slope, and the deflection of every node that is not a support.
  std::vector<bool> support(nodes, false);
  for (int n : support_nodes()) support[n] = true;
  std::vector<int> free_of(ndof, -1);
  int nfree = 0;
  for (int n = 0; n < nodes; ++n) {
    if (!support[n]) free_of[2 * n] = nfree++;
    free_of[2 * n + 1] = nfree++;
  }
  if (count > nfree) count = nfree;

  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(nfree, nfree);
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(nfree, nfree);
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(nfree, nfree);
  for (int e = 0; e + 1 < nodes; ++e) {
    const double h = xs[e + 1] - xs[e];
    const double h2 = h * h;
    // Exact element integrals of N''N'', N N and N'N' for unit EI and unit mass per length.
    const double ke[4][4] = {{12, 6 * h, -12, 6 * h},
                             {6 * h, 4 * h2, -6 * h, 2 * h2},
                             {-12, -6 * h, 12, -6 * h},
                             {6 * h, 2 * h2, -6 * h, 4 * h2}};
    const double me[4][4] = {{156, 22 * h, 54, -13 * h},
                             {22 * h, 4 * h2, 13 * h, -3 * h2},
                             {54, 13 * h, 156, -22 * h},
                             {-13 * h, -3 * h2, -22 * h, 4 * h2}};
    const double ge[4][4] = {{36, 3 * h, -36, 3 * h},
                             {3 * h, 4 * h2, -3 * h, -h2},
                             {-36, -3 * h, 36, -3 * h},
                             {3 * h, -h2, -3 * h, 4 * h2}};
    const int dof[4] = {2 * e, 2 * e + 1, 2 * e + 2, 2 * e + 3};
    for (int a = 0; a < 4; ++a) {
      const int fa = free_of[dof[a]];
      if (fa < 0) continue;
      for (int b = 0; b < 4; ++b) {
        const int fb = free_of[dof[b]];
        if (fb < 0) continue;
        K(fa, fb) += ke[a][b] / (h2 * h);
        M(fa, fb) += me[a][b] * h / 420.0;
        G(fa, fb) += ge[a][b] / (30.0 * h);
      }
    }
  }

  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> eig(K, M);
  if (eig.info() != Eigen::Success)
    throw std::runtime_error("BeamBasis: the eigenvalue solver did not converge");
  // M-orthonormal modes, each with its sign fixed so that its largest nodal deflection is
  // positive. The sign is fixed before anything is derived from V: every matrix below must
  // describe the same functions as nodal_.
  Eigen::MatrixXd V = eig.eigenvectors().leftCols(count);
  for (int i = 0; i < count; ++i) {
    double best = 0;
    for (int n = 0; n < nodes; ++n) {
      if (free_of[2 * n] < 0) continue;
      const double w = V(free_of[2 * n], i);
      // Antisymmetric modes of a symmetric deck have mirror nodes of equal |w|: take the first
      // one along x unless another is larger by more than rounding, so the sign is reproducible.
      if (std::abs(w) > std::abs(best) * (1 + 1e-6)) best = w;
    }
    if (best < 0) V.col(i) *= -1.0;
  }
  lambda_ = eig.eigenvalues().head(count);
  slope_gram_ = V.transpose() * G * V;
  nodal_ = Eigen::MatrixXd::Zero(ndof, count);
  for (int d = 0; d < ndof; ++d) {
    if (free_of[d] >= 0) nodal_.row(d) = V.row(free_of[d]);
  }
}

}  // namespace bridgemc::internal

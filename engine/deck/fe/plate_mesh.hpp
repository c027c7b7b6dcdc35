// The finite-element deck's slab mesh: a structured mesh of parallelogram quadrilaterals over a
// deck whose support lines are skewed by one angle, every support line a line of nodes.
//
// Geometry: the deck runs along x; its free long edges are y = 0 and y = width; support line k
// (k = 0 .. spans) passes through (X_k, 0) and makes the skew angle theta with the y axis, so
// that its points are (X_k + y tan theta, y), X_0 = 0 and X_k the sum of the first k spans (each
// span is measured along x, between its support lines at the same y).
//
// Invariants:
//  1. node (i, j) is at (u_i + y_j tan theta, y_j), u_i ascending along the deck and y_j
//     ascending across it, y_0 = 0 and the last = width (uniform, width j / ny, on a slab; on a
//     girder deck every row the deck requires is a node row, exactly: DeckConfig's
//     FiniteElementSlab::RequiredRows); its index is j (columns) + i;
//  2. every support line k is the node column i = support_column[k], exactly (no rounding of a
//     support's position to the mesh);
//  3. elements are counter-clockwise: (i, j), (i+1, j), (i+1, j+1), (i, j+1).
#pragma once

#include <cmath>
#include <vector>

namespace bridgemc::internal {

struct PlateMesh {
  double width = 0, tan_skew = 0;
  std::vector<double> u;            // per node column: its x at y = 0
  std::vector<double> y;            // per node row
  std::vector<int> support_column;  // per support line: its node column
  int columns() const { return static_cast<int>(u.size()); }
  int rows() const { return static_cast<int>(y.size()); }
  int nodes() const { return columns() * rows(); }
  int elements() const { return (columns() - 1) * (rows() - 1); }
  int Node(int i, int j) const { return j * columns() + i; }
  double X(int i, int j) const { return u[i] + y[j] * tan_skew; }
  // The skew's cosine and sine: a support line's direction is (sin, cos), its normal (cos, -sin).
  double cos_skew() const { return 1 / std::sqrt(1 + tan_skew * tan_skew); }
  double sin_skew() const { return tan_skew * cos_skew(); }
  // The element holding (x, y) and its local coordinates r, s in [-1, 1]; false outside the deck.
  bool Locate(double x, double yy, int* element, double* r, double* s) const;
  // The element's four nodes (invariant 3) and their coordinates.
  void ElementNodes(int e, int nodes[4]) const;
  void Corners(int e, double x[4], double y[4]) const;
  // The local coordinates r, s of (x, y) in element e (in [-1, 1] inside it): each element is a
  // parallelogram, so they are affine in (x - y tan(skew), y).
  void Local(int e, double x, double yy, double* r, double* s) const;
};

// `per_span[k]` elements along span k (of length spans[k]) and the node rows `rows` across.
PlateMesh MakePlateMesh(const std::vector<double>& spans, double width, double skew_deg,
                        const std::vector<int>& per_span, const std::vector<double>& rows);

}  // namespace bridgemc::internal

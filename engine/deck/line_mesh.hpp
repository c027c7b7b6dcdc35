// The element mesh along one line of the deck (y = const): where a point stands on it and the
// shape functions there. A crossing reads every deck's modes and residual flexibilities along its
// wheels' lines in this one form (mode_track.hpp, residual_coupling.hpp), whatever the deck.
//
// Invariants:
//  1. every span is cut into elements of equal length (a span's count of its own); the nodes are
//     numbered from x = 0 and a node stands on every support line;
//  2. a point's values are sum_a n[a] c[2 e + a] over its element e's four DOFs (w_a, w'_a, w_b,
//     w'_b): cubic Hermite shapes for the Ritz plate's beam basis, whose modes are Hermite cubics
//     along x; the linear shapes (1 - s, 0, s, 0) for a finite-element deck, whose bilinear
//     elements are linear along a line of constant y (the slope DOFs are then zero and unread);
//  3. the form is exact for the functions its deck puts on it (deck.hpp, invariant 2).
#pragma once

#include <utility>
#include <vector>

namespace bridgemc::internal {

// Where a point stands on the element mesh: its element and the shape values there (n multiply
// the element's (w_a, w'_a, w_b, w'_b), dn are their x-derivatives).
struct MeshPoint {
  int element = 0;
  double n[4] = {0, 0, 0, 0};
  double dn[4] = {0, 0, 0, 0};
};

// Cubic Hermite shape functions on an element of length h at local s in [0, 1]:
// n[0..3] multiply (w_a, w'_a, w_b, w'_b); dn are d/dx, ddn are d2/dx2.
struct HermiteShape {
  double n[4];
  double dn[4];
  double ddn[4];
  static HermiteShape At(double s, double h) {
    HermiteShape r;
    const double s2 = s * s, s3 = s2 * s, ih = 1 / h;
    r.n[0] = 1 - 3 * s2 + 2 * s3;
    r.n[1] = h * (s - 2 * s2 + s3);
    r.n[2] = 3 * s2 - 2 * s3;
    r.n[3] = h * (s3 - s2);
    r.dn[0] = (6 * s2 - 6 * s) * ih;
    r.dn[1] = 1 - 4 * s + 3 * s2;
    r.dn[2] = (6 * s - 6 * s2) * ih;
    r.dn[3] = 3 * s2 - 2 * s;
    r.ddn[0] = (12 * s - 6) * ih * ih;
    r.ddn[1] = (6 * s - 4) * ih;
    r.ddn[2] = (6 - 12 * s) * ih * ih;
    r.ddn[3] = (6 * s - 2) * ih;
    return r;
  }
};

class LineMesh {
 public:
  enum class Shape { kHermite, kLinear };  // invariant 2
  LineMesh() = default;
  // spans: span lengths (m); per_span[k]: elements in span k (invariant 1).
  LineMesh(const std::vector<double>& spans, const std::vector<int>& per_span, Shape shape);

  Shape shape() const { return shape_; }
  int node_count() const { return static_cast<int>(node_x_.size()); }
  int element_count() const { return node_count() - 1; }
  double length() const { return node_x_.back(); }
  const std::vector<double>& node_x() const { return node_x_; }
  double element_length(int element) const { return node_x_[element + 1] - node_x_[element]; }
  // The nodes on the support lines, from x = 0 to x = L (n spans: n + 1 supports).
  const std::vector<int>& support_nodes() const { return support_nodes_; }
  // The node at x if x is one (within 1e-9 of the deck's length), else -1.
  int NodeAt(double x) const;

  // Element containing x (clamped to the mesh) and the local coordinate s in [0, 1].
  void Locate(double x, int* element, double* s) const {
    // Spans are few: a linear scan beats a binary search and inlines into the time loop.
    int sp = 0;
    const int spans = static_cast<int>(span_start_.size());
    while (sp + 1 < spans && x >= span_start_[sp + 1]) ++sp;
    const double u = (x - span_start_[sp]) * span_inv_h_[sp];
    int local = u > 0 ? static_cast<int>(u) : 0;
    const int last = span_elements_[sp] - 1;
    if (local > last) local = last;
    *element = span_first_element_[sp] + local;
    const double f = u - local;
    *s = f < 0 ? 0.0 : (f > 1 ? 1.0 : f);
  }
  inline MeshPoint At(double x) const;
  // The element(s) and local coordinates s of x: at a node (NodeAt) the elements it joins (s = 1
  // in the one ending there, 0 in the one starting there), whose curvatures jump there and are
  // averaged by their users; else the one element holding x.
  std::vector<std::pair<int, double>> ElementsAt(double x) const;

 private:
  Shape shape_ = Shape::kHermite;
  std::vector<double> node_x_;
  std::vector<int> support_nodes_;
  std::vector<double> span_start_;
  std::vector<int> span_first_element_;
  std::vector<double> span_inv_h_;
  std::vector<int> span_elements_;
};

inline MeshPoint LineMesh::At(double x) const {
  MeshPoint p;
  double s;
  Locate(x, &p.element, &s);
  const double h = element_length(p.element);
  if (shape_ == Shape::kLinear) {
    p.n[0] = 1 - s, p.n[2] = s;
    p.dn[0] = -1 / h, p.dn[2] = 1 / h;
    return p;
  }
  const HermiteShape hs = HermiteShape::At(s, h);
  for (int a = 0; a < 4; ++a) p.n[a] = hs.n[a], p.dn[a] = hs.dn[a];
  return p;
}

}  // namespace bridgemc::internal

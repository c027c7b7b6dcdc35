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

namespace bridgemc::internal {

// Where a point stands on the element mesh: its element and the Hermite shape values there
// (n multiply the element's (w_a, w'_a, w_b, w'_b), dn are their x-derivatives).
struct MeshPoint {
  int element = 0;
  double n[4] = {0, 0, 0, 0};
  double dn[4] = {0, 0, 0, 0};
};

class BeamBasis {
 public:
  // spans: span lengths (m); elements_per_span: elements in each span; count: modes kept.
  BeamBasis(const std::vector<double>& spans, int elements_per_span, int count);

  int count() const { return static_cast<int>(lambda_.size()); }
  int node_count() const { return static_cast<int>(node_x_.size()); }
  double length() const { return node_x_.back(); }

  // lambda_i = integral of X_i''^2 (= beta_i^4 for unit EI and unit mass per length).
  const Eigen::VectorXd& lambda() const { return lambda_; }
  // integral of X_i' X_j' over the beam.
  const Eigen::MatrixXd& slope_gram() const { return slope_gram_; }
  // Hermite nodal values: row 2n is w at node n, row 2n+1 is dw/dx at node n; one column per mode.
  const Eigen::MatrixXd& nodal() const { return nodal_; }
  const std::vector<double>& node_x() const { return node_x_; }
  int element_count() const { return node_count() - 1; }
  // The nodes on the support lines, from x = 0 to x = L (n spans: n + 1 supports).
  const std::vector<int>& support_nodes() const { return support_nodes_; }
  // The node at x if x is one (within 1e-9 of the deck's length), else -1.
  int NodeAt(double x) const;

  // Element containing x (clamped to the beam) and the local coordinate s in [0, 1].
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
  double element_length(int element) const { return node_x_[element + 1] - node_x_[element]; }
  inline MeshPoint At(double x) const;

 private:
  std::vector<double> node_x_;
  std::vector<int> support_nodes_;
  std::vector<double> span_start_;
  std::vector<int> span_first_element_;
  std::vector<double> span_h_, span_inv_h_;
  std::vector<int> span_elements_;
  Eigen::VectorXd lambda_;
  Eigen::MatrixXd slope_gram_;
  Eigen::MatrixXd nodal_;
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

inline MeshPoint BeamBasis::At(double x) const {
  MeshPoint p;
  double s;
  Locate(x, &p.element, &s);
  const HermiteShape h = HermiteShape::At(s, element_length(p.element));
  for (int a = 0; a < 4; ++a) p.n[a] = h.n[a], p.dn[a] = h.dn[a];
  return p;
}

}  // namespace bridgemc::internal

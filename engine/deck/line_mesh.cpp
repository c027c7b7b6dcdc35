#include "deck/line_mesh.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace bridgemc::internal {

LineMesh::LineMesh(const std::vector<double>& spans, const std::vector<int>& per_span, Shape shape)
    : shape_(shape) {
  if (spans.empty() || per_span.size() != spans.size())
    throw std::invalid_argument("LineMesh: no spans, or not one element count per span");
  double x0 = 0;
  node_x_.push_back(0.0);
  support_nodes_.push_back(0);
  for (std::size_t k = 0; k < spans.size(); ++k) {
    const int n = per_span[k];
    if (n < 1) throw std::invalid_argument("LineMesh: a span without elements");
    span_start_.push_back(x0);
    span_first_element_.push_back(static_cast<int>(node_x_.size()) - 1);
    const double h = spans[k] / n;
    span_inv_h_.push_back(1 / h);
    span_elements_.push_back(n);
    for (int e = 1; e <= n; ++e) node_x_.push_back(x0 + e * h);
    x0 += spans[k];
    node_x_.back() = x0;  // the support line itself, exactly
    support_nodes_.push_back(static_cast<int>(node_x_.size()) - 1);
  }
}

std::vector<std::pair<int, double>> LineMesh::ElementsAt(double x) const {
  std::vector<std::pair<int, double>> at;
  const int node = NodeAt(x);
  if (node >= 0) {
    if (node > 0) at.emplace_back(node - 1, 1.0);
    if (node < element_count()) at.emplace_back(node, 0.0);
  } else {
    int e;
    double s;
    Locate(x, &e, &s);
    at.emplace_back(e, s);
  }
  return at;
}

int LineMesh::NodeAt(double x) const {
  const auto it = std::lower_bound(node_x_.begin(), node_x_.end(), x);
  const double tol = 1e-9 * length();
  for (auto c : {it, it == node_x_.begin() ? it : it - 1}) {
    if (c != node_x_.end() && std::abs(*c - x) <= tol) return static_cast<int>(c - node_x_.begin());
  }
  return -1;
}

}  // namespace bridgemc::internal

#include "deck/fe/plate_mesh.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace bridgemc::internal {

PlateMesh MakePlateMesh(const std::vector<double>& spans, double width, double skew_deg,
                        const std::vector<int>& per_span, const std::vector<double>& rows) {
  PlateMesh m;
  m.width = width;
  m.tan_skew = std::tan(skew_deg * std::numbers::pi / 180.0);
  double start = 0;
  m.u.push_back(0.0);
  m.support_column.push_back(0);
  for (std::size_t k = 0; k < spans.size(); ++k) {
    const int n = per_span[k];
    for (int i = 1; i < n; ++i) m.u.push_back(start + spans[k] * i / n);
    start += spans[k];
    m.u.push_back(start);  // the support line itself, exactly (invariant 2)
    m.support_column.push_back(static_cast<int>(m.u.size()) - 1);
  }
  m.y = rows;
  return m;
}

void PlateMesh::ElementNodes(int e, int nodes[4]) const {
  const int per_row = columns() - 1;
  const int i = e % per_row, j = e / per_row;
  nodes[0] = Node(i, j), nodes[1] = Node(i + 1, j);
  nodes[2] = Node(i + 1, j + 1), nodes[3] = Node(i, j + 1);
}

bool PlateMesh::Locate(double x, double yy, int* element, double* r, double* s) const {
  if (!(yy >= 0 && yy <= width)) return false;
  const double uu = x - yy * tan_skew;  // the point's column coordinate: x at y = 0
  if (!(uu >= u.front() && uu <= u.back())) return false;
  const int i = std::clamp(
      static_cast<int>(std::upper_bound(u.begin(), u.end(), uu) - u.begin()) - 1, 0, columns() - 2);
  const int j = std::clamp(
      static_cast<int>(std::upper_bound(y.begin(), y.end(), yy) - y.begin()) - 1, 0, rows() - 2);
  *element = j * (columns() - 1) + i;
  Local(*element, x, yy, r, s);
  return true;
}

void PlateMesh::Corners(int e, double x[4], double yy[4]) const {
  int nodes[4];
  ElementNodes(e, nodes);
  for (int a = 0; a < 4; ++a) {
    const int i = nodes[a] % columns(), j = nodes[a] / columns();
    x[a] = X(i, j), yy[a] = y[j];
  }
}

void PlateMesh::Local(int e, double x, double yy, double* r, double* s) const {
  const int per_row = columns() - 1, i = e % per_row, j = e / per_row;
  const double uu = x - yy * tan_skew;
  *r = 2 * (uu - u[i]) / (u[i + 1] - u[i]) - 1;
  *s = 2 * (yy - y[j]) / (y[j + 1] - y[j]) - 1;
}

}  // namespace bridgemc::internal

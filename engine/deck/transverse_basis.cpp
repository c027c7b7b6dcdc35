#include "deck/transverse_basis.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "deck/fixed_blocking.hpp"
#include "deck/line_mesh.hpp"

namespace bridgemc::internal {

void GaussLegendre(int n, Eigen::VectorXd* nodes, Eigen::VectorXd* weights) {
  nodes->resize(n);
  weights->resize(n);
  for (int i = 0; i < n; ++i) {
    double x = std::cos(std::numbers::pi * (i + 0.75) / (n + 0.5));
    double dp = 1;
    for (int it = 0; it < 100; ++it) {
      // Newton on P_n(x), with P_{n-1} kept for the derivative.
      double p0 = 1, p1 = x;
      for (int k = 2; k <= n; ++k) {
        const double p2 = ((2 * k - 1) * x * p1 - (k - 1) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      dp = n * (x * p1 - p0) / (x * x - 1);
      const double dx = p1 / dp;
      x -= dx;
      if (std::abs(dx) < 1e-15) break;
    }
    (*weights)(i) = 2 / ((1 - x * x) * dp * dp);
    (*nodes)(i) = x;
  }
}

TransverseBasis::TransverseBasis(double width, int count) : width_(width), count_(count) {
  PinEigenBlocking();
  if (width <= 0 || count < 1) throw std::invalid_argument("TransverseBasis: bad arguments");
  Eigen::VectorXd eta, w;
  GaussLegendre(count + 1, &eta, &w);
  std::vector<std::pair<double, double>> points;
  for (int q = 0; q < eta.size(); ++q)
    points.emplace_back(0.5 * width * (1 + eta(q)), 0.5 * width * w(q));
  Integrate(points);
  b0_ = Eigen::MatrixXd::Identity(count, count);  // invariant 2
  couples_.assign(count, {});
  for (int k = 0; k < count; ++k)
    for (int l = 0; l < count; ++l) couples_[k].push_back(l);
}

TransverseBasis TransverseBasis::Elements(double width, int elements) {
  PinEigenBlocking();
  if (width <= 0 || elements < 1) throw std::invalid_argument("TransverseBasis: bad arguments");
  TransverseBasis t;
  t.width_ = width;
  t.elements_ = elements;
  t.count_ = 2 * (elements + 1);
  t.mesh_ = LineMesh({width}, {elements}, LineMesh::Shape::kHermite);
  Eigen::VectorXd eta, w;
  GaussLegendre(5, &eta, &w);  // exact for the degree-6 products of two cubics
  std::vector<std::pair<double, double>> points;
  for (int e = 0; e < elements; ++e) {
    const double y0 = t.mesh_.node_x()[e], h = t.mesh_.element_length(e);
    for (int q = 0; q < eta.size(); ++q)
      points.emplace_back(y0 + 0.5 * h * (1 + eta(q)), 0.5 * h * w(q));
  }
  t.Integrate(points);
  t.b0_factor_.compute(t.b0_);
  t.couples_.assign(t.count_, {});
  for (int k = 0; k < t.count_; ++k)
    for (int l = 0; l < t.count_; ++l)
      if (std::abs(k / 2 - l / 2) <= 1) t.couples_[k].push_back(l);
  return t;
}

void TransverseBasis::Integrate(const std::vector<std::pair<double, double>>& points) {
  const int count = count_;
  const bool value = !legendre();
  b0_ = Eigen::MatrixXd::Zero(count, count);
  b2_ = Eigen::MatrixXd::Zero(count, count);
  b20_ = Eigen::MatrixXd::Zero(count, count);
  b11_ = Eigen::MatrixXd::Zero(count, count);
  std::vector<double> v(count), d1(count), d2(count);
  for (const auto& [y, wq] : points) {
    Evaluate(y, v.data(), d1.data(), d2.data());
    for (int k = 0; k < count; ++k) {
      for (int l = 0; l < count; ++l) {
        if (value) b0_(k, l) += wq * v[k] * v[l];
        b2_(k, l) += wq * d2[k] * d2[l];
        b20_(k, l) += wq * d2[k] * v[l];
        b11_(k, l) += wq * d1[k] * d1[l];
      }
    }
  }
}

Eigen::VectorXd TransverseBasis::Integrals(double y0, double y1) const {
  Eigen::VectorXd psi = Eigen::VectorXd::Zero(count_);
  y0 = std::max(y0, 0.0);
  y1 = std::min(y1, width_);
  if (!(y1 > y0)) return psi;
  std::vector<double> Y(count_);
  auto add = [&](double a, double b, int points) {
    Eigen::VectorXd eta, w;
    GaussLegendre(points, &eta, &w);
    for (int q = 0; q < eta.size(); ++q) {
      const double y = a + 0.5 * (b - a) * (1 + eta(q));
      Evaluate(y, Y.data(), nullptr, nullptr);
      for (int k = 0; k < count_; ++k) psi(k) += 0.5 * (b - a) * w(q) * Y[k];
    }
  };
  if (legendre()) {
    add(y0, y1, count_ + 1);  // exact for the polynomials of degree < count
    return psi;
  }
  // Element by element over the pieces of [y0, y1] (3 points: exact for cubics).
  const std::vector<double>& node = mesh_.node_x();
  for (int e = 0; e < elements_; ++e) {
    const double a = std::max(y0, node[e]), b = std::min(y1, node[e + 1]);
    if (b > a) add(a, b, 3);
  }
  return psi;
}

Eigen::VectorXd TransverseBasis::Project(const Eigen::VectorXd& integrals) const {
  if (legendre()) return integrals;
  return b0_factor_.solve(integrals);
}

Eigen::MatrixXd TransverseBasis::Represent(const TransverseBasis& other) const {
  Eigen::MatrixXd R = Eigen::MatrixXd::Zero(count_, other.count());
  if (legendre()) {
    for (int k = 0; k < std::min(count_, other.count()); ++k) R(k, k) = 1.0;
    return R;
  }
  std::vector<double> v(other.count()), d(other.count());
  for (int j = 0; j <= elements_; ++j) {
    other.Evaluate(mesh_.node_x()[j], v.data(), d.data(), nullptr);
    for (int k = 0; k < other.count(); ++k) R(2 * j, k) = v[k], R(2 * j + 1, k) = d[k];
  }
  return R;
}

void TransverseBasis::Evaluate(double y, double* value, double* d1, double* d2) const {
  if (legendre()) {
    EvaluateLegendre(y, value, d1, d2);
  } else {
    EvaluateElements(y, value, d1, d2);
  }
}

void TransverseBasis::EvaluateElements(double y, double* value, double* d1, double* d2) const {
  for (int k = 0; k < count_; ++k) {
    value[k] = 0;
    if (d1) d1[k] = 0;
    if (d2) d2[k] = 0;
  }
  // The element(s) of y: at an interior node both, d2 their mean (invariant 3); the value and the
  // slope, continuous, from the first.
  const std::vector<std::pair<int, double>> at = mesh_.ElementsAt(std::clamp(y, 0.0, width_));
  const double share = 1.0 / static_cast<double>(at.size());
  for (std::size_t i = 0; i < at.size(); ++i) {
    const auto [e, s] = at[i];
    const HermiteShape hs = HermiteShape::At(s, mesh_.element_length(e));
    for (int a = 0; a < 4; ++a) {
      if (i == 0) {
        value[2 * e + a] += hs.n[a];
        if (d1) d1[2 * e + a] += hs.dn[a];
      }
      if (d2) d2[2 * e + a] += at.size() > 1 ? share * hs.ddn[a] : hs.ddn[a];
    }
  }
}

void TransverseBasis::EvaluateLegendre(double y, double* value, double* d1, double* d2) const {
  // Legendre recurrence in eta = 2y/b - 1, with the first two derivatives carried along:
  // (k+1) P_{k+1} = (2k+1) eta P_k - k P_{k-1}, differentiated once and twice.
  const double eta = 2 * y / width_ - 1;
  const double deta = 2 / width_;
  double p0 = 1, p1 = eta, dp0 = 0, dp1 = 1, ddp0 = 0, ddp1 = 0;
  for (int k = 0; k < count_; ++k) {
    double p, dp, ddp;
    if (k == 0) {
      p = p0, dp = dp0, ddp = ddp0;
    } else if (k == 1) {
      p = p1, dp = dp1, ddp = ddp1;
    } else {
      const int m = k - 1;  // P_k from P_m and P_{m-1}
      p = ((2 * m + 1) * eta * p1 - m * p0) / k;
      dp = ((2 * m + 1) * (p1 + eta * dp1) - m * dp0) / k;
      ddp = ((2 * m + 1) * (2 * dp1 + eta * ddp1) - m * ddp0) / k;
      p0 = p1, p1 = p, dp0 = dp1, dp1 = dp, ddp0 = ddp1, ddp1 = ddp;
    }
    const double norm = std::sqrt((2 * k + 1) / width_);
    value[k] = norm * p;
    if (d1) d1[k] = norm * dp * deta;
    if (d2) d2[k] = norm * ddp * deta * deta;
  }
}

}  // namespace bridgemc::internal

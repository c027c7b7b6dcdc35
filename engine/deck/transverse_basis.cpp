#include "deck/transverse_basis.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "deck/fixed_blocking.hpp"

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
  b2_ = Eigen::MatrixXd::Zero(count, count);
  b20_ = Eigen::MatrixXd::Zero(count, count);
  b11_ = Eigen::MatrixXd::Zero(count, count);
  std::vector<double> v(count), d1(count), d2(count);
  for (int q = 0; q < eta.size(); ++q) {
    const double y = 0.5 * width * (1 + eta(q));
    const double wq = 0.5 * width * w(q);
    Evaluate(y, v.data(), d1.data(), d2.data());
    for (int k = 0; k < count; ++k) {
      for (int l = 0; l < count; ++l) {
        b2_(k, l) += wq * d2[k] * d2[l];
        b20_(k, l) += wq * d2[k] * v[l];
        b11_(k, l) += wq * d1[k] * d1[l];
      }
    }
  }
}

void TransverseBasis::Evaluate(double y, double* value, double* d1, double* d2) const {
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

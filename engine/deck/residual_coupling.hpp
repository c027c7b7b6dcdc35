// The static correction at the contacts: residual flexibility between every pair of wheels.
//
// The kept modes make the deck too stiff under a concentrated load (a plate's point-load static
// response converges only like 1/omega_max in its modes). Between two wheels on lines ya and yb
// the missing flexibility is R(xa, xb) = N(xa)^T Q_ab N(xb), exactly bicubic on the element mesh,
// so a step evaluates it for a pair of wheels with 16 multiply-adds from a 4 x 4 block of Q_ab.
// By Maxwell-Betti Q_ba = Q_ab^T, so one matrix serves both orders.
#pragma once

#include <Eigen/Dense>
#include <vector>

#include "bridgemc/deck.hpp"
#include "deck/line_mesh.hpp"

namespace bridgemc::internal {

class ResidualCoupling {
 public:
  ResidualCoupling() = default;
  // track_y: the distinct wheel lines; Q matrices for every pair of them (zero when `on` is false:
  // no static correction).
  ResidualCoupling(const Deck& deck, const std::vector<double>& track_y, bool on = true);

  // Where the pair of lines (a, b), a <= b, of `tracks` lines stands in Deck::ResidualPairs: the
  // upper triangle row by row, (0,0), (0,1), .., (1,1), ... The one owner of that order.
  static int PairIndex(int a, int b, int tracks) { return a * tracks - a * (a - 1) / 2 + (b - a); }

  // R between a wheel on track ta at a and a wheel on track tb at b (m/N).
  double Evaluate(int ta, const MeshPoint& a, int tb, const MeshPoint& b) const {
    const bool swap = ta > tb;
    const Eigen::MatrixXd& Q =
        pairs_[swap ? PairIndex(tb, ta, tracks_) : PairIndex(ta, tb, tracks_)];
    const MeshPoint& r = swap ? b : a;  // row side
    const MeshPoint& c = swap ? a : b;  // column side
    const int ld = static_cast<int>(Q.rows());
    const double* q = Q.data() + static_cast<std::ptrdiff_t>(2 * c.element) * ld + 2 * r.element;
    double sum = 0;
    for (int j = 0; j < 4; ++j) {
      const double* col = q + static_cast<std::ptrdiff_t>(j) * ld;
      sum += c.n[j] * (r.n[0] * col[0] + r.n[1] * col[1] + r.n[2] * col[2] + r.n[3] * col[3]);
    }
    return sum;
  }

 private:
  int tracks_ = 0;
  std::vector<Eigen::MatrixXd> pairs_;  // upper triangle of track pairs, row-major by pair
};

}  // namespace bridgemc::internal

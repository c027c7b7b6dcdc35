// What a crossing reads of the finite-element deck along its wheels' lines (fe_deck.hpp,
// invariants 6 and 7): the modes on a line, the effects' residual flexibility along it and
// between two lines, the quasi-static peaks. The residual of an effect is its full static
// response (one solve of its functional, by Maxwell-Betti) less the kept modes' share; between
// two lines, a unit force at each node column of one line, solved, read on the other.
#include <algorithm>
#include <cmath>

#include "deck/fe/block_solve.hpp"
#include "deck/fe/fe_deck.hpp"
#include "deck/moving_peaks.hpp"
#include "deck/residual_coupling.hpp"

namespace bridgemc::internal {

void FeDeck::LineRow(double y, int* j, double* eta) const {
  const std::vector<double>& ry = mesh_.y;
  const double yy = std::clamp(y, ry.front(), ry.back());
  *j = std::clamp(static_cast<int>(std::upper_bound(ry.begin(), ry.end(), yy) - ry.begin()) - 1, 0,
                  mesh_.rows() - 2);
  *eta = (yy - ry[*j]) / (ry[*j + 1] - ry[*j]);
}

Eigen::MatrixXd FeDeck::OnLine(const Eigen::MatrixXd& V, double y) const {
  int j = 0;
  double eta = 0;
  LineRow(y, &j, &eta);
  Eigen::MatrixXd dofs = Eigen::MatrixXd::Zero(V.cols(), 2 * mesh_.columns());
  for (int i = 0; i < mesh_.columns(); ++i)
    dofs.col(2 * i) = (1 - eta) * V.row(WDof(mesh_.Node(i, j))).transpose() +
                      eta * V.row(WDof(mesh_.Node(i, j + 1))).transpose();
  return dofs;
}

ModeTrack FeDeck::Track(double y) const { return ModeTrack(&line_, OnLine(modes_, y), y); }

ModeTrack FeDeck::ZeroTrack(int rows, double track_y) const {
  return ModeTrack(&line_, Eigen::MatrixXd::Zero(rows, 2 * mesh_.columns()), track_y);
}

Eigen::MatrixXd FeDeck::ModalCoefficients(const Eigen::MatrixXd& G) const {
  // The modes are eigenvectors of the same K and M (to Spectra's 1e-12), so the consistent form
  // omega_n^2 g^T K^-1 M phi_n is g^T phi_n.
  return G.transpose() * modes_;
}

Eigen::MatrixXd FeDeck::ModalInertia(const Eigen::MatrixXd& mass) const {
  return mass.transpose() * modes_;
}

std::vector<ModeTrack> FeDeck::ResidualTracks(const Eigen::MatrixXd& G,
                                              const std::vector<double>& track_y) const {
  // Row e at node column i: g_e . K^-1 f_i (f_i the unit upward force at the column on the line:
  // the elements' bilinear weights) less the kept modes' sum_n C(e, n) phi_n / omega_n^2.
  const Eigen::MatrixXd U = SolveAll(G);
  Eigen::MatrixXd C = ModalCoefficients(G);
  for (int n = 0; n < count(); ++n) C.col(n) /= omega_(n) * omega_(n);
  std::vector<ModeTrack> tracks;
  for (double y : track_y) tracks.emplace_back(&line_, OnLine(U, y) - C * OnLine(modes_, y), y);
  return tracks;
}

std::vector<Eigen::MatrixXd> FeDeck::ResidualPairs(const std::vector<double>& track_y) const {
  const int tracks = static_cast<int>(track_y.size()), cols = mesh_.columns();
  // Per line: its rows and weights, and the kept modes on it divided by omega.
  std::vector<int> row(tracks);
  std::vector<double> eta(tracks);
  std::vector<Eigen::MatrixXd> kept;  // nm x 2 cols
  for (int a = 0; a < tracks; ++a) {
    LineRow(track_y[a], &row[a], &eta[a]);
    Eigen::MatrixXd t = OnLine(modes_, track_y[a]);
    for (int n = 0; n < count(); ++n) t.row(n) /= omega_(n);
    kept.push_back(std::move(t));
  }
  std::vector<Eigen::MatrixXd> pairs;
  for (int a = 0; a < tracks; ++a)
    for (int b = a; b < tracks; ++b)
      pairs.push_back(-kept[a].transpose() * kept[b]);  // the full flexibility added below
  // The full flexibility: unit forces at the node columns of line b, a block at a time (bounded
  // memory on a large mesh), solved and read on every line a <= b.
  constexpr int kBlock = 64;
  for (int b = 0; b < tracks; ++b) {
    for (int first = 0; first < cols; first += kBlock) {
      const int n = std::min(kBlock, cols - first);
      Eigen::MatrixXd F = Eigen::MatrixXd::Zero(free_count_, n);
      for (int c = 0; c < n; ++c) {
        const int lo = free_[WDof(mesh_.Node(first + c, row[b]))];
        const int hi = free_[WDof(mesh_.Node(first + c, row[b] + 1))];
        if (lo >= 0) F(lo, c) += 1 - eta[b];
        if (hi >= 0) F(hi, c) += eta[b];
      }
      const Eigen::MatrixXd U = BlockSolve(factor_, F);
      for (int a = 0; a <= b; ++a) {
        Eigen::MatrixXd& Q =
            pairs[static_cast<std::size_t>(ResidualCoupling::PairIndex(a, b, tracks))];
        for (int i = 0; i < cols; ++i) {
          const int lo = free_[WDof(mesh_.Node(i, row[a]))];
          const int hi = free_[WDof(mesh_.Node(i, row[a] + 1))];
          for (int c = 0; c < n; ++c) {
            double v = 0;
            if (lo >= 0) v += (1 - eta[a]) * U(lo, c);
            if (hi >= 0) v += eta[a] * U(hi, c);
            Q(2 * i, 2 * (first + c)) += v;
          }
        }
      }
    }
  }
  return pairs;
}

double FeDeck::LoadTermWeight(const Eigen::VectorXd& psi, double y) const {
  int j = 0;
  double eta = 0;
  LineRow(y, &j, &eta);
  return (1 - eta) * psi(j) + eta * psi(j + 1);
}

std::vector<std::vector<double>> FeDeck::QuasiStaticPeaks(const std::vector<EffectConfig>& effects,
                                                          const VehicleModel& vehicle,
                                                          const std::vector<double>& paths_y,
                                                          double step) const {
  // As the Ritz plate's: an effect's influence surface is u . f(x, y) + lambda(x, y) with u the
  // response to its functional (one solve per effect), the vehicle's static loads moved along
  // each path from its foremost wheel at x = 0 until its last has left the deck's extent.
  const EffectFunctionals f = CompileEffects(effects);
  const Eigen::MatrixXd u = SolveAll(f.G);
  const int n = static_cast<int>(effects.size());
  auto add = [&](std::size_t ci, double x, double y, double* v) {
    const VehicleContact& c = vehicle.contacts[ci];
    const double along = x - LineStart(y);
    PointWeights p;
    if (!(along > 0 && along < config_.length()) || !WeightsAt(x, y, &p)) return;
    const MeshPoint m = line_.At(along);
    for (int i = 0; i < n; ++i) {
      // Downward wheel load W: the response is -W u . f, the element's own load +W lambda.
      double uf = 0;
      for (int a = 0; a < 4; ++a) uf += p.N[a] * u(WDof(p.nodes[a]), i);
      double value = -c.static_load * uf;
      for (const auto& t : f.loads)
        if (t.effect == i && t.element == m.element)
          value += c.static_load * t.sign * m.n[t.local] * LoadTermWeight(t.psi, y);
      v[i] += value;
    }
  };
  return MovingPeaks(vehicle, paths_y, step, config_.extent() + vehicle.length(), n, add);
}

}  // namespace bridgemc::internal

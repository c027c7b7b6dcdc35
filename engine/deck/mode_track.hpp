// Values of a deck's modes (or of any rows of functions) along one straight line y = const, as
// DOFs of the line's element mesh (line_mesh.hpp): what a crossing evaluates under every wheel at
// every step. Every deck gives its tracks in this form (Deck::Track, Deck::ResidualTracks).
//
// Invariant: the form is exact for the deck's shapes (line_mesh.hpp, invariant 3): Hermite cubics
// in x for the Ritz plate, linear between the node columns for a finite-element deck.
#pragma once

#include <Eigen/Dense>

#include "deck/line_mesh.hpp"

namespace bridgemc::internal {

// Mode values along one straight line y = const, as DOFs of the line mesh: two cache lines per
// wheel and element for 25 modes. The rows
// are the modes (Deck::Track) or evaluation points (Deck::ResidualTracks).
class ModeTrack {
 public:
  ModeTrack() = default;
  ModeTrack(const LineMesh* mesh, Eigen::MatrixXd dofs, double y)
      : mesh_(mesh), dofs_(std::move(dofs)), y_(y) {}

  int mode_count() const { return static_cast<int>(dofs_.rows()); }
  double y() const { return y_; }
  // Row r's Hermite DOF d (value at node d / 2 or slope, d odd).
  double dof(int r, int d) const { return dofs_(r, d); }
  const Eigen::MatrixXd& dofs() const { return dofs_; }
  const LineMesh* mesh() const { return mesh_; }

  // Value and x-slope of every row at a mesh point (callers skip wheels off the deck).
  void Evaluate(const MeshPoint& p, double* __restrict phi, double* __restrict dphidx) const {
    const int n = mode_count();
    const double* __restrict c = dofs_.data() + static_cast<std::ptrdiff_t>(2 * p.element) * n;
    for (int m = 0; m < n; ++m) {
      phi[m] = p.n[0] * c[m] + p.n[1] * c[n + m] + p.n[2] * c[2 * n + m] + p.n[3] * c[3 * n + m];
      dphidx[m] =
          p.dn[0] * c[m] + p.dn[1] * c[n + m] + p.dn[2] * c[2 * n + m] + p.dn[3] * c[3 * n + m];
    }
  }
  void Evaluate(double x, double* phi, double* dphidx) const {
    Evaluate(mesh_->At(x), phi, dphidx);
  }
  // The same, row m written at phi[m * stride] (a column of a row-major table).
  void EvaluateStrided(const MeshPoint& p, double* __restrict phi, double* __restrict dphidx,
                       int stride) const {
    const int n = mode_count();
    const double* __restrict c = dofs_.data() + static_cast<std::ptrdiff_t>(2 * p.element) * n;
    for (int m = 0; m < n; ++m) {
      phi[m * stride] =
          p.n[0] * c[m] + p.n[1] * c[n + m] + p.n[2] * c[2 * n + m] + p.n[3] * c[3 * n + m];
      dphidx[m * stride] =
          p.dn[0] * c[m] + p.dn[1] * c[n + m] + p.dn[2] * c[2 * n + m] + p.dn[3] * c[3 * n + m];
    }
  }
  // Values only.
  void EvaluateValues(const MeshPoint& p, double* __restrict value) const {
    const int n = mode_count();
    const double* __restrict c = dofs_.data() + static_cast<std::ptrdiff_t>(2 * p.element) * n;
    for (int m = 0; m < n; ++m)
      value[m] = p.n[0] * c[m] + p.n[1] * c[n + m] + p.n[2] * c[2 * n + m] + p.n[3] * c[3 * n + m];
  }
  void EvaluateValues(double x, double* value) const { EvaluateValues(mesh_->At(x), value); }

 private:
  const LineMesh* mesh_ = nullptr;
  // dofs_(row, 2*node) = value at the node, dofs_(row, 2*node + 1) = x-slope there;
  // column-major, so the rows of one node are contiguous.
  Eigen::MatrixXd dofs_;
  double y_ = 0;
};

}  // namespace bridgemc::internal

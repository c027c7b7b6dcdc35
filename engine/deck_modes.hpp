// Natural frequencies and mass-normalised mode shapes of the continuous orthotropic plate.
//
// Method: Rayleigh-Ritz on products X_i(x) Y_k(y) of continuous-beam modes (BeamBasis) and
// Legendre polynomials (TransverseBasis). The basis is orthonormal in mass, so the Ritz problem is
// a symmetric standard eigenproblem of the plate's stiffness; the D_xy and nu_xy terms couple
// beam modes with each other (the integrals of X_i' X_j' are not diagonal), which is the
// intermodal coupling the paper stresses.
//
// Invariants:
//  - modes are sorted by frequency and mass-normalised: integral of rho h phi_m phi_n = delta_mn;
//  - every mode is zero on the lines x = 0, x = L and at each inner support, for every y;
//  - a mode's sign is fixed (its largest coefficient is positive), so results are reproducible.
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "beam_basis.hpp"
#include "deck_config.hpp"
#include "transverse_basis.hpp"

namespace bridgemc {

// The dominant shape of a mode, for people reading a table of modes.
struct ModeShapeInfo {
  int longitudinal_half_waves = 0;  // sign changes along x plus one, on the line of largest |w|
  int transverse_nodal_lines = 0;   // sign changes across the width, at the x of largest |w|
  std::string kind;                 // "bending", "torsion" or "transverse bending"
};

// Mode values along one straight line y = const, in Hermite form on the beam's element mesh:
// exact for the Ritz shapes, and two cache lines per wheel and element for 25 modes.
class ModeTrack {
 public:
  ModeTrack() = default;
  ModeTrack(const BeamBasis* beam, Eigen::MatrixXd dofs, double y)
      : beam_(beam), dofs_(std::move(dofs)), y_(y) {}

  int mode_count() const { return static_cast<int>(dofs_.rows()); }
  double y() const { return y_; }
  // phi[n] and dphi/dx[n] for every mode at x, for 0 <= x <= L (callers skip wheels off the deck).
  void Evaluate(double x, double* __restrict phi, double* __restrict dphidx) const {
    const int n = mode_count();
    int e;
    double s;
    beam_->Locate(x, &e, &s);
    const HermiteShape h = HermiteShape::At(s, beam_->element_length(e));
    const double* __restrict c = dofs_.data() + static_cast<std::ptrdiff_t>(2 * e) * n;
    for (int m = 0; m < n; ++m) {
      phi[m] = h.n[0] * c[m] + h.n[1] * c[n + m] + h.n[2] * c[2 * n + m] + h.n[3] * c[3 * n + m];
      dphidx[m] =
          h.dn[0] * c[m] + h.dn[1] * c[n + m] + h.dn[2] * c[2 * n + m] + h.dn[3] * c[3 * n + m];
    }
  }

 private:
  const BeamBasis* beam_ = nullptr;
  // dofs_(n, 2*node) = phi_n(node), dofs_(n, 2*node + 1) = dphi_n/dx(node); column-major, so the
  // modes of one node are contiguous.
  Eigen::MatrixXd dofs_;
  double y_ = 0;
};

class DeckModes {
 public:
  explicit DeckModes(const DeckConfig& config);

  int count() const { return static_cast<int>(omega_.size()); }
  double length() const { return beam_.length(); }
  double width() const { return transverse_.width(); }
  const DeckConfig& config() const { return config_; }
  // Node positions of the longitudinal element mesh (m): the shapes are cubic between them.
  const std::vector<double>& mesh_x() const { return beam_.node_x(); }
  // Natural circular frequencies (rad/s), ascending.
  const Eigen::VectorXd& omega() const { return omega_; }
  Eigen::VectorXd frequencies_hz() const;
  // Every Ritz frequency (Hz), not only the kept modes: for convergence studies.
  const Eigen::VectorXd& all_frequencies_hz() const { return all_hz_; }

  // phi_n(x, y), dphi_n/dx and, if asked, dphi_n/dy for every kept mode.
  void Evaluate(double x, double y, double* phi, double* dphidx, double* dphidy = nullptr) const;
  // phi_n(x, y) of one mode.
  double Value(int mode, double x, double y) const;
  // Curvatures of one mode at (x, y): w_xx, w_yy, w_xy (the bending moments follow from these).
  void Curvatures(int mode, double x, double y, double* wxx, double* wyy, double* wxy) const;
  ModeTrack Track(double y) const;
  ModeShapeInfo Describe(int mode) const;

 private:
  DeckConfig config_;
  BeamBasis beam_;
  TransverseBasis transverse_;
  Eigen::VectorXd omega_;
  Eigen::VectorXd all_hz_;
  // shape_(d * Ny + k, n): coefficient of (Hermite DOF d) x Y_k in mode n, mass-normalised.
  Eigen::MatrixXd shape_;
};

}  // namespace bridgemc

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
#include <memory>
#include <string>
#include <vector>

#include "beam_basis.hpp"
#include "deck_config.hpp"
#include "static_basis.hpp"
#include "transverse_basis.hpp"

namespace bridgemc {

// The dominant shape of a mode, for people reading a table of modes.
struct ModeShapeInfo {
  int longitudinal_half_waves = 0;  // sign changes along x plus one, on the line of largest |w|
  int transverse_nodal_lines = 0;   // sign changes across the width, at the x of largest |w|
  std::string kind;                 // "bending", "torsion" or "transverse bending"
};

// Mode values along one straight line y = const, in Hermite form on the beam's element mesh:
// exact for the Ritz shapes, and two cache lines per wheel and element for 25 modes. The rows
// are the modes (DeckModes::Track) or evaluation points (DeckModes::ResidualTrack).
class ModeTrack {
 public:
  ModeTrack() = default;
  ModeTrack(const BeamBasis* beam, Eigen::MatrixXd dofs, double y)
      : beam_(beam), dofs_(std::move(dofs)), y_(y) {}

  int mode_count() const { return static_cast<int>(dofs_.rows()); }
  double y() const { return y_; }
  // Row r's Hermite DOF d (value at node d / 2 or slope, d odd).
  double dof(int r, int d) const { return dofs_(r, d); }
  const Eigen::MatrixXd& dofs() const { return dofs_; }
  const BeamBasis* beam() const { return beam_; }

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
    Evaluate(beam_->At(x), phi, dphidx);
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
  void EvaluateValues(double x, double* value) const { EvaluateValues(beam_->At(x), value); }

 private:
  const BeamBasis* beam_ = nullptr;
  // dofs_(row, 2*node) = value at the node, dofs_(row, 2*node + 1) = x-slope there;
  // column-major, so the rows of one node are contiguous.
  Eigen::MatrixXd dofs_;
  double y_ = 0;
};

class DeckModes {
 public:
  explicit DeckModes(const DeckConfig& config);
  // Tracks point into the object: it is neither copied nor moved (share it by pointer).
  DeckModes(const DeckModes&) = delete;
  DeckModes& operator=(const DeckModes&) = delete;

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
  // The Ritz stiffness's largest eigenvalue over its smallest: the solver loses about
  // log10(condition x 2.2e-16) of the lowest modes' digits (CaseRunner warns of a deck whose
  // rigidities make it large).
  double stiffness_condition() const {
    return all_hz_(all_hz_.size() - 1) * all_hz_(all_hz_.size() - 1) / (all_hz_(0) * all_hz_(0));
  }

  // phi_n(x, y), dphi_n/dx and, if asked, dphi_n/dy for every kept mode.
  void Evaluate(double x, double y, double* phi, double* dphidx, double* dphidy = nullptr) const;
  // phi_n(x, y) of one mode.
  double Value(int mode, double x, double y) const;
  // Curvatures of one mode at (x, y): w_xx, w_yy, w_xy (the bending moments follow from these).
  void Curvatures(int mode, double x, double y, double* wxx, double* wyy, double* wxy) const;
  ModeTrack Track(double y) const;
  ModeShapeInfo Describe(int mode) const;

  // The static solver (static_basis.hpp): the quasi-static reference and the static correction.
  const StaticBasis& statics() const { return *statics_; }
  // The kept modes in the static basis's coefficients: column n is mode n (size x count).
  const Eigen::MatrixXd& static_modes() const { return static_modes_; }
  // The modal coefficients of linear functionals G (columns over the static basis), in the
  // consistent mode-acceleration form: C(e, n) = omega_n^2 g_e^T K^-1 M phi_n, K and M the static
  // basis's stiffness and mass. For exact eigenvectors of (K, M) that is g_e^T phi_n; for the
  // Ritz modes it differs a little, and it is what makes an effect of the dynamic response the
  // functional of u = K^-1 (F - M Phi (q'' + 2 xi omega q')), so that the reactions balance the
  // loads and the inertia exactly (tests/test_effects.cpp). ne x count.
  Eigen::MatrixXd ModalCoefficients(const Eigen::MatrixXd& G) const;
  // The same from U = K^-1 G, when the caller has it.
  Eigen::MatrixXd CoefficientsOfResponse(const Eigen::MatrixXd& U) const;

  // Residual static flexibility of linear functionals (columns of G, over the static basis; their
  // modal coefficients the rows of C = ModalCoefficients(G)): row e is, as a function of x
  // along the line y = track_y, functional e of the deflection under a unit upward force at
  // (x, track_y) that the kept modes miss, i.e. the full static response's value minus
  // sum_kept C(e, n) phi_n(x, y) / omega_n^2. Added to the modal response it makes the
  // quasi-static part of a run exact whatever the truncation (the static correction, or
  // mode-acceleration method). Maxwell-Betti: one solve per functional gives the whole track.
  ModeTrack ResidualTrack(const Eigen::MatrixXd& G, double track_y) const;
  // A track of `rows` zero rows (no static correction).
  ModeTrack ZeroTrack(int rows, double track_y) const {
    return ModeTrack(&beam_, Eigen::MatrixXd::Zero(rows, 2 * beam_.node_count()), track_y);
  }
  // Residual static flexibility between the lines y = track_y[a] and track_y[b], a <= b, in
  // bicubic Hermite form: R(xa, xb) = sum_{d,d'} N_d(xa) N_d'(xb) Q_ab(d, d'), the deflection at
  // (xa, ya) under a unit upward force at (xb, yb) that the kept modes miss; exact for the static
  // basis. The pairs in the order (0,0), (0,1), .., (1,1), ...
  std::vector<Eigen::MatrixXd> ResidualPairs(const std::vector<double>& track_y) const;
  // The mesh the Hermite forms live on (for callers that evaluate them directly).
  const BeamBasis& beam() const { return beam_; }

 private:
  DeckConfig config_;
  BeamBasis beam_;
  TransverseBasis transverse_;
  Eigen::VectorXd omega_;
  Eigen::VectorXd all_hz_;
  // shape_(d * Ny + k, n): coefficient of (Hermite DOF d) x Y_k in mode n, mass-normalised.
  Eigen::MatrixXd shape_;
  std::unique_ptr<StaticBasis> statics_;
  Eigen::MatrixXd static_modes_;
  Eigen::MatrixXd mass_static_modes_;  // M static_modes_
};

}  // namespace bridgemc

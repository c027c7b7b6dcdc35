// The Ritz plate: the deck (deck.hpp) as a continuous orthotropic plate on line supports, its
// natural frequencies and mass-normalised mode shapes.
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

#include "bridgemc/deck.hpp"
#include "bridgemc/deck_config.hpp"
#include "deck/beam_basis.hpp"
#include "deck/mode_track.hpp"
#include "deck/static_basis.hpp"
#include "deck/transverse_basis.hpp"
#include "effects/effect_functionals.hpp"

namespace bridgemc::internal {

class RitzPlate final : public Deck {
 public:
  explicit RitzPlate(const DeckConfig& config);
  // Tracks point into the object: it is neither copied nor moved (share it by pointer).
  RitzPlate(const RitzPlate&) = delete;
  RitzPlate& operator=(const RitzPlate&) = delete;

  int count() const override { return static_cast<int>(omega_.size()); }
  double length() const override { return beam_.length(); }
  double width() const override { return transverse_.width(); }
  const DeckConfig& config() const override { return config_; }
  // Node positions of the longitudinal element mesh (m): the shapes are cubic between them.
  const std::vector<double>& mesh_x() const { return beam_.node_x(); }
  const Eigen::VectorXd& omega() const override { return omega_; }
  // Every Ritz frequency (Hz), not only the kept modes.
  const Eigen::VectorXd& all_frequencies_hz() const override { return all_hz_; }
  double stiffness_condition() const override {
    return all_hz_(all_hz_.size() - 1) * all_hz_(all_hz_.size() - 1) / (all_hz_(0) * all_hz_(0));
  }

  void Evaluate(double x, double y, double* phi, double* dphidx,
                double* dphidy = nullptr) const override;
  double Value(int mode, double x, double y) const override;
  // Curvatures of one mode at (x, y): w_xx, w_yy, w_xy (the bending moments follow from these).
  void Curvatures(int mode, double x, double y, double* wxx, double* wyy, double* wxy) const;
  ModeTrack Track(double y) const override;
  std::vector<std::vector<double>> QuasiStaticPeaks(const std::vector<EffectConfig>& effects,
                                                    const VehicleModel& vehicle,
                                                    const std::vector<double>& paths_y,
                                                    double step) const override;

  // The static solver (static_basis.hpp): the quasi-static reference and the static correction.
  const StaticBasis& statics() const { return *statics_; }
  // The kept modes in the static basis's coefficients: column n is mode n (size x count).
  const Eigen::MatrixXd& static_modes() const { return static_modes_; }
  // The effects over the static basis (effect_functionals.hpp).
  EffectFunctionals CompileEffects(const std::vector<EffectConfig>& effects) const override {
    return internal::CompileEffects(*statics_, config_, effects);
  }
  // The modal coefficients of linear functionals G (columns over the static basis), in the
  // consistent mode-acceleration form: C(e, n) = omega_n^2 g_e^T K^-1 M phi_n, K and M the static
  // basis's stiffness and mass. For exact eigenvectors of (K, M) that is g_e^T phi_n; for the
  // Ritz modes it differs a little, and it is what makes an effect of the dynamic response the
  // functional of u = K^-1 (F - M Phi (q'' + 2 xi omega q')), so that the reactions balance the
  // loads and the inertia exactly (tests/test_effects.cpp). ne x count.
  Eigen::MatrixXd ModalCoefficients(const Eigen::MatrixXd& G) const override;
  Eigen::MatrixXd ModalInertia(const Eigen::MatrixXd& mass) const override {
    return mass.transpose() * static_modes_;
  }
  // The same from U = K^-1 G, when the caller has it.
  Eigen::MatrixXd CoefficientsOfResponse(const Eigen::MatrixXd& U) const;

  // Residual static flexibility of linear functionals (columns of G, over the static basis; their
  // modal coefficients the rows of C = ModalCoefficients(G)): row e is, as a function of x
  // along the line y = track_y, functional e of the deflection under a unit upward force at
  // (x, track_y) that the kept modes miss, i.e. the full static response's value minus
  // sum_kept C(e, n) phi_n(x, y) / omega_n^2. Added to the modal response it makes the
  // quasi-static part of a run exact whatever the truncation (the static correction, or
  // mode-acceleration method). Maxwell-Betti: one solve per functional gives the whole track.
  std::vector<ModeTrack> ResidualTracks(const Eigen::MatrixXd& G,
                                        const std::vector<double>& track_y) const override;
  ModeTrack ZeroTrack(int rows, double track_y) const override {
    return ModeTrack(&beam_, Eigen::MatrixXd::Zero(rows, 2 * beam_.node_count()), track_y);
  }
  // Residual static flexibility between the lines y = track_y[a] and track_y[b], a <= b, in
  // bicubic Hermite form: R(xa, xb) = sum_{d,d'} N_d(xa) N_d'(xb) Q_ab(d, d'), the deflection at
  // (xa, ya) under a unit upward force at (xb, yb) that the kept modes miss; exact for the static
  // basis. The pairs in the order (0,0), (0,1), .., (1,1), ...
  std::vector<Eigen::MatrixXd> ResidualPairs(const std::vector<double>& track_y) const override;
  double LoadTermWeight(const Eigen::VectorXd& psi, double y) const override {
    return statics_->Transverse(psi, y);
  }
  // The mesh the Hermite forms live on.
  const LineMesh& line_mesh() const override { return beam_; }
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

}  // namespace bridgemc::internal

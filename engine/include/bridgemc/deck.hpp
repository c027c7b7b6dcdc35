// A deck as the rest of the engine sees it: its modes, what a crossing reads of them along the
// wheels' lines, its static flexibility (the static correction of the truncated modes) and its
// effects as functionals. A crossing (crossing.hpp) and a case (case_runner.hpp) use a deck only
// through this interface, so a deck model is one implementation of it: the Ritz plate
// (deck/ritz_plate.hpp) and the finite-element deck (deck/fe/fe_deck.hpp).
//
// What every implementation keeps (the crossing's invariants rest on them):
//  1. modes sorted by frequency and mass-normalised (integral of m phi_m phi_n = delta_mn), each
//     with a fixed sign, so results are reproducible;
//  2. Track(y), ResidualTracks(G, ys) and ResidualPairs are exact representations of the kept modes
//     and of the full static response along the line (or state their error where they are made);
//  3. ModalCoefficients and the residual flexibility together make the quasi-static part of every
//     effect exact whatever the number of kept modes (the mode-acceleration method): the kept
//     modes' share plus the residual is the full static response's functional;
//  4. every Eigen product runs with the pinned cache sizes (deck/fixed_blocking.hpp), so a
//     deck's numbers do not depend on the CPU they are computed on;
//  5. a deck is immutable once built and shared read-only by every thread.
//
// The methods that take or return internal:: types (forward-declared here) are for the engine's
// own use; a program outside the engine uses the first part only.
#pragma once

#include <Eigen/Dense>
#include <memory>
#include <string>
#include <vector>

#include "bridgemc/deck_config.hpp"
#include "bridgemc/effects.hpp"
#include "bridgemc/vehicle_model.hpp"

namespace bridgemc {

namespace internal {
class LineMesh;
class ModeTrack;
struct EffectFunctionals;
}  // namespace internal

// The dominant shape of a mode, for people reading a table of modes.
struct ModeShapeInfo {
  int longitudinal_half_waves = 0;  // sign changes along x plus one, on the line of largest |w|
  int transverse_nodal_lines = 0;   // sign changes across the width, at the x of largest |w|
  std::string kind;                 // "bending", "torsion" or "transverse bending"
};

// What every deck model gives: what it is and its modes (the Ritz plate and the finite-element
// deck alike; `bridgemc modes` needs no more).
class DeckModes {
 public:
  virtual ~DeckModes() = default;

  // What the deck is and its modes.
  virtual const DeckConfig& config() const = 0;
  // Kept modes.
  virtual int count() const = 0;
  virtual double length() const = 0;
  virtual double width() const = 0;
  // Natural circular frequencies of the kept modes (rad/s), ascending.
  virtual const Eigen::VectorXd& omega() const = 0;
  Eigen::VectorXd frequencies_hz() const;
  // Every frequency the model has computed (Hz), not only the kept modes: for convergence
  // studies.
  virtual const Eigen::VectorXd& all_frequencies_hz() const = 0;
  // The stiffness's largest eigenvalue over its smallest: the solver loses about
  // log10(condition x 2.2e-16) of the lowest modes' digits (CaseRunner warns of a large one).
  virtual double stiffness_condition() const = 0;
  // phi_n(x, y), dphi_n/dx and, if asked, dphi_n/dy for every kept mode.
  virtual void Evaluate(double x, double y, double* phi, double* dphidx,
                        double* dphidy = nullptr) const = 0;
  // phi_n(x, y) of one mode.
  virtual double Value(int mode, double x, double y) const = 0;
  // The x where the line y = const enters the deck (its first support line there: 0 unless the
  // supports are skewed; DeckConfig::LineStart).
  double LineStart(double y) const { return config().LineStart(y); }
  // The mode's dominant shape, from its values on lines along and across the deck.
  ModeShapeInfo Describe(int mode) const;
};

class Deck : public DeckModes {
 public:
  // The largest |quasi-static value| of each effect under `vehicle`'s static wheel loads along
  // each path y (m), the vehicle moved by `step` (m) from its foremost wheel at x = 0 until its
  // last has left: [path][effect]. The deck alone (no tyre or suspension flexibility): what a
  // case's checks of its effects need (CaseRunner).
  virtual std::vector<std::vector<double>> QuasiStaticPeaks(
      const std::vector<EffectConfig>& effects, const VehicleModel& vehicle,
      const std::vector<double>& paths_y, double step) const = 0;

  // What a crossing reads (engine only).
  // The element mesh along x that the tracks are forms on (deck/line_mesh.hpp); a wheel at x on
  // the line y stands at x - LineStart(y) on it.
  virtual const internal::LineMesh& line_mesh() const = 0;
  // The kept modes along the line y = const (invariant 2).
  virtual internal::ModeTrack Track(double y) const = 0;
  // The effects as functionals of the deck's static unknowns (effects.hpp's formula).
  virtual internal::EffectFunctionals CompileEffects(
      const std::vector<EffectConfig>& effects) const = 0;
  // The kept modes' coefficients of functionals G (columns over the static unknowns): C(e, n),
  // ne x count, in the consistent mode-acceleration form (invariant 3).
  virtual Eigen::MatrixXd ModalCoefficients(const Eigen::MatrixXd& G) const = 0;
  // The modal inertia coefficients of inertia functionals `mass` (columns over the static
  // unknowns): mu(e, n) = mass_e . phi_n, ne x count.
  virtual Eigen::MatrixXd ModalInertia(const Eigen::MatrixXd& mass) const = 0;
  // Residual static flexibility of functionals G along each line y = track_y[i] (one solve of G
  // for them all): row e, as a function of x, is functional e of the deflection under a unit
  // upward force at (x, track_y[i]) that the kept modes miss (invariant 3).
  virtual std::vector<internal::ModeTrack> ResidualTracks(
      const Eigen::MatrixXd& G, const std::vector<double>& track_y) const = 0;
  // A track of `rows` zero rows (no static correction).
  virtual internal::ModeTrack ZeroTrack(int rows, double track_y) const = 0;
  // Residual static flexibility between the lines track_y[a] and track_y[b], a <= b, in the
  // tensor form of line_mesh()'s shapes (bicubic Hermite, or bilinear): the pairs in the order
  // (0,0), (0,1), .., (1,1), ...
  virtual std::vector<Eigen::MatrixXd> ResidualPairs(const std::vector<double>& track_y) const = 0;
  // The transverse weight at y of a load term's psi (internal::EffectFunctionals::LoadTerm).
  virtual double LoadTermWeight(const Eigen::VectorXd& psi, double y) const = 0;
};

// The deck `config` describes, its modes computed: the Ritz plate or the finite-element deck
// (deck.model). Throws ConfigError naming the field of a deck that cannot be built.
std::shared_ptr<const Deck> MakeDeck(const DeckConfig& config);
// The modes of the deck `config` describes, whichever its model (deck.model).
std::shared_ptr<const DeckModes> MakeDeckModes(const DeckConfig& config);

}  // namespace bridgemc

// The finite-element deck (deck.model "finite_element"): a Reissner-Mindlin slab of MITC4
// elements (mitc4.hpp) on a structured mesh of parallelograms (plate_mesh.hpp), resting on its
// support lines (skewed by deck.skew_deg); its lowest modes from a sparse shift-invert Lanczos
// solver (Spectra over Eigen); what a crossing reads of it along the wheels' lines, its static
// flexibility and its effects (fe_tracks.cpp, fe_effects.cpp). On a girder deck its girders are
// eccentric Timoshenko beams on node rows (girder_beam.hpp), acting with the slab's membrane
// (membrane_q4.hpp); its support lines may rest on bearings at points (docs/fe_deck.md).
//
// Why Spectra: it is header-only over Eigen (which the engine already uses), solves the
// generalised problem K x = lambda M x in shift-invert mode (over an operator of ours: Eigen's
// sparse Cholesky of K - sigma M, fe_deck.cpp, 2.5 times faster than Spectra's own LU), returns
// M-normalised vectors, and starts from a fixed-seed vector, so its modes are the same every run.
// ARPACK (the other candidate) would add a Fortran library for the same algorithm.
//
// Invariants (those of deck.hpp's DeckModes, and):
//  1. the mesh puts a node column on every support line (plate_mesh.hpp, invariant 2); w is zero
//     at every node of a line support (along which the slab may rotate), and at the node of
//     every rigid bearing of a support line on bearings (a node row at its y: plate_mesh.hpp,
//     invariant 1), an elastic bearing a spring on its node's w (and a rotational one on the
//     rotation about the support line); a girder deck's in-plane motion is held statically
//     determinately (u and v at the first support line's first bearing, v at the last line's,
//     at the bearing's level below the mid-plane: a slave of the node's rotation), so that no
//     in-plane reaction arises;
//  2. modes are mass-normalised (phi_m^T M phi_n = delta_mn for the consistent mass M, rotary
//     inertia included), sorted by frequency, each with its largest nodal deflection positive;
//  3. between the nodes a mode's deflection is the element's own bilinear interpolation (what
//     the element's stiffness and mass assume);
//  4. without a mesh.element_size the mesh is chosen for the modes kept: elements of
//     min(shortest span / 60, width / 30), or finer until the highest kept mode's estimated
//     frequency error (Richardson, against a mesh twice as coarse) is within kMeshTolerance;
//     config() holds the size chosen. At least kMinFeElementsAcross across. Measured: the
//     example slabs' first six frequencies within 0.2 % of CalculiX's three-dimensional slab, the
//     paper's orthotropic deck's modes within 0.5 % of the converged Ritz plate up to mode 70
//     (tests/test_fe_deck.cpp);
//  5. a plate given by its rigidities without a shear rigidity is Kirchhoff's plate: its shear
//     rigidity is a penalty (Section) whose shear deformation no mode resolves measurably;
//  6. a crossing's line y = const meets the elements of one row of the mesh (two rows on a row
//     boundary, where both interpolate alike), and along it every element's bilinear field is
//     linear in x between the node columns: the line mesh (line_mesh()) is the node columns at
//     y = 0 with linear shapes, a wheel at x standing at x - LineStart(y) on it, and the tracks,
//     residual tracks and residual pairs are exact on it (deck.hpp, invariant 2);
//  7. the static unknowns of the effects' functionals are every DOF (dofs(), the held ones
//     included: a reaction's functional is its held rows of the stiffness); a load term's psi is
//     a weight per node row (LoadTermWeight interpolates it linearly in y, as the elements do);
//  8. a slab has three DOFs a node (w, bx, by), a girder deck five (and u, v: per_node()); the
//     slab's decks keep their element matrices and bits whatever girder decks do.
#pragma once

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <vector>

#include "bridgemc/deck.hpp"
#include "deck/fe/mitc4.hpp"
#include "deck/fe/plate_mesh.hpp"
#include "deck/line_mesh.hpp"
#include "deck/mode_track.hpp"
#include "effects/effect_functionals.hpp"

namespace bridgemc::internal {

// The plate section of span `span` of a deck (its slab's material, or its rigidities), on the
// mesh of `per_span` elements along the spans and rows `row_height` apart at the least
// (invariant 5).
PlateSection Section(const DeckConfig& config, int span, const std::vector<int>& per_span,
                     double row_height);

// The starting element size of invariant 4, min(shortest span / 60, width / 30), and the
// estimated frequency error the chosen mesh keeps the highest kept mode within.
double StartingElementSize(const DeckConfig& config);
constexpr double kMeshTolerance = 0.0025;

class FeDeck final : public Deck {
 public:
  // Meshes, assembles and solves the deck: its modes by config.modes (count or fmax_hz; one of
  // them must be set); without mesh.element_size, the mesh of invariant 4 (config() then holds
  // the size chosen).
  explicit FeDeck(const DeckConfig& config);

  const DeckConfig& config() const override { return config_; }
  int count() const override { return static_cast<int>(omega_.size()); }
  double length() const override { return config_.length(); }
  double width() const override { return config_.width; }
  const Eigen::VectorXd& omega() const override { return omega_; }
  const Eigen::VectorXd& all_frequencies_hz() const override { return all_hz_; }
  // An upper bound: the largest element eigenvalue (which bounds the assembled one) over the
  // lowest mode's omega^2.
  double stiffness_condition() const override { return condition_; }
  void Evaluate(double x, double y, double* phi, double* dphidx,
                double* dphidy = nullptr) const override;
  double Value(int mode, double x, double y) const override;

  // What a crossing reads (deck.hpp; invariants 6 and 7).
  std::vector<std::vector<double>> QuasiStaticPeaks(const std::vector<EffectConfig>& effects,
                                                    const VehicleModel& vehicle,
                                                    const std::vector<double>& paths_y,
                                                    double step) const override;
  const LineMesh& line_mesh() const override { return line_; }
  ModeTrack Track(double y) const override;
  EffectFunctionals CompileEffects(const std::vector<EffectConfig>& effects) const override;
  Eigen::MatrixXd ModalCoefficients(const Eigen::MatrixXd& G) const override;
  Eigen::MatrixXd ModalInertia(const Eigen::MatrixXd& mass) const override;
  std::vector<ModeTrack> ResidualTracks(const Eigen::MatrixXd& G,
                                        const std::vector<double>& track_y) const override;
  ModeTrack ZeroTrack(int rows, double track_y) const override;
  std::vector<Eigen::MatrixXd> ResidualPairs(const std::vector<double>& track_y) const override;
  double LoadTermWeight(const Eigen::VectorXd& psi, double y) const override;

  const PlateMesh& mesh() const { return mesh_; }
  // The plate section of span k (every element of the span has it).
  const PlateSection& section(int span) const { return sections_[static_cast<std::size_t>(span)]; }
  // DOF d of node n: per_node() n + d (w, bx, by, and on a girder deck u, v: invariant 8);
  // free_index()[dof] its index among the unconstrained, or -1.
  static constexpr int kW = 0, kBx = 1, kBy = 2, kU = 3, kV = 4;
  int per_node() const { return per_node_; }
  int dofs() const { return per_node_ * mesh_.nodes(); }
  int WDof(int node) const { return per_node_ * node; }
  // The node row of a y the mesh requires (RequiredRows), or -1.
  int RowAt(double y) const;
  int GirderAt(double y) const;  // the girder on the axis y, or -1
  // The composite centroid of girder g over its share of the slab in span k: its height below
  // the slab's mid-plane (m; fe_effects.cpp says how the girders' moments use it).
  double CompositeCentroid(int girder, int span) const;
  // The share of the width girder g's moment takes: [y0, y1] (halfway to its neighbours, the
  // deck's edge beyond the outer ones).
  std::pair<double, double> GirderShare(int girder) const;
  // The kept modes over every DOF (dofs() x count; zero on the constrained ones).
  const Eigen::MatrixXd& modes() const { return modes_; }
  // The assembled stiffness and mass over the free DOFs, and the free index of each DOF.
  const Eigen::SparseMatrix<double>& stiffness() const { return K_; }
  const Eigen::SparseMatrix<double>& mass() const { return M_; }
  const std::vector<int>& free_index() const { return free_; }
  // The static deflection (every DOF) under nodal forces f (every DOF; entries on constrained
  // DOFs ignored).
  Eigen::VectorXd Solve(const Eigen::VectorXd& f) const;
  // The supports' upward forces in the static state u under f: per support line, the sum over
  // its held w DOFs of (K u - f) and of its elastic bearings' -k w.
  std::vector<double> SupportForces(const Eigen::VectorXd& u, const Eigen::VectorXd& f) const;
  // The consistent nodal forces of a downward point force P at (x, y): the bilinear shape
  // functions' values times P on the w DOFs of the element holding it (as the element's work).
  Eigen::VectorXd PointLoad(double x, double y, double P) const;
  // Deflection (every DOF vector u) at (x, y) by the element's interpolation.
  double DeflectionAt(const Eigen::Ref<const Eigen::VectorXd>& u, double x, double y) const;
  // K^-1 on every column of G (every DOF; entries on held DOFs ignored, zero in the result).
  Eigen::MatrixXd SolveAll(const Eigen::MatrixXd& G) const;

 private:
  // Meshes at config_'s element size, assembles and solves (the constructor's stages).
  void Build();
  void Assemble();
  void SolveModes();
  // The element holding (x, y), its nodes and its shape functions there; false off the deck.
  struct PointWeights {
    int element = 0, nodes[4] = {};
    double N[4] = {}, dNr[4] = {}, dNs[4] = {};
  };
  bool WeightsAt(double x, double y, PointWeights* p) const;
  // The line y = const between node rows: the row below (j) and the weight of the row above
  // (invariant 6); the values of every column of V (every DOF x r) at the line's node columns,
  // as a track's DOFs (r x 2 columns, the slope DOFs zero).
  void LineRow(double y, int* j, double* eta) const;
  Eigen::MatrixXd OnLine(const Eigen::MatrixXd& V, double y) const;
  // Effects (fe_effects.cpp): the forces of the elements on one side of node column c
  // (left: the elements ending there: plates and girders) on its nodes, each node's DOF d
  // weighted by coef(row, d), as functionals of the stiffness and of the mass.
  void ColumnForces(int c, bool left, const Eigen::MatrixXd& coef, Eigen::Ref<Eigen::VectorXd> G,
                    Eigen::Ref<Eigen::VectorXd> mass) const;
  // One element's rows of its local node `local` (on node row `row`) weighted by coef(row, DOF)
  // into G and mass, over its `count` nodes: what ColumnForces and ColumnMembers add per node.
  void NodeRows(const Eigen::MatrixXd& Ke, const Eigen::MatrixXd& Me, const int* nodes, int count,
                int local, int row, const Eigen::MatrixXd& coef, Eigen::Ref<Eigen::VectorXd> G,
                Eigen::Ref<Eigen::VectorXd> mass) const;
  // coef for ColumnForces: every row's weight times comp (per DOF, per_node() of them), times
  // sign.
  Eigen::MatrixXd Coefficients(const std::vector<double>& weights, const double* comp,
                               double sign) const;
  // The girder moment's functional at node column c (fe_effects.cpp).
  void GirderMoment(int girder, int c, double share, int effect, EffectFunctionals* f) const;
  // The moments (M_x, M_y, M_xy: Db times the curvatures) at (x, y) as functionals of every DOF;
  // on an element boundary the mean of the elements meeting there.
  void MomentFunctionals(double x, double y, Eigen::Ref<Eigen::MatrixXd> m) const;
  // Per node row: the share of [y0, y1] in its hat's integral (1 inside, 1/2 at a strip's edge
  // on a node; all 1 for the whole width).
  std::vector<double> StripRowWeights(double y0, double y1) const;

  DeckConfig config_;
  PlateMesh mesh_;
  std::vector<PlateSection> sections_;  // per span
  std::vector<int> per_span_;           // elements along each span
  std::vector<int> span_of_column_;     // per element column: its span
  int per_node_ = 3;                    // invariant 8
  // Per span and row type: the elements' stiffness and mass (congruent parallelograms of one
  // section; one row type on a slab's uniform rows, one per row on a girder deck), plate and
  // (girder deck) membrane together, per_node() DOFs a node.
  int row_types_ = 1;
  std::vector<Eigen::MatrixXd> plate_K_, plate_M_;
  int PlateType(int e) const;
  PlateSection JointSection(int span, int row_type) const;
  // The girders' elements: per girder and span one element's matrices; per element column the
  // girders' elements on it (girder index).
  std::vector<int> girder_row_;
  std::vector<Eigen::MatrixXd> beam_K_, beam_M_;  // girder * spans + span
  // The diaphragms' elements, each between nodes (column, row) and (column, row + 1), its
  // matrices in the deck's DOFs (girder_beam.hpp's, turned onto the column's direction).
  struct DiaphragmElement {
    int column, row;
    Eigen::MatrixXd K, M;
  };
  std::vector<DiaphragmElement> diaphragms_;
  void AssembleDiaphragms();
  // The forces of the diaphragms on column c on its nodes, each DOF weighted by coef (as
  // ColumnForces): a reaction's share of them (they stand on the column, on neither side).
  void ColumnMembers(int c, const Eigen::MatrixXd& coef, Eigen::Ref<Eigen::VectorXd> G,
                     Eigen::Ref<Eigen::VectorXd> mass) const;
  // A girder deck's in-plane DOFs held at a bearing's level: dof = factor x master (invariant 1).
  struct Slave {
    int dof, master;
    double factor;
  };
  std::vector<Slave> slaves_;
  // Per support line: its elastic bearings (w DOF, stiffness).
  std::vector<std::vector<std::pair<int, double>>> springs_;
  LineMesh line_;  // invariant 6
  std::vector<int> free_;
  // Per support line: its nodes' w DOFs (held); the full stiffness's rows of them (for
  // SupportForces).
  std::vector<std::vector<int>> held_;
  Eigen::SparseMatrix<double, Eigen::RowMajor> held_rows_;
  std::vector<int> held_row_of_;  // per DOF: its row in held_rows_, or -1
  int free_count_ = 0;
  Eigen::SparseMatrix<double> K_, M_;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> factor_;  // of K_, for static solves
  Eigen::VectorXd omega_, all_hz_;
  Eigen::MatrixXd modes_;
  double condition_ = 0, element_bound_ = 0;
};

}  // namespace bridgemc::internal

// One vehicle crossing one deck along one load path: the coupled vehicle / deck problem of the
// paper, integrated by Newmark's method, and its quasi-static reference.
//
// A Crossing holds everything that does not change from one random road or speed to the next
// (mode values along every wheel track and at the outputs, the vehicle's matrices, the Newmark
// constants, the quasi-static reference); it is immutable after construction and shared
// read-only by all threads. A BatchWorkspace holds one thread's mutable state for a batch of
// lanes: runs of the same crossing at the same speed on different roads, integrated in lockstep,
// with the crossing's vehicles or (a study's drawn vehicles) each lane with its own of the same
// layout (VehicleVariant).
//
// One step of a batch, in order (crossing_batch.cpp; each stage a function of that name):
//   1. Kinematics    the wheels' positions, and everything that depends on them alone, once for
//                    the batch: mode values and slopes under each wheel, the residual (static
//                    correction) flexibilities, the step flexibilities G and H, the direct
//                    coupling's contact matrix and its LU factors (per lane when the lanes
//                    have vehicles of their own);
//   2. Road          every lane's road height and slope under every wheel;
//   3. Predict       every lane's Newmark predictors of the deck and the vehicle;
//   4. ContactLaw    every lane's known part of the contact law;
//   5. SolveContacts the contact forces: one back-substitution per lane on the shared factors
//                    (a lane whose set of wheels on the road differs solves its own system), or
//                    the paper's iterative coupling, lane by lane;
//   6. UpdateDeck, UpdateVehicle  Newmark's updates with the step's forces;
//   7. Record        every lane's outputs (modal part plus static correction), extremes, contact
//                    statistics, divergence checks.
//
// Invariants of a run:
//  - at t = 0 every DOF is zero with zero velocity, the foremost contact at x = -Approach(v);
//  - contact forces follow eq. 6: P_k = W_k + k (w + r - z) + c (dw/dt + v w_x + v r' - dz/dt),
//    the deck carries -P_k at the wheel, a wheel off the deck sees w = 0;
//  - deflections at the outputs and under the wheels are the modal response plus the static
//    correction of the truncated modes (the full-basis static flexibility minus its kept-mode
//    part), in the outputs and in the contact law alike, so the quasi-static part of every result
//    is exact whatever the number of modes;
//  - a lane's numbers are a function of (crossing, speed, its road, its vehicles) alone, bit for
//    bit: the lanes of a batch do the same operations in the same order, nothing sums across
//    lanes, every fused multiply-add is written as std::fma (the build contracts none), and what
//    the lanes share is computed from the wheel positions alone; so batch size, batch mates,
//    thread and order never change a bit, and a lane given the crossing's own vehicles as its
//    variant has the bits of a lane without (its own factors and products are the shared
//    arithmetic lane by lane);
//  - the time loop neither allocates nor locks.
#pragma once

#include <Eigen/Dense>
#include <memory>
#include <string>
#include <vector>

#include "case_config.hpp"
#include "deck_modes.hpp"
#include "residual_coupling.hpp"
#include "road_batch.hpp"
#include "run_summary.hpp"
#include "solver_config.hpp"
#include "traffic.hpp"
#include "vehicle_model.hpp"

namespace bridgemc {

// The quasi-static reference: the vehicle at rest on the flexible deck at each position, on a
// smooth road. It depends on neither the road nor the speed.
struct StaticReference {
  std::vector<double> max, min;    // per effect: its largest and smallest value (signed, SI)
  std::vector<double> w_max_abs;   // per effect: its largest |value|
  std::vector<double> at_front_x;  // position of the foremost contact at that |maximum| (m)
  double step = 0;                 // spacing of the positions (m)
  // Largest static |w| anywhere it is computed (outputs and under the wheels): the deck's
  // static scale, against which a run's divergence is judged.
  double w_scale = 0;
};

// Receives every step of a run (for --history); called from the time loop, so it must not
// allocate either: reserve in Begin(). Only a batch of one lane takes an observer.
class StepObserver {
 public:
  virtual ~StepObserver() = default;
  virtual void Begin(long steps, int outputs, int contacts) = 0;
  // t, foremost contact x, every output (deflection at every point), every contact force.
  virtual void Step(double t, double front_x, const double* outputs, const double* forces) = 0;
  // The same step's modal coordinates, velocities and accelerations (one per kept mode), for
  // checks of the deck's equilibrium; called just before Step. Ignored unless overridden.
  virtual void Modes(const double* /*q*/, const double* /*qd*/, const double* /*qdd*/) {}
};

// The vehicle's part of a Newmark step, from its matrices: what the lanes of a batch share when
// they share a vehicle (VehicleVariant: when they do not).
struct VehicleStep {
  // Zt = Kinv (M (a0 Z + a2 Zd + a3 Zdd) + C (a1 Z + a4 Zd + a5 Zdd)), row-major nv x nv.
  std::vector<double> Kinv, C, mass;
  // A mass matrix with off-diagonal terms (a rigid hitch couples the bodies): M and M^-1,
  // row-major; empty when M is diagonal (then `mass` is all of it).
  std::vector<double> M, Minv;
  std::vector<double> B;   // Kinv E, nv x nc: the vehicle's response to contact forces
  std::vector<double> BT;  // its transpose, nc x nv
  std::vector<double> Fv;  // E^T Kinv E, nc x nc: wheel displacement per contact force
  std::vector<double> FW;  // Fv W
  // The contact system with the deck held still, I + diag(k + a1 c) Fv (nc x nc), and its LU
  // factors: the vehicle's half of the iterative coupling.
  std::vector<double> Av, Av_lu;
  std::vector<int> Av_piv;
  bool Av_regular = true;
};

// The vehicle's side of a crossing: everything that changes with the vehicles' masses,
// inertias, suspensions and tyres while their layout (DOFs, wheels, axle positions, track
// widths) stays: the Newmark step matrices, the tyre coefficients and static loads of every
// contact, the vehicle's static stiffness at the contacts, and the quasi-static reference. A
// crossing has its own (the configured vehicles); Crossing::MakeVariant builds one for vehicles
// drawn per sample, and RunBatch can give every lane its own (a study with vehicle_parameters).
struct VehicleVariant {
  VehicleStep step;
  std::vector<double> k, c, kh, W;  // per contact: tyre k, c, k + a1 c, static load (N)
  // S = K_t - K_t E^T (K + E K_t E^T)^-1 E K_t: the vehicle's static stiffness at the contacts.
  Eigen::MatrixXd S;
  double w_ref = 0;  // largest static wheel load: the scale of contact-force tolerances
  StaticReference statics;
};

class BatchWorkspace;

class Crossing {
 public:
  // `effects`: what the runs compute (effects.hpp), every section shear's side resolved.
  Crossing(std::shared_ptr<const DeckModes> deck, VehicleModel vehicle, double path_y,
           std::vector<EffectConfig> effects, SolverConfig solver, ContactConfig contact);
  // Several vehicles (traffic.hpp); a speed-dependent traffic runs at its design speed only.
  Crossing(std::shared_ptr<const DeckModes> deck, Traffic traffic,
           std::vector<EffectConfig> effects, SolverConfig solver, ContactConfig contact);

  // Integrates `lanes` runs at `speed` (m/s) in lockstep, lane l on the profiles of lane l of
  // `left` and `right` (pass the same batch twice for a shared road); summaries into out[0..).
  // A batch of one may take an observer. One traffic lane only (road_tracks() == 2).
  void RunBatch(double speed, const RoadBatch& left, const RoadBatch& right, int lanes,
                BatchWorkspace* ws, RunSummary* out, StepObserver* observer = nullptr) const;
  // The same on the road tracks of every traffic lane: roads[2 t] and roads[2 t + 1] are lane t's
  // left and right track (the same batch twice for shared tracks).
  // `variants`, if given, holds every lane's vehicles (variants[l], made by MakeVariant of this
  // crossing); else every lane runs the crossing's own. A lane's numbers are a function of
  // (crossing, speed, its road, its variant) alone: lanes with variants share the deck's side of
  // every step and nothing else.
  void RunBatch(double speed, const RoadBatch* const* roads, int lanes, BatchWorkspace* ws,
                RunSummary* out, StepObserver* observer = nullptr,
                const VehicleVariant* const* variants = nullptr) const;
  // Road tracks a run reads: 2 per traffic lane.
  int road_tracks() const { return 2 * traffic_.lanes(); }
  const Traffic& traffic() const { return traffic_; }
  // One run: a batch of one lane.
  RunSummary Run(double speed, const RoadBatch& left, const RoadBatch& right, BatchWorkspace* ws,
                 StepObserver* observer = nullptr) const;

  const StaticReference& static_reference() const { return own_.statics; }
  // The crossing's own vehicle side (the configured vehicles).
  const VehicleVariant& own_variant() const { return own_; }
  // The vehicle side of `vehicles`, one per traffic vehicle in traffic() order, each of the
  // layout of the traffic's (the same DOFs, wheels, axle positions and track widths: ConfigError
  // otherwise). Its static reference is computed as the crossing's is.
  VehicleVariant MakeVariant(const std::vector<VehicleModel>& vehicles) const;
  // Tabulates what the static reference of every variant shares (per position: the wheels'
  // flexibilities and the effects per unit wheel force), so that MakeVariant solves one small
  // system per position instead of evaluating the deck there: 25x faster for the paper's truck.
  // Its effects then sum the tabulated map instead of going through the modes: the same values
  // to rounding (a variant of the configured vehicles differs from static_reference() by ~1e-15
  // relative). Call before the crossing is shared; memory positions x nc x (nc + effects) doubles.
  void TabulateStatics();
  const VehicleModel& vehicle() const { return vehicle_; }
  const DeckModes& deck() const { return *deck_; }
  const std::vector<EffectConfig>& effects() const { return effects_; }
  // The deflection effects as points, in the order of effects().
  const std::vector<EvalPoint>& points() const { return points_; }
  const SolverConfig& solver() const { return solver_; }
  const ContactConfig& contact() const { return contact_; }
  double path_y() const { return path_y_; }
  // Time steps of a run at `speed` (m/s), or -1 beyond limits::kMaxSteps.
  long StepCount(double speed) const;
  // Road driven before the deck at `speed` (m/s): solver.approach, or the run-up (speed x the
  // vehicle's run-up time, VehicleRunUpTime) with approach_auto.
  double Approach(double speed) const;
  // Quasi-static value of every effect with the leader's foremost contact at x (m), every other
  // vehicle where it then is (Traffic::FrontsAt at the design speed); if w_contacts is
  // given, the deflection under every wheel too (0 for a wheel off the deck); if forces is given,
  // the static contact force of every wheel (N, upward on the wheel; 0 off the deck is not
  // implied: a wheel off the deck keeps its static load W).
  void StaticEffects(double front_x, double* values, double* w_contacts = nullptr,
                     double* forces = nullptr) const;
  // The same for a variant's vehicles.
  void StaticEffects(const VehicleVariant& variant, double front_x, double* values,
                     double* w_contacts = nullptr, double* forces = nullptr) const;

 private:
  friend class BatchWorkspace;
  template <int W, bool kEach>
  friend class BatchRun;
  // The vehicle side of `vehicle` (the traffic's vehicles combined), static reference included
  // (`tabulated`: from TabulateStatics' table).
  VehicleVariant BuildVariant(const VehicleModel& vehicle, bool tabulated = false) const;
  void ComputeStaticReference(VehicleVariant* variant, bool tabulated) const;
  // The leader positions of the static reference: from *begin to *end in solver.static_step,
  // the last clamped to *end; returns their count less one (the reference and its table share
  // them).
  long StaticPositions(double* begin, double* end) const;
  // The quasi-static problem at one leader position, in three parts: where the wheels stand and
  // their mode values; the full static flexibility between wheels j and k there; every effect
  // for wheel forces P (linear in P).
  struct StaticGeometry {
    std::vector<double> phi;  // nc x nm
    std::vector<int> on;
    std::vector<MeshPoint> mesh;
  };
  void StaticGeometryAt(double front_x, StaticGeometry* geo) const;
  double StaticFlexibility(const StaticGeometry& geo, int j, int k) const;
  void StaticValues(const StaticGeometry& geo, const double* P, double* w_points) const;
  // Position i of the reference from the table.
  void StaticFromTable(const VehicleVariant& variant, long i, double* w_points, double* w_contacts,
                       std::vector<double>* scratch) const;
  // Per position of the static reference: which wheels are on the deck, the flexibility between
  // them (nc x nc), and every effect per unit force of each (no x nc).
  struct StaticTable {
    long positions = 0;
    std::vector<double> flex, influence;
    std::vector<char> on;
  };
  std::shared_ptr<const StaticTable> static_table_;

  std::shared_ptr<const DeckModes> deck_;
  Traffic traffic_;
  VehicleModel vehicle_;         // the traffic's vehicles as one (CombineVehicles)
  std::vector<int> vehicle_of_;  // per contact: its vehicle in traffic_
  double path_y_;                // the leader's path
  std::vector<EffectConfig> effects_;
  std::vector<EvalPoint> points_;
  SolverConfig solver_;
  ContactConfig contact_;

  int nm_ = 0, nv_ = 0, nc_ = 0, no_ = 0;  // modes, vehicle DOFs, contacts, effects (outputs)
  int contact_width_ = 0;                  // nc rounded up to 8 or 16 (the tables' stride)
  double length_ = 0;                      // deck length
  // Contacts.
  std::vector<double> behind_;
  std::vector<int> dof_, track_of_, road_of_;  // road_of_: index into RunBatch's roads
  std::vector<ModeTrack> tracks_;
  // Effects (outputs): modal coefficients, row-major no x nm (and transposed), and per wheel
  // track the residual static flexibility of every effect (rows).
  std::vector<double> output_modes_, output_modes_T_;
  std::vector<ModeTrack> residual_tracks_;
  std::vector<char> is_deflection_;  // per effect: a deflection (the divergence test's scale)
  // The effects with inertia (reactions, shears, moments at nodes): their rows, and their modal
  // inertia coefficients mu (ni x nm); output_modes_ holds c - w^2 mu for them (crossing.cpp).
  std::vector<int> inertia_rows_;
  std::vector<double> inertia_modes_;
  // Per wheel track: -(residual_tracks_ plus the inertia share sum_n mu_n phi_n of the effects
  // with inertia), what a unit wheel force adds to the effects at every step (crossing.cpp).
  std::vector<ModeTrack> step_tracks_;
  // Load terms: a wheel on `element` adds sign N_local(x) psi(y) per unit force to `effect`;
  // psi at each wheel track in psi_at_track (terms x tracks).
  struct LoadTerm {
    int effect, element, local;
    double sign;
  };
  std::vector<LoadTerm> load_terms_;
  std::vector<double> psi_at_track_;
  // The load terms of element e: element_terms_[terms_of_element_[e] .. terms_of_element_[e+1]).
  std::vector<int> terms_of_element_, element_terms_;
  int tracks_count_ = 0;
  // Residual static flexibility between every pair of wheels: the static correction at the
  // contacts, so that the tyres meet a deck as flexible as the full basis makes it.
  ResidualCoupling contact_residual_;
  // Newmark constants and the deck's modal step (diagonal).
  double a0_, a1_, a2_, a3_, a4_, a5_;
  std::vector<double> omega2_, inv_d_, damp_, pred_q_, pred_qd_, pred_qdd_;
  VehicleVariant own_;  // the configured vehicles
};

// Builds the crossing of a case on its load path `load_case` (1-based), or at `path_y` (m) when
// it is given (>= 0).
std::shared_ptr<Crossing> MakeCrossing(const CaseConfig& config,
                                       std::shared_ptr<const DeckModes> deck,
                                       const VehicleConfig& vehicle, double path_y);

// Rows of one quantity for every lane of a batch, lanes contiguous: row(i)[l].
class LaneMatrix {
 public:
  void Resize(int rows, int lanes) {
    rows_ = rows, lanes_ = lanes;
    data_.assign(static_cast<std::size_t>(rows) * lanes, 0.0);
  }
  double* row(int i) { return data_.data() + static_cast<std::size_t>(i) * lanes_; }
  const double* row(int i) const { return data_.data() + static_cast<std::size_t>(i) * lanes_; }
  double& operator()(int i, int l) { return data_[static_cast<std::size_t>(i) * lanes_ + l]; }
  double operator()(int i, int l) const { return data_[static_cast<std::size_t>(i) * lanes_ + l]; }
  void Fill(double v) { std::fill(data_.begin(), data_.end(), v); }
  int rows() const { return rows_; }

 private:
  int rows_ = 0, lanes_ = 0;
  std::vector<double> data_;
};

class BatchWorkspace {
 public:
  // Sizes every buffer for `crossing` and `width` lanes (`each_lane`: lanes with vehicles of
  // their own); only this allocates.
  void Prepare(const Crossing& crossing, int width, bool each_lane = false);

  // What depends on the wheel positions alone, shared by the lanes.
  struct Geometry {
    std::vector<double> x;        // nc: where the wheel is (m along the deck)
    std::vector<int> on;          // nc: the wheel is on the deck
    std::vector<MeshPoint> mesh;  // nc: where it stands on the element mesh
    // nm x cw (Crossing::contact_width_), a column per wheel, zero for a wheel off the deck and
    // in the padding: mode values and x-slopes under each wheel, and phibar = phi / d, the
    // deck's step response to a unit force.
    std::vector<double> phiT, psiT, phibarT;
    std::vector<double> negpb;   // nc x nm: -phibar, a row per wheel (zero off the deck)
    std::vector<double> negres;  // nc x no: minus the residual flexibility of each output
    std::vector<double> R;       // nc x nc: residual flexibility between wheels
    std::vector<double> G, H;    // nc x cw: step flexibility (value, slope) between wheels
    std::vector<double> negGT;   // nc x nc: -G transposed
    std::vector<double> A, LU;   // nc x nc: direct coupling's contact matrix, its factors
    std::vector<int> piv;        // nc: LU's row exchanges
    bool regular = true;         // A was regular
  };
  // Per lane and contact (nc x W): every lane's tyres and static loads (its vehicle's), the
  // known part W + K^ (F_v W) of its contact law, and its tyre dashpots at the speed of the moment.
  struct TyreState {
    LaneMatrix k, c, kh, W, base, cv;
  };
  // Lanes with vehicles of their own (VehicleVariant): their step matrices entry by entry (one
  // row of W lanes per entry: AddProductEachLane's layout) and masses, and every lane's contact
  // matrix with its factors (lane l's at l nc^2); empty when the lanes share the crossing's.
  struct LaneVehicles {
    LaneMatrix Kinv, C, M, Minv, BT, mass;
    std::vector<double> A, LU;
    std::vector<int> piv;
    std::vector<char> regular;
  };
  // Per lane: the deck's modal state and predictors (nm x W).
  struct DeckState {
    LaneMatrix q, qd, qdd, qt, ud, qn;
  };
  // Per lane: the vehicle's state and predictors (nv x W).
  struct VehicleState {
    LaneMatrix Z, Zd, Zdd, Zt, uv, tmp;
  };
  // Per lane and contact (nc x W): road, contact law, forces, statistics.
  struct ContactState {
    LaneMatrix r, rp, wt, wxt, wu, b, P, Pn, w, w_res, dP;
    LaneMatrix p_max, p_min, p_sum, p_sum2;
    std::vector<unsigned char> active;  // nc x W: on the road (unilateral contact)
    std::vector<long> lift;             // nc x W: steps off the road
    long measured_steps = 0;            // steps in the statistics (from the deck on)
    std::vector<double> A, x;           // nc x nc, nc: one lane's own system
  };
  // Per lane and effect (no x W): value, extremes, the time of the largest |value|.
  struct OutputState {
    LaneMatrix value, max, min, max_abs, t_max;
  };
  // Per lane: how the run is going.
  struct LaneStatus {
    bool ok = true;
    std::string error;
    long lift_steps = 0, iterations = 0;
    double deck_max = 0, p_abs_max = 0;
  };

 private:
  template <int W, bool kEach>
  friend class BatchRun;
  friend class Crossing;
  int nm_ = -1, nv_ = -1, nc_ = -1, no_ = -1, width_ = -1, cw_ = -1, ni_ = -1;
  bool each_lane_ = false;
  Geometry geometry_;
  TyreState tyres_;
  LaneVehicles lane_vehicles_;
  DeckState deck_;
  VehicleState vehicle_;
  ContactState contact_;
  OutputState output_;
  std::vector<LaneStatus> lanes_;
};

}  // namespace bridgemc

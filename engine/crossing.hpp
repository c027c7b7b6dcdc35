// One vehicle crossing one deck along one load path: the coupled vehicle / deck problem of the
// paper, integrated by Newmark's method, and its quasi-static reference.
//
// A Crossing holds everything that does not change from one random road or speed to the next
// (mode values along every wheel track and at the evaluation points, the vehicle's matrices, the
// Newmark constants, the quasi-static reference); it is immutable after construction and shared
// read-only by all threads. A CrossingWorkspace holds one thread's mutable state.
//
// Invariants of Run():
//  - at t = 0 every DOF is zero with zero velocity, the foremost contact at x = -approach;
//  - contact forces follow eq. 6: P_k = W_k + k (w + r - z) + c (dw/dt + v w_x + v r' - dz/dt),
//    the deck carries -P_k at the wheel, a wheel off the deck sees w = 0;
//  - deflections at the evaluation points and under the wheels are the modal response plus the
//    static correction of the truncated modes (the full-basis static flexibility minus its
//    kept-mode part), in the outputs and in the contact law alike, so the quasi-static part of
//    every result is exact whatever the number of modes;
//  - the time loop neither allocates nor locks;
//  - the result depends only on (crossing, speed, road), never on the workspace's history.
#pragma once

#include <Eigen/Dense>
#include <memory>
#include <vector>

#include "case_config.hpp"
#include "deck_modes.hpp"
#include "residual_coupling.hpp"
#include "road_profile.hpp"
#include "run_summary.hpp"
#include "solver_config.hpp"
#include "vehicle_model.hpp"

namespace bridgemc {

// The quasi-static reference: the vehicle at rest on the flexible deck at each position, on a
// smooth road. It depends on neither the road nor the speed.
struct StaticReference {
  std::vector<double> w_max_abs;   // per evaluation point (m)
  std::vector<double> at_front_x;  // position of the foremost contact at that maximum (m)
  double step = 0;                 // spacing of the positions (m)
  // Largest static |w| anywhere it is computed (points and under the wheels): the deck's
  // static scale, against which a run's divergence is judged.
  double w_scale = 0;
};

// Receives every step of a run (for --history); called from the time loop, so it must not
// allocate either: reserve in Begin().
class StepObserver {
 public:
  virtual ~StepObserver() = default;
  virtual void Begin(long steps, int points, int contacts) = 0;
  // t, foremost contact x, deflection at every point, every contact force.
  virtual void Step(double t, double front_x, const double* w_points, const double* forces) = 0;
};

class CrossingWorkspace;

class Crossing {
 public:
  Crossing(std::shared_ptr<const DeckModes> deck, VehicleModel vehicle, double path_y,
           std::vector<EvalPoint> points, SolverConfig solver, ContactConfig contact);

  // Integrates one crossing at `speed` (m/s) on the given profiles (left and right wheel
  // tracks; pass the same profile twice for a shared road).
  RunSummary Run(double speed, const RoadProfile& left, const RoadProfile& right,
                 CrossingWorkspace* ws, StepObserver* observer = nullptr) const;

  const StaticReference& static_reference() const { return static_; }
  const VehicleModel& vehicle() const { return vehicle_; }
  const DeckModes& deck() const { return *deck_; }
  const std::vector<EvalPoint>& points() const { return points_; }
  const SolverConfig& solver() const { return solver_; }
  const ContactConfig& contact() const { return contact_; }
  double path_y() const { return path_y_; }
  // Time steps of a run at `speed` (m/s).
  long StepCount(double speed) const;
  // Quasi-static deflections at every point with the foremost contact at x (m); if w_contacts
  // is given, the deflection under every wheel too (0 for a wheel off the deck).
  void StaticDeflection(double front_x, double* w_points, double* w_contacts = nullptr) const;

 private:
  friend class CrossingWorkspace;
  void ComputeStaticReference();
  // Contact forces of one step from the linear system Afull P = bfull (rows of the contact law),
  // with unilateral contact by an active set; false with *error set if it does not settle.
  bool SolveContacts(CrossingWorkspace& ws, bool unilateral, std::string* error) const;

  std::shared_ptr<const DeckModes> deck_;
  VehicleModel vehicle_;
  double path_y_;
  std::vector<EvalPoint> points_;
  SolverConfig solver_;
  ContactConfig contact_;

  int nm_ = 0, nv_ = 0, nc_ = 0, np_ = 0;
  double length_ = 0;  // deck length
  // Contacts.
  std::vector<double> behind_, k_, c_, W_;
  std::vector<int> dof_, track_of_, left_road_;
  std::vector<ModeTrack> tracks_;
  // Per track, the residual static flexibility of every evaluation point (rows = points).
  std::vector<ModeTrack> residual_tracks_;
  // Residual static flexibility between every pair of wheels: the static correction at the
  // contacts, so that the tyres meet a deck as flexible as the full basis makes it.
  ResidualCoupling contact_residual_;
  double w_ref_ = 0;  // largest static wheel load: the scale of contact-force tolerances
  // Modes at the evaluation points, row-major np x nm.
  std::vector<double> point_modes_;
  // Newmark constants and the deck's modal step (diagonal).
  double a0_, a1_, a2_, a3_, a4_, a5_;
  std::vector<double> omega2_, damp_, inv_d_, pred_q_, pred_qd_, pred_qdd_;
  // Vehicle step: Zt = Kinv (M (a0 Z + a2 Zd + a3 Zdd) + C (a1 Z + a4 Zd + a5 Zdd)).
  Eigen::MatrixXd Kinv_, B_;  // B = Kinv E
  Eigen::MatrixXd Fv_;        // E^T Kinv E: wheel displacement per contact force
  Eigen::VectorXd FW_;        // Fv W
  // Contact system with the deck held still: I + diag(k + a1 c) Fv (row-major), the vehicle's
  // half of the iterative coupling.
  std::vector<double> Av_;
  Eigen::VectorXd mass_diag_;
  Eigen::MatrixXd Cv_;
  // Quasi-static: S = K_t - K_t E^T (K + E K_t E^T)^-1 E K_t, the vehicle's static stiffness
  // seen at the contacts.
  Eigen::MatrixXd S_;
  StaticReference static_;
};

class CrossingWorkspace {
 public:
  // Sizes every buffer for `crossing`; only this allocates.
  void Prepare(const Crossing& crossing);

 private:
  friend class Crossing;
  int nm_ = -1, nv_ = -1, nc_ = -1, np_ = -1;
  std::vector<double> q, qd, qdd, qt, ud, qn;
  std::vector<double> Z, Zd, Zdd, Zt, uv, rhs, tmp;
  std::vector<double> phi, psi, phibar;  // nc x nm, row per contact
  std::vector<double> residual;          // nc x np: residual flexibility of each point
  std::vector<MeshPoint> mesh;           // where each wheel stands on the element mesh
  std::vector<double> R;                 // nc x nc residual flexibility between wheels
  std::vector<double> w_res;             // residual deflection under each wheel
  std::vector<double> A, Afull, G, b, bfull, P, Pn;
  std::vector<double> r, rp, w_points, w_contact, wt, wxt, wu, zt, zu;
  std::vector<int> on_deck, active;
  std::vector<double> p_max, p_min, p_sum, p_sum2, w_max, t_max;
  std::vector<long> lift;
};

// Builds the crossing of a case on its load path `load_case` (1-based), or at `path_y` (m) when
// it is given (>= 0).
std::shared_ptr<Crossing> MakeCrossing(const CaseConfig& config,
                                       std::shared_ptr<const DeckModes> deck,
                                       const VehicleConfig& vehicle, double path_y);

}  // namespace bridgemc

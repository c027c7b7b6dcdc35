// The time loop of a crossing (see crossing.hpp for its invariants).
//
// One step, t_n -> t_{n+1}, for both couplings:
//  1. wheel positions, road r and r' under each wheel, mode values phi and slopes psi there;
//  2. Newmark predictors: q_{n+1} = qt - D^-1 sum_k phi_k P_k for the deck (D diagonal), and
//     Z_{n+1} = Zt + Kinv E (P - W) for the vehicle;
//  3. contact forces: the contact law of eq. 6 is linear in P once 2. is substituted:
//       direct:    (I + K^(G + Fv) + c v H) P = b, solved at once (G = Phi D^-1 Phi^T,
//                  H = Psi D^-1 Phi^T, Fv = E^T Kinv E, K^ = k + a1 c);
//       iterative: the deck is solved for P, then the vehicle (with its tyres) for that deck
//                  motion, giving new P, until max |dP| <= tolerance * W_max;
//  4. Newmark update of both, then the outputs (points, wheel statistics, lift-off).
//
// The static correction (residual flexibility R of the truncated modes) enters the contact law
// in the tyre spring only: w under wheel j gains -sum_k R_jk P_k, so (direct) A gains k_j R_jk.
// Its rate is left out of the tyre dashpot on purpose: the truncated modes carry mass and the
// static correction does not, and a dashpot on a massless residual spring is a Maxwell element
// with time constant c R ~ 35 us that no practical step resolves. Left in, DAFs drift by ~1 %
// as dt shrinks; left out, 25 corrected modes match 188 plain modes (see README, convergence).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "crossing.hpp"
#include "small_solve.hpp"

namespace bridgemc {

namespace {

// Eigen's dot is explicitly vectorised; a plain loop is not (the compiler may not reorder a
// floating-point sum), and these short dots over the modes are most of a step's work.
inline double Dot(const double* a, const double* b, int n) {
  return Eigen::Map<const Eigen::VectorXd>(a, n).dot(Eigen::Map<const Eigen::VectorXd>(b, n));
}

std::string At(double t) {
  std::ostringstream s;
  s << "t = " << t << " s";
  return s.str();
}

}  // namespace

bool Crossing::SolveContacts(CrossingWorkspace& ws, bool unilateral, std::string* error) const {
  const int n = nc_;
  const std::size_t nn = static_cast<std::size_t>(n) * n;
  for (int pass = 0; pass < 2 * n + 2; ++pass) {
    std::copy(ws.Afull.begin(), ws.Afull.begin() + nn, ws.A.begin());
    std::copy(ws.bfull.begin(), ws.bfull.begin() + n, ws.P.begin());
    if (unilateral) {
      for (int j = 0; j < n; ++j) {
        if (ws.active[j]) continue;
        for (int k = 0; k < n; ++k) ws.A[j * n + k] = (j == k) ? 1.0 : 0.0;
        ws.P[j] = 0.0;
      }
    }
    if (!SolveSmall(n, ws.A.data(), ws.P.data())) {
      *error = "the contact-force system is singular";
      return false;
    }
    if (!unilateral) return true;
    bool changed = false;
    for (int j = 0; j < n; ++j) {
      if (ws.active[j] && ws.P[j] < 0) {
        ws.active[j] = 0;
        changed = true;
      } else if (!ws.active[j]) {
        // Force the contact law would give with the wheel on the road.
        double lin = ws.bfull[j];
        for (int k = 0; k < n; ++k) lin -= (ws.Afull[j * n + k] - (j == k ? 1.0 : 0.0)) * ws.P[k];
        if (lin > 0) {
          ws.active[j] = 1;
          changed = true;
        }
      }
    }
    if (!changed) return true;
  }
  *error = "unilateral contact: the set of wheels on the road did not settle";
  return false;
}

RunSummary Crossing::Run(double speed, const RoadProfile& left, const RoadProfile& right,
                         CrossingWorkspace* wsp, StepObserver* observer) const {
  const auto start = std::chrono::steady_clock::now();
  CrossingWorkspace& ws = *wsp;
  ws.Prepare(*this);

  RunSummary out;
  out.speed_kmh = speed * 3.6;
  out.points.resize(np_);
  out.wheels.resize(nc_);
  for (int p = 0; p < np_; ++p) {
    out.points[p].label = points_[p].label;
    out.points[p].x = points_[p].x;
    out.points[p].y = points_[p].y;
    out.points[p].w_sta_max_abs = static_.w_max_abs[p];
  }
  for (int j = 0; j < nc_; ++j) {
    out.wheels[j].wheel = vehicle_.contacts[j].label;
    out.wheels[j].static_N = W_[j];
  }
  if (!(speed > 0) || !std::isfinite(speed)) {
    out.ok = false;
    out.error = "speed must be > 0";
    return out;
  }

  const long steps = StepCount(speed);
  if (steps < 1) {
    out.ok = false;
    out.error = "a run at " + std::to_string(speed * 3.6) +
                " km/h needs more time steps than the bound allows";
    return out;
  }
  out.steps = steps;
  const double dt = solver_.dt, v = speed, x0 = -solver_.approach;
  const bool unilateral = contact_.model == ContactModel::kUnilateral;
  const bool iterative = solver_.coupling == Coupling::kIterative;
  const int nm = nm_, nc = nc_, nv = nv_, np = np_;
  // Divergence is judged against the deck's static scale (under the wheels included), not the
  // points': a point 1 cm from a support deflects little, legitimately.
  const double w_sta_ref = static_.w_scale;
  const double w_limit = 1e3 * w_sta_ref;
  const double p_limit = 1e3 * (w_ref_ + 1.0);
  const double p_tol = solver_.tolerance * w_ref_;

  std::fill(ws.q.begin(), ws.q.end(), 0.0);
  std::fill(ws.qd.begin(), ws.qd.end(), 0.0);
  std::fill(ws.qdd.begin(), ws.qdd.end(), 0.0);
  std::fill(ws.Z.begin(), ws.Z.end(), 0.0);
  std::fill(ws.Zd.begin(), ws.Zd.end(), 0.0);
  std::fill(ws.Zdd.begin(), ws.Zdd.end(), 0.0);
  std::fill(ws.active.begin(), ws.active.end(), 1);
  std::fill(ws.lift.begin(), ws.lift.end(), 0L);
  std::fill(ws.p_sum.begin(), ws.p_sum.end(), 0.0);
  std::fill(ws.p_sum2.begin(), ws.p_sum2.end(), 0.0);
  std::fill(ws.w_max.begin(), ws.w_max.end(), 0.0);
  std::fill(ws.t_max.begin(), ws.t_max.end(), 0.0);
  for (int j = 0; j < nc; ++j) ws.p_max[j] = ws.p_min[j] = W_[j];
  if (observer) observer->Begin(steps + 1, np, nc);

  // Positions, road and mode values of every contact with the foremost one at xf.
  auto kinematics = [&](double xf) {
    for (int j = 0; j < nc; ++j) {
      const double x = xf - behind_[j];
      (left_road_[j] ? left : right).Evaluate(x, &ws.r[j], &ws.rp[j]);
      const bool on = x > 0 && x < length_;
      ws.on_deck[j] = on;
      if (on) {
        ws.mesh[j] = deck_->beam().At(x);
        tracks_[track_of_[j]].Evaluate(ws.mesh[j], &ws.phi[j * nm], &ws.psi[j * nm]);
        residual_tracks_[track_of_[j]].EvaluateValues(ws.mesh[j], &ws.residual[j * np]);
      }
    }
    for (int j = 0; j < nc; ++j) {
      for (int k = j; k < nc; ++k) {
        const double R =
            ws.on_deck[j] && ws.on_deck[k]
                ? contact_residual_.Evaluate(track_of_[j], ws.mesh[j], track_of_[k], ws.mesh[k])
                : 0.0;
        ws.R[j * nc + k] = ws.R[k * nc + j] = R;
      }
    }
  };
  // The deck's modal coordinates for the contact forces ws.P: qn = qt - D^-1 sum_k phi_k P_k.
  auto deck_solve = [&] {
    for (int n = 0; n < nm; ++n) ws.qn[n] = ws.qt[n];
    for (int k = 0; k < nc; ++k) {
      if (!ws.on_deck[k]) continue;
      const double* pb = &ws.phibar[k * nm];
      const double Pk = ws.P[k];
      for (int n = 0; n < nm; ++n) ws.qn[n] -= pb[n] * Pk;
    }
  };
  // The residual (static-correction) deflection under each wheel for forces P.
  auto residual_deflection = [&](const double* P, double* w_res) {
    for (int j = 0; j < nc; ++j) {
      double w = 0;
      for (int k = 0; k < nc; ++k) w -= ws.R[j * nc + k] * P[k];
      w_res[j] = w;
    }
  };

  long lift_steps = 0, iterations = 0;
  double deck_max = 0, p_abs_max = 0;
  // Outputs of the state at time t; false (with out.error) when the run has diverged.
  auto record = [&](double t, double xf) -> bool {
    double w_abs = 0;
    for (int p = 0; p < np; ++p)
      ws.w_points[p] = Dot(&point_modes_[static_cast<std::size_t>(p) * nm], ws.q.data(), nm);
    for (int j = 0; j < nc; ++j) {
      if (!ws.on_deck[j]) continue;
      const double* res = &ws.residual[j * np];
      const double Pj = ws.P[j];
      for (int p = 0; p < np; ++p) ws.w_points[p] -= res[p] * Pj;
    }
    for (int p = 0; p < np; ++p) {
      const double w = ws.w_points[p];
      const double a = std::abs(w);
      if (a > ws.w_max[p]) ws.w_max[p] = a, ws.t_max[p] = t;
      w_abs = std::max(w_abs, a);
    }
    for (int j = 0; j < nc; ++j) {
      if (ws.on_deck[j]) w_abs = std::max(w_abs, std::abs(ws.w_contact[j]));
    }
    deck_max = std::max(deck_max, w_abs);
    bool lifted = false;
    double p_abs = 0;
    for (int j = 0; j < nc; ++j) {
      const double P = ws.P[j];
      ws.p_max[j] = std::max(ws.p_max[j], P);
      ws.p_min[j] = std::min(ws.p_min[j], P);
      const double d = P - W_[j];
      ws.p_sum[j] += d;
      ws.p_sum2[j] += d * d;
      const bool off = unilateral ? !ws.active[j] : P < 0;
      if (off) ++ws.lift[j], lifted = true;
      p_abs = std::max(p_abs, std::abs(P));
    }
    p_abs_max = std::max(p_abs_max, p_abs);
    if (lifted) ++lift_steps;
    if (observer) observer->Step(t, xf, ws.w_points.data(), ws.P.data());
    if (!(p_abs < p_limit)) {
      out.error = std::isfinite(p_abs)
                      ? "diverged at " + At(t) +
                            ": a contact force exceeded 1000 x the largest static wheel load"
                      : "non-finite contact force at " + At(t);
      return false;
    }
    if (!(w_abs <= w_limit) && w_sta_ref > 0) {
      out.error = std::isfinite(w_abs) ? "diverged at " + At(t) +
                                             ": |w| exceeded 1000 x the largest static deflection"
                                       : "non-finite deck displacement at " + At(t);
      return false;
    }
    return true;
  };

  // t = 0: every DOF at rest, but the road under the wheels already acts through the tyres.
  kinematics(x0);
  for (int j = 0; j < nc; ++j) {
    double P = W_[j] + k_[j] * ws.r[j] + c_[j] * v * ws.rp[j];
    if (unilateral && P < 0) P = 0, ws.active[j] = 0;
    ws.P[j] = P;
  }
  for (int j = 0; j < nc; ++j) {
    if (!ws.on_deck[j]) continue;
    for (int n = 0; n < nm; ++n) ws.qdd[n] -= ws.phi[j * nm + n] * ws.P[j];
  }
  for (int j = 0; j < nc; ++j) {
    if (dof_[j] >= 0) ws.Zdd[dof_[j]] += (ws.P[j] - W_[j]) / mass_diag_(dof_[j]);
  }
  std::fill(ws.w_contact.begin(), ws.w_contact.end(), 0.0);
  std::fill(ws.w_res.begin(), ws.w_res.end(), 0.0);
  bool ok = record(0.0, x0);

  for (long s = 1; ok && s <= steps; ++s) {
    const double t = s * dt;
    const double xf = x0 + v * t;
    kinematics(xf);

    // Predictors.
    for (int n = 0; n < nm; ++n) {
      ws.qt[n] = pred_q_[n] * ws.q[n] + pred_qd_[n] * ws.qd[n] + pred_qdd_[n] * ws.qdd[n];
      ws.ud[n] = a1_ * ws.q[n] + a4_ * ws.qd[n] + a5_ * ws.qdd[n];
    }
    for (int i = 0; i < nv; ++i) {
      ws.uv[i] = a1_ * ws.Z[i] + a4_ * ws.Zd[i] + a5_ * ws.Zdd[i];
      ws.rhs[i] = mass_diag_(i) * (a0_ * ws.Z[i] + a2_ * ws.Zd[i] + a3_ * ws.Zdd[i]);
    }
    for (int i = 0; i < nv; ++i) {
      double sum = ws.rhs[i];
      for (int k = 0; k < nv; ++k) sum += Cv_(i, k) * ws.uv[k];
      ws.tmp[i] = sum;
    }
    for (int i = 0; i < nv; ++i) {
      double sum = 0;
      for (int k = 0; k < nv; ++k) sum += Kinv_(i, k) * ws.tmp[k];
      ws.Zt[i] = sum;
    }

    // Known parts of the contact law; b_j = base_j + K^_j w_j + c_j v w_x,j.
    for (int j = 0; j < nc; ++j) {
      const double kh = k_[j] + a1_ * c_[j];
      double wu = 0;
      if (ws.on_deck[j]) {
        const double* ph = &ws.phi[j * nm];
        double* pb = &ws.phibar[j * nm];
        for (int n = 0; n < nm; ++n) pb[n] = ph[n] * inv_d_[n];
        ws.wt[j] = Dot(ph, ws.qt.data(), nm);
        ws.wxt[j] = Dot(&ws.psi[j * nm], ws.qt.data(), nm);
        wu = Dot(ph, ws.ud.data(), nm);
      } else {
        ws.wt[j] = ws.wxt[j] = 0;
      }
      const int d = dof_[j];
      const double zt = d >= 0 ? ws.Zt[d] : 0.0, zu = d >= 0 ? ws.uv[d] : 0.0;
      ws.b[j] =
          W_[j] + kh * (FW_(j) - zt) + k_[j] * ws.r[j] + c_[j] * v * ws.rp[j] - c_[j] * (wu - zu);
    }

    std::string error;
    if (!iterative) {
      std::copy(Av_.begin(), Av_.end(), ws.Afull.begin());
      for (int j = 0; j < nc; ++j) {
        ws.bfull[j] = ws.b[j] + (k_[j] + a1_ * c_[j]) * ws.wt[j] + c_[j] * v * ws.wxt[j];
        if (!ws.on_deck[j]) continue;
        const double kh = k_[j] + a1_ * c_[j], cv = c_[j] * v;
        const Eigen::Map<const Eigen::VectorXd> ph(&ws.phi[j * nm], nm), ps(&ws.psi[j * nm], nm);
        for (int k = 0; k < nc; ++k) {
          if (!ws.on_deck[k]) {
            ws.G[j * nc + k] = 0;
            continue;
          }
          const Eigen::Map<const Eigen::VectorXd> pb(&ws.phibar[k * nm], nm);
          const double g = ph.dot(pb);
          ws.G[j * nc + k] = g;
          ws.Afull[j * nc + k] += kh * g + cv * ps.dot(pb) + k_[j] * ws.R[j * nc + k];
        }
      }
      if (!SolveContacts(ws, unilateral, &error)) {
        out.error = error + " at " + At(t);
        ok = false;
        break;
      }
      ++iterations;
      // Deflection under each wheel: w_j = wt_j - sum_k G_jk P_k, exact for the step.
      for (int j = 0; j < nc; ++j) {
        double w = 0;
        if (ws.on_deck[j]) {
          w = ws.wt[j];
          for (int k = 0; k < nc; ++k) w -= ws.G[j * nc + k] * ws.P[k];
        }
        ws.w_contact[j] = w;
      }
    } else {
      // P from the last step is the first guess.
      bool converged = false;
      for (int it = 1; it <= solver_.max_iterations; ++it) {
        ++iterations;
        deck_solve();  // the deck, for the current contact forces
        // Vehicle with its tyres, for that deck motion (modal part and static correction).
        std::copy(Av_.begin(), Av_.end(), ws.Afull.begin());
        residual_deflection(ws.P.data(), ws.w_res.data());
        for (int j = 0; j < nc; ++j) {
          double w = 0, wx = 0;
          if (ws.on_deck[j]) {
            w = Dot(&ws.phi[j * nm], ws.qn.data(), nm);
            wx = Dot(&ws.psi[j * nm], ws.qn.data(), nm);
          }
          ws.bfull[j] = ws.b[j] + (k_[j] + a1_ * c_[j]) * w + c_[j] * v * wx + k_[j] * ws.w_res[j];
        }
        std::copy(ws.P.begin(), ws.P.end(), ws.Pn.begin());
        if (!SolveContacts(ws, unilateral, &error)) break;
        double change = 0;
        for (int j = 0; j < nc; ++j) change = std::max(change, std::abs(ws.P[j] - ws.Pn[j]));
        if (change <= p_tol) {
          converged = true;
          break;
        }
      }
      if (!converged) {
        out.error = (error.empty() ? "iterative coupling did not converge in " +
                                         std::to_string(solver_.max_iterations) + " iterations"
                                   : error) +
                    " at " + At(t);
        ok = false;
        break;
      }
    }

    // Newmark updates with the step's contact forces.
    deck_solve();
    for (int n = 0; n < nm; ++n) {
      const double dq = ws.qn[n] - ws.q[n];
      const double qd = a1_ * dq - a4_ * ws.qd[n] - a5_ * ws.qdd[n];
      const double qdd = a0_ * dq - a2_ * ws.qd[n] - a3_ * ws.qdd[n];
      ws.q[n] = ws.qn[n];
      ws.qd[n] = qd;
      ws.qdd[n] = qdd;
    }
    if (iterative) {
      for (int j = 0; j < nc; ++j)
        ws.w_contact[j] = ws.on_deck[j] ? Dot(&ws.phi[j * nm], ws.q.data(), nm) : 0.0;
    }
    for (int i = 0; i < nv; ++i) {
      double zn = ws.Zt[i];
      for (int k = 0; k < nc; ++k) zn += B_(i, k) * (ws.P[k] - W_[k]);
      const double dz = zn - ws.Z[i];
      const double zd = a1_ * dz - a4_ * ws.Zd[i] - a5_ * ws.Zdd[i];
      const double zdd = a0_ * dz - a2_ * ws.Zd[i] - a3_ * ws.Zdd[i];
      ws.Z[i] = zn;
      ws.Zd[i] = zd;
      ws.Zdd[i] = zdd;
    }
    ok = record(t, xf);
  }

  out.lift_off_steps = lift_steps;
  out.w_max_abs_deck = deck_max;
  out.max_contact_N = p_abs_max;
  out.mean_iterations = static_cast<double>(iterations) / std::max<long>(1, steps);
  const double samples = static_cast<double>(steps + 1);
  for (int p = 0; p < np; ++p) {
    PointResult& r = out.points[p];
    r.w_dyn_max_abs = ws.w_max[p];
    r.t_at_max = ws.t_max[p];
    r.daf = r.w_dyn_max_abs / r.w_sta_max_abs;  // the reference is > 0 (Crossing's invariant)
    if (ok && !std::isfinite(r.daf)) {
      ok = false;
      out.error = "the DAF at " + r.label + " is not a finite number";
    }
  }
  for (int j = 0; j < nc; ++j) {
    WheelResult& w = out.wheels[j];
    w.max_N = ws.p_max[j];
    w.min_N = ws.p_min[j];
    const double mean = ws.p_sum[j] / samples;
    const double var = std::max(0.0, ws.p_sum2[j] / samples - mean * mean);
    w.dlc = W_[j] > 0 ? std::sqrt(var) / W_[j] : 0.0;
    w.lift_off_steps = ws.lift[j];
  }
  out.ok = ok;
  if (!ok) {
    // A failed run carries its reason only: no number of it may be used.
    for (auto& p : out.points) p.daf = p.w_dyn_max_abs = 0;
  }
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace bridgemc

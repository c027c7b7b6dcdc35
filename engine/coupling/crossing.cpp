#include "bridgemc/crossing.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "bridgemc/config_error.hpp"
#include "bridgemc/limits.hpp"
#include "bridgemc/motion.hpp"
#include "bridgemc/validation.hpp"
#include "coupling/crossing_tables.hpp"
#include "coupling/small_solve.hpp"

namespace bridgemc {

using internal::CrossingTables;
using internal::FactorLU;
using internal::MeshPoint;
using internal::SolveSmall;
using internal::StaticGeometry;
using internal::StaticTable;

Crossing::Crossing(std::shared_ptr<const Deck> deck, VehicleModel vehicle, double path_y,
                   std::vector<EffectConfig> effects, SolverConfig solver, ContactConfig contact)
    : Crossing(std::move(deck), Traffic(std::move(vehicle), path_y), std::move(effects), solver,
               contact) {}

Crossing::Crossing(std::shared_ptr<const Deck> deck, Traffic traffic,
                   std::vector<EffectConfig> effects, SolverConfig solver, ContactConfig contact)
    : deck_(std::move(deck)),
      traffic_(std::move(traffic)),
      effects_(std::move(effects)),
      solver_(solver),
      contact_(contact) {
  RequireValid(solver_);
  RequireValid(contact_);
  // A traffic from CaseConfig::TrafficFor has its run-ups for its road; one placed here does
  // not know the road, and takes each wheel alone (the longer run-up, VehicleRunUpTime).
  if (solver_.approach_auto) traffic_.ComputeRunUps(false, solver_.run_up);
  std::vector<int> vehicle_of;
  vehicle_ = CombineVehicles(traffic_, &vehicle_of);
  path_y_ = traffic_.vehicles()[0].path_y;
  for (const EffectConfig& e : effects_)
    if (e.kind == EffectKind::kDeflection) points_.push_back({e.label, e.x, e.y});
  // Vehicles of one lane keep their order (a traffic placed for one speed: its design speed).
  if (traffic_.speed_dependent())
    traffic_.RequireOrder(traffic_.design_speed(),
                          traffic_.Approach(traffic_.design_speed(), solver_), deck_->length());
  tables_ = std::make_shared<const internal::CrossingTables>(
      internal::BuildCrossingTables(*deck_, traffic_, vehicle_, vehicle_of, effects_, solver_));
  own_ = BuildVariant(vehicle_);
}

VehicleVariant Crossing::BuildVariant(const VehicleModel& vehicle, bool tabulated) const {
  const CrossingTables& tab = *tables_;
  VehicleVariant v;
  for (const VehicleContact& c : vehicle.contacts) {
    v.k.push_back(c.k_tyre);
    v.c.push_back(c.c_tyre);
    v.kh.push_back(c.k_tyre + tab.a1 * c.c_tyre);
    v.W.push_back(c.static_load);
    v.w_ref = std::max(v.w_ref, c.static_load);
  }
  const Eigen::MatrixXd E = vehicle.ContactMap();
  Eigen::MatrixXd Fv = Eigen::MatrixXd::Zero(tab.nc, tab.nc);
  auto row_major = [](const Eigen::MatrixXd& m) {
    std::vector<double> v(static_cast<std::size_t>(m.rows()) * m.cols());
    for (int i = 0; i < m.rows(); ++i)
      for (int j = 0; j < m.cols(); ++j) v[static_cast<std::size_t>(i) * m.cols() + j] = m(i, j);
    return v;
  };
  if (tab.nv > 0) {
    const Eigen::MatrixXd Khat = vehicle.K + tab.a1 * vehicle.C + tab.a0 * vehicle.M;
    const Eigen::MatrixXd Kinv = Khat.inverse();
    const Eigen::MatrixXd B = Kinv * E;
    Fv = E.transpose() * B;
    v.step.Kinv = row_major(Kinv);
    v.step.C = row_major(vehicle.C);
    v.step.B = row_major(B);
    v.step.BT = row_major(B.transpose());
    const Eigen::VectorXd m = vehicle.M.diagonal();
    v.step.mass.assign(m.data(), m.data() + m.size());
    const Eigen::MatrixXd off = vehicle.M - Eigen::MatrixXd(m.asDiagonal());
    if (off.cwiseAbs().maxCoeff() > 0) {
      v.step.M = row_major(vehicle.M);
      v.step.Minv = row_major(vehicle.M.inverse());
    }
    const Eigen::MatrixXd Kt = vehicle.TyreStiffness().asDiagonal();
    const Eigen::MatrixXd Ktot = vehicle.K + E * Kt * E.transpose();
    v.S = Kt - Kt * E.transpose() * Ktot.ldlt().solve(E * Kt);
  } else {
    v.S = Eigen::MatrixXd::Zero(tab.nc, tab.nc);
  }
  v.step.Fv = row_major(Fv);
  const Eigen::VectorXd FW = Fv * Eigen::Map<const Eigen::VectorXd>(v.W.data(), tab.nc);
  v.step.FW.assign(FW.data(), FW.data() + FW.size());
  v.step.Av.assign(static_cast<std::size_t>(tab.nc) * tab.nc, 0.0);
  for (int j = 0; j < tab.nc; ++j) {
    for (int k = 0; k < tab.nc; ++k)
      v.step.Av[j * tab.nc + k] = (j == k ? 1.0 : 0.0) + v.kh[j] * Fv(j, k);
  }
  v.step.Av_lu = v.step.Av;
  v.step.Av_piv.assign(tab.nc, 0);
  v.step.Av_regular = FactorLU(tab.nc, v.step.Av_lu.data(), v.step.Av_piv.data());
  ComputeStaticReference(&v, tabulated);
  return v;
}

VehicleVariant Crossing::MakeVariant(const std::vector<VehicleModel>& vehicles) const {
  const CrossingTables& tab = *tables_;
  const auto& placed = traffic_.vehicles();
  if (vehicles.size() != placed.size())
    throw ConfigError("vehicle", "a variant needs " + std::to_string(placed.size()) +
                                     " vehicles, not " + std::to_string(vehicles.size()));
  Traffic traffic = traffic_;
  for (std::size_t i = 0; i < vehicles.size(); ++i)
    traffic.SetModel(static_cast<int>(i), vehicles[i]);
  std::vector<int> vehicle_of;
  const VehicleModel combined = CombineVehicles(traffic, &vehicle_of);
  // The layout must be the crossing's: the deck's side of every step (wheel positions, tracks,
  // mode values) is shared with it.
  bool same = combined.dof_count() == tab.nv && combined.contact_count() == tab.nc &&
              vehicle_of == tab.vehicle_of;
  for (int k = 0; same && k < tab.nc; ++k) {
    const VehicleContact &a = combined.contacts[k], &b = vehicle_.contacts[k];
    same = a.dof == b.dof && a.behind_front == b.behind_front && a.y_offset == b.y_offset;
  }
  if (!same)
    throw ConfigError("vehicle", "a drawn vehicle must keep the layout of " + vehicle_.name +
                                     " (its DOFs, wheels, axle positions and track widths)");
  VehicleVariant v = BuildVariant(combined, static_table_ != nullptr);
  if (v.step.M.empty() != own_.step.M.empty())
    throw ConfigError("vehicle", "a drawn vehicle must keep the pattern of " + vehicle_.name +
                                     "'s mass matrix (diagonal or coupled by a hitch)");
  return v;
}

double Crossing::Approach(double speed) const { return traffic_.Approach(speed, solver_); }

long Crossing::StepCount(double speed) const {
  const CrossingTables& tab = *tables_;
  const double steps = traffic_.Steps(speed, Approach(speed), tab.extent, solver_.dt, solver_.tail);
  // Computed in double and bounded before the cast: a speed of 1e-300 must not wrap around.
  if (!(steps >= 1 && steps <= limits::kMaxSteps)) return -1;
  return static_cast<long>(steps);
}

void Crossing::StaticEffects(double front_x, double* w_points, double* w_contacts,
                             double* forces) const {
  StaticEffects(own_, front_x, w_points, w_contacts, forces);
}

void Crossing::StaticGeometryAt(double front_x, StaticGeometry* geo) const {
  const CrossingTables& tab = *tables_;
  geo->phi.assign(static_cast<std::size_t>(tab.nc) * tab.nm, 0.0);
  geo->on.clear();
  geo->mesh.assign(tab.nc, MeshPoint{});
  std::vector<double> dphi(tab.nm);
  const double v = traffic_.design_speed();
  std::vector<double> fronts(traffic_.vehicles().size());
  traffic_.FrontsAt(front_x, v, Approach(v), fronts.data());
  for (int k = 0; k < tab.nc; ++k) {
    const double x =
        std::fma(tab.sign[k], fronts[tab.vehicle_of[k]] - tab.behind[k], tab.origin[k]) -
        tab.start[k];
    if (x > 0 && x < tab.length) {
      geo->mesh[k] = tab.mesh->At(x);
      tab.tracks[tab.track_of[k]].Evaluate(
          geo->mesh[k], &geo->phi[static_cast<std::size_t>(k) * tab.nm], dphi.data());
      geo->on.push_back(k);
    }
  }
}

double Crossing::StaticFlexibility(const StaticGeometry& geo, int j, int k) const {
  const CrossingTables& tab = *tables_;
  // Full static flexibility between the wheels: kept modes plus the residual.
  const std::vector<double>& phi = geo.phi;
  double g =
      tab.contact_residual.Evaluate(tab.track_of[j], geo.mesh[j], tab.track_of[k], geo.mesh[k]);
  for (int n = 0; n < tab.nm; ++n) g += phi[j * tab.nm + n] * phi[k * tab.nm + n] / tab.omega2[n];
  return g;
}

void Crossing::StaticValues(const StaticGeometry& geo, const double* P, double* w_points) const {
  const CrossingTables& tab = *tables_;
  // The deck's static modal coordinates q_n = -sum_k phi_kn P_k / omega_n^2, then every effect.
  const std::vector<double>& phi = geo.phi;
  std::vector<double> q(tab.nm, 0.0);
  for (int k : geo.on) {
    for (int n = 0; n < tab.nm; ++n) q[n] -= phi[k * tab.nm + n] * P[k] / tab.omega2[n];
  }
  for (int p = 0; p < tab.no; ++p) {
    double w = 0;
    for (int n = 0; n < tab.nm; ++n)
      w += tab.output_modes[static_cast<std::size_t>(p) * tab.nm + n] * q[n];
    w_points[p] = w;
  }
  // tab.output_modes holds c_n - omega_n^2 mu_n for the effects with inertia (the time loop adds
  // mu_n f_n, f_n the modal load); at rest f_n = omega_n^2 q_n, so the static value is c_n q_n.
  for (std::size_t i = 0; i < tab.inertia_rows.size(); ++i) {
    for (int n = 0; n < tab.nm; ++n)
      w_points[tab.inertia_rows[i]] += tab.inertia_modes[i * tab.nm + n] * tab.omega2[n] * q[n];
  }
  std::vector<double> res(tab.no);
  for (int k : geo.on) {
    tab.residual_tracks[tab.track_of[k]].EvaluateValues(geo.mesh[k], res.data());
    for (int p = 0; p < tab.no; ++p) w_points[p] -= res[p] * P[k];
    // The loads on the elements an end-force effect is taken over (effects.hpp).
    for (std::size_t t = 0; t < tab.load_terms.size(); ++t) {
      const CrossingTables::LoadTerm& lt = tab.load_terms[t];
      if (geo.mesh[k].element != lt.element) continue;
      w_points[lt.effect] += lt.sign * geo.mesh[k].n[lt.local] *
                             tab.psi_at_track[t * tab.tracks_count + tab.track_of[k]] * P[k];
    }
  }
}

void Crossing::StaticEffects(const VehicleVariant& variant, double front_x, double* w_points,
                             double* w_contacts, double* forces) const {
  const CrossingTables& tab = *tables_;
  // (I + S G) P = W with G_jk the full static flexibility between the wheels on the deck.
  StaticGeometry geo;
  StaticGeometryAt(front_x, &geo);
  std::vector<double> A(static_cast<std::size_t>(tab.nc) * tab.nc, 0.0), P(variant.W);
  for (int j = 0; j < tab.nc; ++j) A[j * tab.nc + j] = 1.0;
  for (int j : geo.on) {
    for (int k : geo.on) {
      const double g = StaticFlexibility(geo, j, k);
      for (int i = 0; i < tab.nc; ++i) A[i * tab.nc + k] += variant.S(i, j) * g;
    }
  }
  SolveSmall(tab.nc, A.data(), P.data());
  StaticValues(geo, P.data(), w_points);
  if (forces) std::copy(P.begin(), P.end(), forces);
  if (w_contacts) {
    for (int j = 0; j < tab.nc; ++j) w_contacts[j] = 0;
    for (int j : geo.on) {
      double w = 0;
      for (int k : geo.on) w -= StaticFlexibility(geo, j, k) * P[k];
      w_contacts[j] = w;
    }
  }
}

long Crossing::StaticPositions(double* begin, double* end) const {
  const CrossingTables& tab = *tables_;
  const double v = traffic_.design_speed();
  traffic_.LeaderRange(v, Approach(v), tab.extent, begin, end);
  return static_cast<long>(std::ceil((*end - *begin) / solver_.static_step));
}

void Crossing::TabulateStatics() {
  const CrossingTables& tab = *tables_;
  auto table = std::make_shared<StaticTable>();
  double begin = 0, end = 0;
  const long count = StaticPositions(&begin, &end);
  const std::size_t n2 = static_cast<std::size_t>(tab.nc) * tab.nc,
                    ne = static_cast<std::size_t>(tab.no) * tab.nc;
  table->positions = count + 1;
  table->flex.assign(table->positions * n2, 0.0);
  table->influence.assign(table->positions * ne, 0.0);
  table->on.assign(table->positions * tab.nc, 0);
  StaticGeometry geo;
  std::vector<double> unit(tab.nc, 0.0), w(tab.no);
  for (long i = 0; i <= count; ++i) {
    StaticGeometryAt(std::min(end, begin + i * solver_.static_step), &geo);
    double* flex = &table->flex[i * n2];
    double* infl = &table->influence[i * ne];
    for (int j : geo.on) {
      table->on[i * tab.nc + j] = 1;
      for (int k : geo.on) flex[j * tab.nc + k] = StaticFlexibility(geo, j, k);
      unit[j] = 1.0;
      StaticValues(geo, unit.data(), w.data());
      unit[j] = 0.0;
      for (int p = 0; p < tab.no; ++p) infl[p * tab.nc + j] = w[p];
    }
  }
  static_table_ = std::move(table);
}

void Crossing::StaticFromTable(const VehicleVariant& variant, long i, double* w_points,
                               double* w_contacts, std::vector<double>* scratch) const {
  const CrossingTables& tab = *tables_;
  const StaticTable& t = *static_table_;
  const std::size_t n2 = static_cast<std::size_t>(tab.nc) * tab.nc;
  const double* flex = &t.flex[i * n2];
  const double* infl = &t.influence[i * static_cast<std::size_t>(tab.no) * tab.nc];
  const char* on = &t.on[i * tab.nc];
  // The system and the forces as StaticEffects makes them (the same flexibilities, in the same
  // order); the effects as the tabulated linear map of the forces.
  scratch->assign(n2 + tab.nc, 0.0);
  double* A = scratch->data();
  double* P = A + n2;
  std::copy(variant.W.begin(), variant.W.end(), P);
  for (int j = 0; j < tab.nc; ++j) A[j * tab.nc + j] = 1.0;
  for (int j = 0; j < tab.nc; ++j) {
    if (!on[j]) continue;
    for (int k = 0; k < tab.nc; ++k) {
      if (!on[k]) continue;
      const double g = flex[j * tab.nc + k];
      for (int r = 0; r < tab.nc; ++r) A[r * tab.nc + k] += variant.S(r, j) * g;
    }
  }
  SolveSmall(tab.nc, A, P);
  for (int p = 0; p < tab.no; ++p) {
    double w = 0;
    for (int k = 0; k < tab.nc; ++k) w += infl[p * tab.nc + k] * P[k];
    w_points[p] = w;
  }
  for (int j = 0; j < tab.nc; ++j) {
    double w = 0;
    for (int k = 0; k < tab.nc; ++k) w -= flex[j * tab.nc + k] * P[k];
    w_contacts[j] = on[j] ? w : 0.0;
  }
}

void Crossing::ComputeStaticReference(VehicleVariant* variant, bool tabulated) const {
  const CrossingTables& tab = *tables_;
  StaticReference& ref = variant->statics;
  ref.step = solver_.static_step;
  ref.max.assign(tab.no, -std::numeric_limits<double>::infinity());
  ref.min.assign(tab.no, std::numeric_limits<double>::infinity());
  ref.w_max_abs.assign(tab.no, 0.0);
  ref.at_front_x.assign(tab.no, 0.0);
  double begin = 0, end = 0;
  const long count = StaticPositions(&begin, &end);
  if (tabulated && count + 1 != static_table_->positions)
    throw std::logic_error("the static table was made for other positions");
  std::vector<double> w(tab.no), wc(tab.nc), scratch;
  for (long i = 0; i <= count; ++i) {
    const double x = std::min(end, begin + i * ref.step);
    if (tabulated)
      StaticFromTable(*variant, i, w.data(), wc.data(), &scratch);
    else
      StaticEffects(*variant, x, w.data(), wc.data());
    for (int p = 0; p < tab.no; ++p) {
      ref.max[p] = std::max(ref.max[p], w[p]);
      ref.min[p] = std::min(ref.min[p], w[p]);
      if (std::abs(w[p]) > ref.w_max_abs[p]) {
        ref.w_max_abs[p] = std::abs(w[p]);
        ref.at_front_x[p] = x;
      }
      if (tab.is_deflection[p]) ref.w_scale = std::max(ref.w_scale, std::abs(w[p]));
    }
    for (int j = 0; j < tab.nc; ++j) ref.w_scale = std::max(ref.w_scale, std::abs(wc[j]));
  }
  // Post-condition: a DAF divides by these, so each must be a positive, finite number.
  for (int p = 0; p < tab.no; ++p) {
    if (!(ref.w_max_abs[p] > 0) || !std::isfinite(ref.w_max_abs[p]))
      throw ConfigError("effects[" + std::to_string(p) + "]",
                        "the quasi-static reference of " + effects_[p].label + " is " +
                            Num(ref.w_max_abs[p]) + " " + Info(effects_[p].kind).unit +
                            ": no DAF can be formed there");
  }
  if (!(ref.w_scale > 0) || !std::isfinite(ref.w_scale))
    throw ConfigError("vehicle", "the quasi-static response of the deck is " + Num(ref.w_scale) +
                                     " m: no DAF can be formed");
}

std::shared_ptr<Crossing> MakeCrossing(const CaseConfig& config, std::shared_ptr<const Deck> deck,
                                       const VehicleConfig& vehicle, double path_y) {
  return std::make_shared<Crossing>(std::move(deck),
                                    config.TrafficFor(vehicle, path_y, config.run.speed_kmh),
                                    config.effects, config.solver, config.contact);
}

}  // namespace bridgemc

#include "crossing.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "config_error.hpp"
#include "limits.hpp"
#include "motion.hpp"
#include "small_solve.hpp"
#include "validation.hpp"

namespace bridgemc {

Crossing::Crossing(std::shared_ptr<const DeckModes> deck, VehicleModel vehicle, double path_y,
                   std::vector<EffectConfig> effects, SolverConfig solver, ContactConfig contact)
    : Crossing(std::move(deck), Traffic(std::move(vehicle), path_y), std::move(effects), solver,
               contact) {}

Crossing::Crossing(std::shared_ptr<const DeckModes> deck, Traffic traffic,
                   std::vector<EffectConfig> effects, SolverConfig solver, ContactConfig contact)
    : deck_(std::move(deck)),
      traffic_(std::move(traffic)),
      effects_(std::move(effects)),
      solver_(solver),
      contact_(contact) {
  RequireValid(solver_);
  RequireValid(contact_);
  if (solver_.approach_auto) traffic_.ComputeRunUps();
  vehicle_ = CombineVehicles(traffic_, &vehicle_of_);
  path_y_ = traffic_.vehicles()[0].path_y;
  nm_ = deck_->count();
  nv_ = vehicle_.dof_count();
  nc_ = vehicle_.contact_count();
  no_ = static_cast<int>(effects_.size());
  for (const EffectConfig& e : effects_) {
    is_deflection_.push_back(e.kind == EffectKind::kDeflection);
    if (e.kind == EffectKind::kDeflection) points_.push_back({e.label, e.x, e.y});
  }
  contact_width_ = nc_ <= 8 ? 8 : nc_ <= 16 ? 16 : nc_;
  length_ = deck_->length();
  // Vehicles of one lane keep their order (a traffic placed for one speed: its design speed).
  if (traffic_.speed_dependent())
    traffic_.RequireOrder(traffic_.design_speed(),
                          traffic_.Approach(traffic_.design_speed(), solver_), length_);
  const double b = deck_->width();

  // Newmark constants (general gamma, beta; the defaults give the average acceleration rule).
  const double dt = solver_.dt, g = solver_.newmark_gamma, be = solver_.newmark_beta;
  a0_ = 1 / (be * dt * dt);
  a1_ = g / (be * dt);
  a2_ = 1 / (be * dt);
  a3_ = 1 / (2 * be) - 1;
  a4_ = g / be - 1;
  a5_ = dt / 2 * (g / be - 2);

  // The effects as functionals of the static basis (effects.hpp).
  const StaticBasis& statics = deck_->statics();
  const EffectFunctionals functionals = CompileEffects(statics, deck_->config(), effects_);
  const Eigen::MatrixXd& G = functionals.G;

  // Contacts and the wheel tracks they run on (one ModeTrack per distinct y).
  std::vector<double> track_y;
  for (int k = 0; k < nc_; ++k) {
    const VehicleContact& c = vehicle_.contacts[k];
    const PlacedVehicle& pv = traffic_.vehicles()[vehicle_of_[k]];
    const double y_wheel = pv.path_y + c.y_offset;
    if (y_wheel < -1e-9 || y_wheel > b + 1e-9) {
      std::ostringstream m;
      m << "wheel " << c.label << " runs at y = " << y_wheel << " m, off the deck (0 <= y <= " << b
        << "); move the load path or narrow the track";
      throw ConfigError("load path y = " + std::to_string(pv.path_y), m.str());
    }
    const double y = std::clamp(y_wheel, 0.0, b);
    behind_.push_back(c.behind_front);
    dof_.push_back(c.dof);
    road_of_.push_back(2 * pv.lane + (c.y_offset >= 0 ? 0 : 1));
    int t = 0;
    while (t < static_cast<int>(track_y.size()) && std::abs(track_y[t] - y) > 1e-12) ++t;
    if (t == static_cast<int>(track_y.size())) {
      track_y.push_back(y);
      tracks_.push_back(deck_->Track(y));
      residual_tracks_.push_back(solver_.static_correction ? deck_->ResidualTrack(G, y)
                                                           : deck_->ZeroTrack(no_, y));
    }
    track_of_.push_back(t);
  }

  contact_residual_ = ResidualCoupling(*deck_, track_y, solver_.static_correction);

  // Load terms, with their transverse weight at every wheel track; inertia terms.
  tracks_count_ = static_cast<int>(track_y.size());
  for (const auto& t : functionals.loads) {
    load_terms_.push_back({t.effect, t.element, t.local, t.sign});
    for (double y : track_y) psi_at_track_.push_back(statics.Transverse(t.psi, y));
  }
  // The terms of each element, as index ranges (a wheel visits only its element's terms).
  const int elements = deck_->beam().element_count();
  terms_of_element_.assign(static_cast<std::size_t>(elements) + 1, 0);
  for (const auto& t : load_terms_)
    if (t.element >= 0 && t.element < elements) ++terms_of_element_[t.element + 1];
  for (int e = 0; e < elements; ++e) terms_of_element_[e + 1] += terms_of_element_[e];
  {
    std::vector<int> fill(terms_of_element_.begin(), terms_of_element_.end() - 1);
    element_terms_.assign(static_cast<std::size_t>(terms_of_element_.back()), 0);
    for (std::size_t i = 0; i < load_terms_.size(); ++i) {
      const int e = load_terms_[i].element;
      if (e >= 0 && e < elements) element_terms_[fill[e]++] = static_cast<int>(i);
    }
  }
  const double xi = deck_->config().damping_ratio;
  for (int n = 0; n < nm_; ++n) {
    const double w = deck_->omega()(n);
    const double c = 2 * xi * w;
    const double inv = 1 / (w * w + a1_ * c + a0_);
    omega2_.push_back(w * w);
    inv_d_.push_back(inv);
    damp_.push_back(c);
    pred_q_.push_back((a0_ + a1_ * c) * inv);
    pred_qd_.push_back((a2_ + a4_ * c) * inv);
    pred_qdd_.push_back((a3_ + a5_ * c) * inv);
  }

  // The effects' modal coefficients, and the inertia (with modal damping) of those taken as end
  // forces: Newmark's step satisfies each mode's equation of motion at every step,
  // q'' + 2 xi w q' = -w^2 q - sum_k phi_n(x_k) P_k, so mu (q'' + 2 xi w q') is -w^2 mu q, folded
  // into the modal coefficients, plus -(sum_n mu_n phi_n(x_k)) P_k per wheel, which Kinematics
  // folds into the wheels' coefficients: no work per lane.
  const Eigen::MatrixXd C = deck_->ModalCoefficients(G);                            // no x nm
  const Eigen::MatrixXd Mu = functionals.Mass.transpose() * deck_->static_modes();  // no x nm
  for (int e = 0; e < no_; ++e) {
    if (functionals.Mass.col(e).cwiseAbs().maxCoeff() > 0) inertia_rows_.push_back(e);
  }
  const int ni = static_cast<int>(inertia_rows_.size());
  inertia_modes_.assign(static_cast<std::size_t>(ni) * nm_, 0.0);
  output_modes_.assign(static_cast<std::size_t>(no_) * nm_, 0.0);
  for (int p = 0; p < no_; ++p)
    for (int n = 0; n < nm_; ++n) output_modes_[static_cast<std::size_t>(p) * nm_ + n] = C(p, n);
  for (int i = 0; i < ni; ++i) {
    for (int n = 0; n < nm_; ++n) {
      const double mu = Mu(inertia_rows_[i], n);
      inertia_modes_[static_cast<std::size_t>(i) * nm_ + n] = mu;
      output_modes_[static_cast<std::size_t>(inertia_rows_[i]) * nm_ + n] -= omega2_[n] * mu;
    }
  }
  output_modes_T_.assign(output_modes_.size(), 0.0);
  for (int p = 0; p < no_; ++p)
    for (int n = 0; n < nm_; ++n)
      output_modes_T_[static_cast<std::size_t>(n) * no_ + p] =
          output_modes_[static_cast<std::size_t>(p) * nm_ + n];
  // What the time loop reads per wheel: along each wheel track, the residual flexibility of
  // every effect plus, for the effects with inertia, x -> sum_n mu_n phi_n(x, y_track). Both are
  // Hermite cubics on the mesh, so one table evaluates them together (4 multiply-adds per effect
  // and wheel instead of a product over the modes per step).
  for (std::size_t t = 0; t < tracks_.size(); ++t) {
    Eigen::MatrixXd dofs = residual_tracks_[t].dofs();
    const Eigen::MatrixXd& modes = tracks_[t].dofs();  // nm x ndof
    for (int i = 0; i < ni; ++i) {
      for (int n = 0; n < nm_; ++n)
        dofs.row(inertia_rows_[i]) +=
            inertia_modes_[static_cast<std::size_t>(i) * nm_ + n] * modes.row(n);
    }
    // Stored negated: the time loop wants -(r + sum mu phi), the wheels' coefficient (negres).
    step_tracks_.emplace_back(residual_tracks_[t].beam(), -dofs, tracks_[t].y());
  }

  own_ = BuildVariant(vehicle_);
}

VehicleVariant Crossing::BuildVariant(const VehicleModel& vehicle, bool tabulated) const {
  VehicleVariant v;
  for (const VehicleContact& c : vehicle.contacts) {
    v.k.push_back(c.k_tyre);
    v.c.push_back(c.c_tyre);
    v.kh.push_back(c.k_tyre + a1_ * c.c_tyre);
    v.W.push_back(c.static_load);
    v.w_ref = std::max(v.w_ref, c.static_load);
  }
  const Eigen::MatrixXd E = vehicle.ContactMap();
  Eigen::MatrixXd Fv = Eigen::MatrixXd::Zero(nc_, nc_);
  auto row_major = [](const Eigen::MatrixXd& m) {
    std::vector<double> v(static_cast<std::size_t>(m.rows()) * m.cols());
    for (int i = 0; i < m.rows(); ++i)
      for (int j = 0; j < m.cols(); ++j) v[static_cast<std::size_t>(i) * m.cols() + j] = m(i, j);
    return v;
  };
  if (nv_ > 0) {
    const Eigen::MatrixXd Khat = vehicle.K + a1_ * vehicle.C + a0_ * vehicle.M;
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
    v.S = Eigen::MatrixXd::Zero(nc_, nc_);
  }
  v.step.Fv = row_major(Fv);
  const Eigen::VectorXd FW = Fv * Eigen::Map<const Eigen::VectorXd>(v.W.data(), nc_);
  v.step.FW.assign(FW.data(), FW.data() + FW.size());
  v.step.Av.assign(static_cast<std::size_t>(nc_) * nc_, 0.0);
  for (int j = 0; j < nc_; ++j) {
    for (int k = 0; k < nc_; ++k)
      v.step.Av[j * nc_ + k] = (j == k ? 1.0 : 0.0) + v.kh[j] * Fv(j, k);
  }
  v.step.Av_lu = v.step.Av;
  v.step.Av_piv.assign(nc_, 0);
  v.step.Av_regular = FactorLU(nc_, v.step.Av_lu.data(), v.step.Av_piv.data());
  ComputeStaticReference(&v, tabulated);
  return v;
}

VehicleVariant Crossing::MakeVariant(const std::vector<VehicleModel>& vehicles) const {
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
  bool same =
      combined.dof_count() == nv_ && combined.contact_count() == nc_ && vehicle_of == vehicle_of_;
  for (int k = 0; same && k < nc_; ++k) {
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
  const double steps = traffic_.Steps(speed, Approach(speed), length_, solver_.dt, solver_.tail);
  // Computed in double and bounded before the cast: a speed of 1e-300 must not wrap around.
  if (!(steps >= 1 && steps <= limits::kMaxSteps)) return -1;
  return static_cast<long>(steps);
}

void Crossing::StaticEffects(double front_x, double* w_points, double* w_contacts,
                             double* forces) const {
  StaticEffects(own_, front_x, w_points, w_contacts, forces);
}

void Crossing::StaticGeometryAt(double front_x, StaticGeometry* geo) const {
  geo->phi.assign(static_cast<std::size_t>(nc_) * nm_, 0.0);
  geo->on.clear();
  geo->mesh.assign(nc_, MeshPoint{});
  std::vector<double> dphi(nm_);
  const double v = traffic_.design_speed();
  std::vector<double> fronts(traffic_.vehicles().size());
  traffic_.FrontsAt(front_x, v, Approach(v), fronts.data());
  for (int k = 0; k < nc_; ++k) {
    const double x = fronts[vehicle_of_[k]] - behind_[k];
    if (x > 0 && x < length_) {
      geo->mesh[k] = deck_->beam().At(x);
      tracks_[track_of_[k]].Evaluate(geo->mesh[k], &geo->phi[static_cast<std::size_t>(k) * nm_],
                                     dphi.data());
      geo->on.push_back(k);
    }
  }
}

double Crossing::StaticFlexibility(const StaticGeometry& geo, int j, int k) const {
  // Full static flexibility between the wheels: kept modes plus the residual.
  const std::vector<double>& phi = geo.phi;
  double g = contact_residual_.Evaluate(track_of_[j], geo.mesh[j], track_of_[k], geo.mesh[k]);
  for (int n = 0; n < nm_; ++n) g += phi[j * nm_ + n] * phi[k * nm_ + n] / omega2_[n];
  return g;
}

void Crossing::StaticValues(const StaticGeometry& geo, const double* P, double* w_points) const {
  // The deck's static modal coordinates q_n = -sum_k phi_kn P_k / omega_n^2, then every effect.
  const std::vector<double>& phi = geo.phi;
  std::vector<double> q(nm_, 0.0);
  for (int k : geo.on) {
    for (int n = 0; n < nm_; ++n) q[n] -= phi[k * nm_ + n] * P[k] / omega2_[n];
  }
  for (int p = 0; p < no_; ++p) {
    double w = 0;
    for (int n = 0; n < nm_; ++n) w += output_modes_[static_cast<std::size_t>(p) * nm_ + n] * q[n];
    w_points[p] = w;
  }
  // output_modes_ holds c_n - omega_n^2 mu_n for the effects with inertia (the time loop adds
  // mu_n f_n, f_n the modal load); at rest f_n = omega_n^2 q_n, so the static value is c_n q_n.
  for (std::size_t i = 0; i < inertia_rows_.size(); ++i) {
    for (int n = 0; n < nm_; ++n)
      w_points[inertia_rows_[i]] += inertia_modes_[i * nm_ + n] * omega2_[n] * q[n];
  }
  std::vector<double> res(no_);
  for (int k : geo.on) {
    residual_tracks_[track_of_[k]].EvaluateValues(geo.mesh[k], res.data());
    for (int p = 0; p < no_; ++p) w_points[p] -= res[p] * P[k];
    // The loads on the elements an end-force effect is taken over (effects.hpp).
    for (std::size_t t = 0; t < load_terms_.size(); ++t) {
      const LoadTerm& lt = load_terms_[t];
      if (geo.mesh[k].element != lt.element) continue;
      w_points[lt.effect] += lt.sign * geo.mesh[k].n[lt.local] *
                             psi_at_track_[t * tracks_count_ + track_of_[k]] * P[k];
    }
  }
}

void Crossing::StaticEffects(const VehicleVariant& variant, double front_x, double* w_points,
                             double* w_contacts, double* forces) const {
  // (I + S G) P = W with G_jk the full static flexibility between the wheels on the deck.
  StaticGeometry geo;
  StaticGeometryAt(front_x, &geo);
  std::vector<double> A(static_cast<std::size_t>(nc_) * nc_, 0.0), P(variant.W);
  for (int j = 0; j < nc_; ++j) A[j * nc_ + j] = 1.0;
  for (int j : geo.on) {
    for (int k : geo.on) {
      const double g = StaticFlexibility(geo, j, k);
      for (int i = 0; i < nc_; ++i) A[i * nc_ + k] += variant.S(i, j) * g;
    }
  }
  SolveSmall(nc_, A.data(), P.data());
  StaticValues(geo, P.data(), w_points);
  if (forces) std::copy(P.begin(), P.end(), forces);
  if (w_contacts) {
    for (int j = 0; j < nc_; ++j) w_contacts[j] = 0;
    for (int j : geo.on) {
      double w = 0;
      for (int k : geo.on) w -= StaticFlexibility(geo, j, k) * P[k];
      w_contacts[j] = w;
    }
  }
}

long Crossing::StaticPositions(double* begin, double* end) const {
  const double v = traffic_.design_speed();
  traffic_.LeaderRange(v, Approach(v), length_, begin, end);
  return static_cast<long>(std::ceil((*end - *begin) / solver_.static_step));
}

void Crossing::TabulateStatics() {
  auto table = std::make_shared<StaticTable>();
  double begin = 0, end = 0;
  const long count = StaticPositions(&begin, &end);
  const std::size_t n2 = static_cast<std::size_t>(nc_) * nc_,
                    ne = static_cast<std::size_t>(no_) * nc_;
  table->positions = count + 1;
  table->flex.assign(table->positions * n2, 0.0);
  table->influence.assign(table->positions * ne, 0.0);
  table->on.assign(table->positions * nc_, 0);
  StaticGeometry geo;
  std::vector<double> unit(nc_, 0.0), w(no_);
  for (long i = 0; i <= count; ++i) {
    StaticGeometryAt(std::min(end, begin + i * solver_.static_step), &geo);
    double* flex = &table->flex[i * n2];
    double* infl = &table->influence[i * ne];
    for (int j : geo.on) {
      table->on[i * nc_ + j] = 1;
      for (int k : geo.on) flex[j * nc_ + k] = StaticFlexibility(geo, j, k);
      unit[j] = 1.0;
      StaticValues(geo, unit.data(), w.data());
      unit[j] = 0.0;
      for (int p = 0; p < no_; ++p) infl[p * nc_ + j] = w[p];
    }
  }
  static_table_ = std::move(table);
}

void Crossing::StaticFromTable(const VehicleVariant& variant, long i, double* w_points,
                               double* w_contacts, std::vector<double>* scratch) const {
  const StaticTable& t = *static_table_;
  const std::size_t n2 = static_cast<std::size_t>(nc_) * nc_;
  const double* flex = &t.flex[i * n2];
  const double* infl = &t.influence[i * static_cast<std::size_t>(no_) * nc_];
  const char* on = &t.on[i * nc_];
  // The system and the forces as StaticEffects makes them (the same flexibilities, in the same
  // order); the effects as the tabulated linear map of the forces.
  scratch->assign(n2 + nc_, 0.0);
  double* A = scratch->data();
  double* P = A + n2;
  std::copy(variant.W.begin(), variant.W.end(), P);
  for (int j = 0; j < nc_; ++j) A[j * nc_ + j] = 1.0;
  for (int j = 0; j < nc_; ++j) {
    if (!on[j]) continue;
    for (int k = 0; k < nc_; ++k) {
      if (!on[k]) continue;
      const double g = flex[j * nc_ + k];
      for (int r = 0; r < nc_; ++r) A[r * nc_ + k] += variant.S(r, j) * g;
    }
  }
  SolveSmall(nc_, A, P);
  for (int p = 0; p < no_; ++p) {
    double w = 0;
    for (int k = 0; k < nc_; ++k) w += infl[p * nc_ + k] * P[k];
    w_points[p] = w;
  }
  for (int j = 0; j < nc_; ++j) {
    double w = 0;
    for (int k = 0; k < nc_; ++k) w -= flex[j * nc_ + k] * P[k];
    w_contacts[j] = on[j] ? w : 0.0;
  }
}

void Crossing::ComputeStaticReference(VehicleVariant* variant, bool tabulated) const {
  StaticReference& ref = variant->statics;
  ref.step = solver_.static_step;
  ref.max.assign(no_, -std::numeric_limits<double>::infinity());
  ref.min.assign(no_, std::numeric_limits<double>::infinity());
  ref.w_max_abs.assign(no_, 0.0);
  ref.at_front_x.assign(no_, 0.0);
  double begin = 0, end = 0;
  const long count = StaticPositions(&begin, &end);
  if (tabulated && count + 1 != static_table_->positions)
    throw std::logic_error("the static table was made for other positions");
  std::vector<double> w(no_), wc(nc_), scratch;
  for (long i = 0; i <= count; ++i) {
    const double x = std::min(end, begin + i * ref.step);
    if (tabulated)
      StaticFromTable(*variant, i, w.data(), wc.data(), &scratch);
    else
      StaticEffects(*variant, x, w.data(), wc.data());
    for (int p = 0; p < no_; ++p) {
      ref.max[p] = std::max(ref.max[p], w[p]);
      ref.min[p] = std::min(ref.min[p], w[p]);
      if (std::abs(w[p]) > ref.w_max_abs[p]) {
        ref.w_max_abs[p] = std::abs(w[p]);
        ref.at_front_x[p] = x;
      }
      if (is_deflection_[p]) ref.w_scale = std::max(ref.w_scale, std::abs(w[p]));
    }
    for (int j = 0; j < nc_; ++j) ref.w_scale = std::max(ref.w_scale, std::abs(wc[j]));
  }
  // Post-condition: a DAF divides by these, so each must be a positive, finite number.
  for (int p = 0; p < no_; ++p) {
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

void BatchWorkspace::Prepare(const Crossing& c, int width, bool each_lane) {
  const int ni = static_cast<int>(c.inertia_rows_.size());
  if (nm_ == c.nm_ && nv_ == c.nv_ && nc_ == c.nc_ && no_ == c.no_ && width_ == width &&
      cw_ == c.contact_width_ && ni_ == ni && each_lane_ == each_lane)
    return;
  each_lane_ = each_lane;
  cw_ = c.contact_width_;
  ni_ = ni;
  nm_ = c.nm_, nv_ = c.nv_, nc_ = c.nc_, no_ = c.no_, width_ = width;
  const std::size_t nc = static_cast<std::size_t>(nc_), nm = static_cast<std::size_t>(nm_);
  Geometry& g = geometry_;
  g.x.assign(nc, 0.0);
  g.on.assign(nc, 0);
  g.mesh.assign(nc, MeshPoint{});
  const std::size_t cw = static_cast<std::size_t>(c.contact_width_);
  for (auto* v : {&g.phiT, &g.psiT, &g.phibarT}) v->assign(cw * nm, 0.0);
  g.negpb.assign(nc * nm, 0.0);
  g.negres.assign(nc * static_cast<std::size_t>(no_), 0.0);
  for (auto* v : {&g.R, &g.negGT, &g.A, &g.LU}) v->assign(nc * nc, 0.0);
  for (auto* v : {&g.G, &g.H}) v->assign(nc * cw, 0.0);
  g.piv.assign(nc, 0);
  for (auto* m : {&deck_.q, &deck_.qd, &deck_.qdd, &deck_.qt, &deck_.ud, &deck_.qn})
    m->Resize(nm_, width);
  for (auto* m :
       {&vehicle_.Z, &vehicle_.Zd, &vehicle_.Zdd, &vehicle_.Zt, &vehicle_.uv, &vehicle_.tmp})
    m->Resize(nv_, width);
  ContactState& k = contact_;
  for (auto* m : {&k.r, &k.rp, &k.wt, &k.wxt, &k.wu, &k.b, &k.P, &k.Pn, &k.w, &k.w_res, &k.dP,
                  &k.p_max, &k.p_min, &k.p_sum, &k.p_sum2})
    m->Resize(nc_, width);
  k.active.assign(nc * width, 1);
  k.lift.assign(nc * width, 0);
  k.A.assign(nc * nc, 0.0);
  k.x.assign(nc, 0.0);
  for (auto* m : {&output_.value, &output_.max, &output_.min, &output_.max_abs, &output_.t_max})
    m->Resize(no_, width);
  for (auto* m : {&tyres_.k, &tyres_.c, &tyres_.kh, &tyres_.W, &tyres_.base, &tyres_.cv})
    m->Resize(nc_, width);
  LaneVehicles& lv = lane_vehicles_;
  const int nv = each_lane ? nv_ : 0, ncl = each_lane ? nc_ : 0;
  for (auto* m : {&lv.Kinv, &lv.C, &lv.M, &lv.Minv}) m->Resize(nv * nv, width);
  lv.BT.Resize(ncl * nv, width);
  lv.mass.Resize(nv, width);
  lv.A.assign(static_cast<std::size_t>(ncl) * ncl * width, 0.0);
  lv.LU = lv.A;
  lv.piv.assign(static_cast<std::size_t>(ncl) * width, 0);
  lv.regular.assign(each_lane ? width : 0, 1);

  lanes_.assign(width, LaneStatus{});
}

std::shared_ptr<Crossing> MakeCrossing(const CaseConfig& config,
                                       std::shared_ptr<const DeckModes> deck,
                                       const VehicleConfig& vehicle, double path_y) {
  return std::make_shared<Crossing>(std::move(deck), BuildVehicle(vehicle), path_y, config.effects,
                                    config.solver, config.contact);
}

}  // namespace bridgemc

#include "deck/ritz_plate.hpp"

#include "deck/moving_peaks.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "bridgemc/config_error.hpp"
#include "bridgemc/validation.hpp"

namespace bridgemc::internal {

namespace {

int KeptModeCount(const DeckConfig& c, const Eigen::VectorXd& hz) {
  const int available = static_cast<int>(hz.size());
  if (c.modes.fmax_hz > 0) {
    int n = 0;
    while (n < available && hz(n) <= c.modes.fmax_hz) ++n;
    if (n == 0)
      throw ConfigError("deck.modes.fmax_hz", "no mode lies below " + Num(c.modes.fmax_hz) +
                                                  " Hz (the lowest is at " + Num(hz(0)) + " Hz)");
    return n;
  }
  if (c.modes.count == 0)
    throw ConfigError("deck.modes", "left to the DAF tolerance but not chosen (ChooseSettings)");
  if (c.modes.count > available)
    throw ConfigError("deck.modes.count", std::to_string(c.modes.count) +
                                              " modes asked, the Ritz basis gives " +
                                              std::to_string(available));
  return c.modes.count;
}

}  // namespace

RitzPlate::RitzPlate(const DeckConfig& config)
    : config_(config),
      beam_(config.spans, config.basis.elements_per_span, config.basis.beam_modes),
      transverse_(config.width, config.basis.transverse_terms) {
  RequireValid(config);
  const int nx = beam_.count();
  const int ny = transverse_.count();
  const int n = nx * ny;

  // Stiffness of the Ritz basis from the strain energy density
  // 1/2 [D_x w_xx^2 + 2 nu_xy D_y w_xx w_yy + D_y w_yy^2 + 4 D_xy w_xy^2].
  // x-integrals: X_i X_j = delta, X_i'' X_j'' = lambda_i delta, X_i'' X_j = -(X_i' X_j') (the
  // boundary terms vanish because X = 0 at every support); y-integrals from TransverseBasis.
  const Eigen::VectorXd& lam = beam_.lambda();
  const Eigen::MatrixXd& a11 = beam_.slope_gram();
  const Eigen::MatrixXd& b2 = transverse_.curvature_gram();
  const Eigen::MatrixXd& b20 = transverse_.curvature_value();
  const Eigen::MatrixXd& b11 = transverse_.slope_gram();
  const double nuDy = config.nu_xy * config.D_y;
  Eigen::MatrixXd K(n, n);
  for (int i = 0; i < nx; ++i) {
    for (int j = 0; j < nx; ++j) {
      const double a0 = (i == j) ? 1.0 : 0.0;
      const double a2 = (i == j) ? lam(i) : 0.0;
      const double a20 = -a11(i, j);  // X_i'' X_j
      for (int k = 0; k < ny; ++k) {
        for (int l = 0; l < ny; ++l) {
          const double b0 = (k == l) ? 1.0 : 0.0;
          K(i * ny + k, j * ny + l) = config.D_x * a2 * b0 + config.D_y * a0 * b2(k, l) +
                                      nuDy * (a20 * b20(l, k) + a20 * b20(k, l)) +
                                      4 * config.D_xy * a11(i, j) * b11(k, l);
        }
      }
    }
  }
  // The input bounds keep K finite; a stiffness that is still not positive definite is a deck
  // the rigidities cannot hold (rounding with extreme ratios of D_x, D_y and D_xy).
  if (!K.allFinite())
    throw ConfigError("deck", "the Ritz stiffness is not finite; check the rigidities");
  if (Eigen::LLT<Eigen::MatrixXd>(K).info() != Eigen::Success)
    throw ConfigError("deck",
                      "the Ritz stiffness is not positive definite (the ratios of D_x, "
                      "D_y and D_xy are beyond what a double resolves)");
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(K);
  if (eig.info() != Eigen::Success)
    throw ConfigError("deck", "the eigenvalue solver did not converge on this deck");
  const double m = config.mass_per_area();
  const Eigen::VectorXd w2 = (eig.eigenvalues() / m).cwiseMax(0.0);
  all_hz_ = w2.cwiseSqrt() / (2 * std::numbers::pi);
  if (!all_hz_.allFinite() || !(all_hz_(0) > 0))
    throw ConfigError("deck", "the lowest natural frequency is " + Num(all_hz_(0)) +
                                  " Hz: the deck has no stiffness the model can resolve");
  const int kept = KeptModeCount(config, all_hz_);
  omega_ = w2.head(kept).cwiseSqrt();

  // Mass normalisation: the basis is orthonormal, so phi = c / sqrt(m) for unit-norm c.
  const Eigen::MatrixXd& nodal = beam_.nodal();
  const int ndof = static_cast<int>(nodal.rows());
  shape_.resize(ndof * ny, kept);
  for (int mode = 0; mode < kept; ++mode) {
    Eigen::VectorXd c = eig.eigenvectors().col(mode) / std::sqrt(m);
    Eigen::Index big = 0;
    c.cwiseAbs().maxCoeff(&big);
    if (c(big) < 0) c = -c;
    const Eigen::Map<const Eigen::MatrixXd> C(c.data(), ny, nx);  // C(k, i)
    const Eigen::MatrixXd S = nodal * C.transpose();              // ndof x ny
    for (int d = 0; d < ndof; ++d) {
      for (int k = 0; k < ny; ++k) shape_(d * ny + k, mode) = S(d, k);
    }
  }
  // The static solver, and the kept modes in its basis (the same Hermite DOFs along x; across,
  // R(j, k) is the dynamics' Legendre term k in the static basis's function j: the embedding for
  // Legendre terms, whose sums below are then exact copies (x 1 and x 0), the Hermite
  // interpolant for elements: transverse_basis.hpp).
  statics_ = std::make_unique<StaticBasis>(config, beam_, StaticTransverse(config));
  const int ks = statics_->terms();
  const Eigen::MatrixXd R = statics_->transverse().Represent(transverse_);
  static_modes_ = Eigen::MatrixXd::Zero(statics_->size(), kept);
  for (int mode = 0; mode < kept; ++mode)
    for (int d = 0; d < ndof; ++d)
      for (int j = 0; j < ks; ++j) {
        double v = 0;
        for (int k = 0; k < ny; ++k) v += R(j, k) * shape_(d * ny + k, mode);
        static_modes_(statics_->Index(d, j), mode) = v;
      }
  mass_static_modes_ = statics_->MassTimes(static_modes_);
}

void RitzPlate::Evaluate(double x, double y, double* phi, double* dphidx, double* dphidy) const {
  const int n = count();
  if (x < 0 || x > length()) {
    for (int i = 0; i < n; ++i) {
      phi[i] = 0;
      if (dphidx) dphidx[i] = 0;
      if (dphidy) dphidy[i] = 0;
    }
    return;
  }
  const int ny = transverse_.count();
  std::vector<double> yv(ny), yd(ny), ydd(ny);
  transverse_.Evaluate(y, yv.data(), yd.data(), ydd.data());
  int e;
  double s;
  beam_.Locate(x, &e, &s);
  const HermiteShape h = HermiteShape::At(s, beam_.element_length(e));
  for (int mode = 0; mode < n; ++mode) {
    double v = 0, vx = 0, vy = 0;
    for (int a = 0; a < 4; ++a) {
      const int d = 2 * e + a;
      double sy = 0, sdy = 0;
      for (int k = 0; k < ny; ++k) {
        sy += shape_(d * ny + k, mode) * yv[k];
        sdy += shape_(d * ny + k, mode) * yd[k];
      }
      v += h.n[a] * sy;
      vx += h.dn[a] * sy;
      vy += h.n[a] * sdy;
    }
    phi[mode] = v;
    if (dphidx) dphidx[mode] = vx;
    if (dphidy) dphidy[mode] = vy;
  }
}

double RitzPlate::Value(int mode, double x, double y) const {
  if (x < 0 || x > length()) return 0.0;
  const int ny = transverse_.count();
  std::vector<double> yv(ny);
  transverse_.Evaluate(y, yv.data(), nullptr, nullptr);
  int e;
  double s;
  beam_.Locate(x, &e, &s);
  const HermiteShape h = HermiteShape::At(s, beam_.element_length(e));
  double v = 0;
  for (int a = 0; a < 4; ++a) {
    const int d = 2 * e + a;
    double sy = 0;
    for (int k = 0; k < ny; ++k) sy += shape_(d * ny + k, mode) * yv[k];
    v += h.n[a] * sy;
  }
  return v;
}

void RitzPlate::Curvatures(int mode, double x, double y, double* wxx, double* wyy,
                           double* wxy) const {
  const int ny = transverse_.count();
  std::vector<double> yv(ny), yd(ny), ydd(ny);
  transverse_.Evaluate(y, yv.data(), yd.data(), ydd.data());
  int e;
  double s;
  beam_.Locate(std::clamp(x, 0.0, length()), &e, &s);
  const HermiteShape h = HermiteShape::At(s, beam_.element_length(e));
  double xx = 0, yy = 0, xy = 0;
  for (int a = 0; a < 4; ++a) {
    const int d = 2 * e + a;
    double sy = 0, sdy = 0, sddy = 0;
    for (int k = 0; k < ny; ++k) {
      const double c = shape_(d * ny + k, mode);
      sy += c * yv[k];
      sdy += c * yd[k];
      sddy += c * ydd[k];
    }
    xx += h.ddn[a] * sy;
    yy += h.n[a] * sddy;
    xy += h.dn[a] * sdy;
  }
  *wxx = xx;
  *wyy = yy;
  *wxy = xy;
}

ModeTrack RitzPlate::Track(double y) const {
  const int ny = transverse_.count();
  std::vector<double> yv(ny);
  transverse_.Evaluate(y, yv.data(), nullptr, nullptr);
  const int ndof = static_cast<int>(shape_.rows()) / ny;
  Eigen::MatrixXd dofs(count(), ndof);
  for (int mode = 0; mode < count(); ++mode) {
    for (int d = 0; d < ndof; ++d) {
      double sum = 0;
      for (int k = 0; k < ny; ++k) sum += shape_(d * ny + k, mode) * yv[k];
      dofs(mode, d) = sum;
    }
  }
  return ModeTrack(&beam_, std::move(dofs), y);
}

Eigen::MatrixXd RitzPlate::ModalCoefficients(const Eigen::MatrixXd& G) const {
  return CoefficientsOfResponse(statics_->Solve(G));
}

Eigen::MatrixXd RitzPlate::CoefficientsOfResponse(const Eigen::MatrixXd& U) const {
  Eigen::MatrixXd C = U.transpose() * mass_static_modes_;
  for (int n = 0; n < count(); ++n) C.col(n) *= omega_(n) * omega_(n);
  return C;
}

std::vector<ModeTrack> RitzPlate::ResidualTracks(const Eigen::MatrixXd& G,
                                                 const std::vector<double>& track_y) const {
  const StaticBasis& st = *statics_;
  const int ks = st.terms(), ndof = static_cast<int>(beam_.nodal().rows());
  const Eigen::MatrixXd U = st.Solve(G);  // the full static response's functional
  const Eigen::MatrixXd C = CoefficientsOfResponse(U);
  std::vector<ModeTrack> tracks;
  std::vector<double> Y(ks);
  for (double y : track_y) {
    st.transverse().Evaluate(y, Y.data(), nullptr, nullptr);
    const ModeTrack modes = Track(y);
    Eigen::MatrixXd dofs(G.cols(), ndof);
    for (int e = 0; e < G.cols(); ++e) {
      for (int d = 0; d < ndof; ++d) {
        double full = 0;
        for (int k = 0; k < ks; ++k) full += U(st.Index(d, k), e) * Y[k];
        double kept = 0;
        for (int n = 0; n < count(); ++n)
          kept += C(e, n) * modes.dof(n, d) / (omega_(n) * omega_(n));
        dofs(e, d) = full - kept;
      }
    }
    tracks.emplace_back(&beam_, std::move(dofs), y);
  }
  return tracks;
}

std::vector<Eigen::MatrixXd> RitzPlate::ResidualPairs(const std::vector<double>& track_y) const {
  const StaticBasis& st = *statics_;
  const int ks = st.terms(), ndof = static_cast<int>(beam_.nodal().rows());
  const int tracks = static_cast<int>(track_y.size());
  // Per line: a unit force at each of its Hermite DOFs, halfway solved (Z), and the modes on it.
  std::vector<Eigen::MatrixXd> Z;
  std::vector<Eigen::MatrixXd> T;  // nm x ndof, divided by omega for the kept part
  for (double y : track_y) {
    std::vector<double> Y(ks);
    st.transverse().Evaluate(y, Y.data(), nullptr, nullptr);
    Eigen::MatrixXd F = Eigen::MatrixXd::Zero(st.size(), ndof);
    for (int d = 0; d < ndof; ++d)
      for (int k = 0; k < ks; ++k) F(st.Index(d, k), d) = Y[k];
    Z.push_back(st.HalfSolve(F));
    const ModeTrack t = Track(y);
    Eigen::MatrixXd Tt(count(), ndof);
    for (int n = 0; n < count(); ++n)
      for (int d = 0; d < ndof; ++d) Tt(n, d) = t.dof(n, d) / omega_(n);
    T.push_back(std::move(Tt));
  }
  std::vector<Eigen::MatrixXd> pairs;
  for (int a = 0; a < tracks; ++a) {
    for (int b = a; b < tracks; ++b)
      pairs.push_back(Z[a].transpose() * Z[b] - T[a].transpose() * T[b]);
  }
  return pairs;
}

std::vector<std::vector<double>> RitzPlate::QuasiStaticPeaks(
    const std::vector<EffectConfig>& effects, const VehicleModel& vehicle,
    const std::vector<double>& paths_y, double step) const {
  // The quasi-static value of an effect under a unit load is an influence line u . f(x, y) +
  // lambda(x, y) with u the static response to the effect's functional (Maxwell-Betti): one
  // solve per effect; the case's vehicle (its static wheel loads) is moved along each path.
  const StaticBasis& st = *statics_;
  const EffectFunctionals f = CompileEffects(effects);
  const Eigen::MatrixXd u = st.Solve(f.G);
  const int n = static_cast<int>(effects.size()), terms = st.terms();
  std::vector<double> across(static_cast<std::size_t>(terms)), load(4 * terms);
  std::vector<int> nonzero;
  auto add = [&](std::size_t ci, double x, double y, double* v) {
    const VehicleContact& c = vehicle.contacts[ci];
    if (!(x > 0 && x < config_.length())) return;
    // The contact's transverse terms (u . Value(x, y) touches the 4 DOFs of x's element times
    // the terms: not the whole basis).
    st.transverse().Evaluate(y, across.data(), nullptr, nullptr);
    const MeshPoint m = st.mesh().At(x);
    // The load's functional on the element's DOFs (Index(2 e + a, k) = first + a terms + k).
    // Only its nonzero entries are summed (an element basis across has 4 at any y; a Legendre
    // basis's exact zeros add nothing either way).
    nonzero.clear();
    for (int a = 0; a < 4; ++a)
      for (int k = 0; k < terms; ++k) {
        const int j = a * terms + k;
        load[static_cast<std::size_t>(j)] = m.n[a] * across[static_cast<std::size_t>(k)];
        if (load[static_cast<std::size_t>(j)] != 0) nonzero.push_back(j);
      }
    const int first = st.Index(2 * m.element, 0);
    for (int i = 0; i < n; ++i) {
      // Downward wheel load W: the response is -W u . f, the element's own load +W lambda.
      const double* ui = u.col(i).data() + first;
      double uf = 0;
      for (int j : nonzero) uf += load[static_cast<std::size_t>(j)] * ui[j];
      double value = -c.static_load * uf;
      for (const auto& t : f.loads) {
        if (t.effect != i || t.element != m.element) continue;
        // The load term's weight at y, from the terms already evaluated there.
        value += c.static_load * t.sign * m.n[t.local] * st.Transverse(t.psi, across.data());
      }
      v[i] += value;
    }
  };
  return MovingPeaks(vehicle, paths_y, step, config_.length() + vehicle.length(), n, add);
}

}  // namespace bridgemc::internal

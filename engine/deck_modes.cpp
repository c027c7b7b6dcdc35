#include "deck_modes.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "config_error.hpp"
#include "validation.hpp"

namespace bridgemc {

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
  if (c.modes.count > available)
    throw ConfigError("deck.modes.count", std::to_string(c.modes.count) +
                                              " modes asked, the Ritz basis gives " +
                                              std::to_string(available));
  return c.modes.count;
}

}  // namespace

DeckModes::DeckModes(const DeckConfig& config)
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
  stiffness_.compute(K);
  if (stiffness_.info() != Eigen::Success)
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

  kept_vectors_.resize(n, kept);
  kept_lambda_ = eig.eigenvalues().head(kept);

  // Mass normalisation: the basis is orthonormal, so phi = c / sqrt(m) for unit-norm c.
  const Eigen::MatrixXd& nodal = beam_.nodal();
  const int ndof = static_cast<int>(nodal.rows());
  shape_.resize(ndof * ny, kept);
  for (int mode = 0; mode < kept; ++mode) {
    Eigen::VectorXd c = eig.eigenvectors().col(mode) / std::sqrt(m);
    Eigen::Index big = 0;
    c.cwiseAbs().maxCoeff(&big);
    if (c(big) < 0) c = -c;
    kept_vectors_.col(mode) = c * std::sqrt(m);
    const Eigen::Map<const Eigen::MatrixXd> C(c.data(), ny, nx);  // C(k, i)
    const Eigen::MatrixXd S = nodal * C.transpose();              // ndof x ny
    for (int d = 0; d < ndof; ++d) {
      for (int k = 0; k < ny; ++k) shape_(d * ny + k, mode) = S(d, k);
    }
  }
}

Eigen::VectorXd DeckModes::frequencies_hz() const { return omega_ / (2 * std::numbers::pi); }

void DeckModes::Evaluate(double x, double y, double* phi, double* dphidx, double* dphidy) const {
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

double DeckModes::Value(int mode, double x, double y) const {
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

void DeckModes::Curvatures(int mode, double x, double y, double* wxx, double* wyy,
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

ModeTrack DeckModes::Track(double y) const {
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

Eigen::VectorXd DeckModes::LoadVector(double x, double y) const {
  const int nx = beam_.count(), ny = transverse_.count();
  std::vector<double> yv(ny);
  transverse_.Evaluate(y, yv.data(), nullptr, nullptr);
  int e;
  double s;
  beam_.Locate(std::clamp(x, 0.0, length()), &e, &s);
  const HermiteShape h = HermiteShape::At(s, beam_.element_length(e));
  Eigen::VectorXd f(nx * ny);
  for (int i = 0; i < nx; ++i) {
    double X = 0;
    for (int a = 0; a < 4; ++a) X += h.n[a] * beam_.nodal()(2 * e + a, i);
    for (int k = 0; k < ny; ++k) f(i * ny + k) = X * yv[k];
  }
  return f;
}

Eigen::VectorXd DeckModes::ResidualResponse(double x, double y) const {
  // With the Ritz mass m I: sum_kept phi phi^T / omega^2 = V V^T / Lambda in Ritz coordinates.
  const Eigen::VectorXd f = LoadVector(x, y);
  Eigen::VectorXd u = stiffness_.solve(f);
  u -= kept_vectors_ * ((kept_vectors_.transpose() * f).cwiseQuotient(kept_lambda_));
  return u;
}

ModeTrack DeckModes::ResidualTrack(const std::vector<std::pair<double, double>>& points,
                                   double track_y) const {
  const int nx = beam_.count(), ny = transverse_.count();
  std::vector<double> yv(ny);
  transverse_.Evaluate(track_y, yv.data(), nullptr, nullptr);
  const Eigen::MatrixXd& nodal = beam_.nodal();
  const int ndof = static_cast<int>(nodal.rows());
  Eigen::MatrixXd dofs(static_cast<int>(points.size()), ndof);
  for (std::size_t p = 0; p < points.size(); ++p) {
    // Maxwell-Betti: the deflection at P under a force at (x, y) is the deflection at (x, y)
    // under a force at P, so one solve per point gives the whole track.
    const Eigen::VectorXd u = ResidualResponse(points[p].first, points[p].second);
    Eigen::VectorXd along(nx);  // sum_k u_ik Y_k(track_y)
    for (int i = 0; i < nx; ++i) {
      double sum = 0;
      for (int k = 0; k < ny; ++k) sum += u(i * ny + k) * yv[k];
      along(i) = sum;
    }
    dofs.row(static_cast<int>(p)) = (nodal * along).transpose();
  }
  return ModeTrack(&beam_, std::move(dofs), track_y);
}

Eigen::MatrixXd DeckModes::DofLoads(double y) const {
  const int nx = beam_.count(), ny = transverse_.count();
  std::vector<double> yv(ny);
  transverse_.Evaluate(y, yv.data(), nullptr, nullptr);
  const Eigen::MatrixXd& nodal = beam_.nodal();
  Eigen::MatrixXd F(nx * ny, nodal.rows());
  for (int d = 0; d < nodal.rows(); ++d) {
    for (int i = 0; i < nx; ++i) {
      for (int k = 0; k < ny; ++k) F(i * ny + k, d) = nodal(d, i) * yv[k];
    }
  }
  return F;
}

Eigen::MatrixXd DeckModes::ResidualPair(double ya, double yb) const {
  const Eigen::MatrixXd Fa = DofLoads(ya), Fb = ya == yb ? Fa : DofLoads(yb);
  Eigen::MatrixXd U = stiffness_.solve(Fb);
  U -=
      kept_vectors_ * (kept_lambda_.cwiseInverse().asDiagonal() * (kept_vectors_.transpose() * Fb));
  return Fa.transpose() * U;
}

ModeShapeInfo DeckModes::Describe(int mode) const {
  // Sample the shape on a grid, find its largest deflection, and count sign changes through it.
  const int nxs = 400, nys = 60;
  double best = -1, bx = 0, by = 0;
  auto w = [&](double x, double y) { return Value(mode, x, y); };
  for (int i = 0; i <= nxs; ++i) {
    for (int j = 0; j <= 12; ++j) {
      const double x = length() * i / nxs, y = width() * j / 12;
      const double v = std::abs(w(x, y));
      if (v > best) best = v, bx = x, by = y;
    }
  }
  auto count_changes = [&](auto&& f, int samples) {
    int changes = 0;
    double prev = 0;
    for (int i = 0; i <= samples; ++i) {
      const double v = f(i);
      if (std::abs(v) < 1e-6 * best) continue;  // on a node line or a support
      if (prev != 0 && (v > 0) != (prev > 0)) ++changes;
      prev = v;
    }
    return changes;
  };
  ModeShapeInfo info;
  info.longitudinal_half_waves =
      1 + count_changes([&](int i) { return w(length() * i / nxs, by); }, nxs);
  info.transverse_nodal_lines = count_changes([&](int j) { return w(bx, width() * j / nys); }, nys);
  info.kind = info.transverse_nodal_lines == 0   ? "bending"
              : info.transverse_nodal_lines == 1 ? "torsion"
                                                 : "transverse bending";
  return info;
}

}  // namespace bridgemc

// The exact (Levy) frequencies of an orthotropic plate simply supported on x = 0, a and free on
// y = +-b/2, written independently of the engine: w = sin(k x) Y(y), k = m pi / a, with
// D_y Y'''' - 2 H k^2 Y'' + (D_x k^4 - rho h w^2) Y = 0 and, on the free edges,
// Y'' - nu k^2 Y = 0 (no moment) and Y''' - (nu + 4 D_xy / D_y) k^2 Y' = 0 (no Kirchhoff shear).
// Roots of the 2x2 boundary determinant, symmetric and antisymmetric modes apart.
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

namespace levy {

struct Plate {
  double a, b, rho_h, Dx, Dy, Dxy, nu;
};

// Boundary determinant at lambda = rho h w^2 for half-wave number m; `symmetric` in y.
// Each column is a solution of the ODE scaled so that it stays finite and continuous in
// s2 = the second characteristic root squared (through zero at lambda = D_x k^4).
inline double Determinant(const Plate& p, int m, double lambda, bool symmetric) {
  const double k = m * std::numbers::pi / p.a, k2 = k * k;
  const double H = p.nu * p.Dy + 2 * p.Dxy;
  const double disc = H * H * k2 * k2 - p.Dy * (p.Dx * k2 * k2 - lambda);
  if (disc < 0) return std::nan("");
  const double s1 = (H * k2 + std::sqrt(disc)) / p.Dy;  // > 0
  const double s2 = (H * k2 - std::sqrt(disc)) / p.Dy;  // either sign
  const double c = p.b / 2, g = p.nu + 4 * p.Dxy / p.Dy;
  // value, first, second, third derivative at y = c of each column
  double f[2][4];
  {
    const double al = std::sqrt(s1), t = std::tanh(al * c);
    if (symmetric) {  // cosh(al y) / cosh(al c)
      f[0][0] = 1, f[0][1] = al * t, f[0][2] = s1, f[0][3] = s1 * al * t;
    } else {  // sinh(al y) / cosh(al c)
      f[0][0] = t, f[0][1] = al, f[0][2] = s1 * t, f[0][3] = s1 * al;
    }
  }
  if (s2 >= 0) {
    const double be = std::sqrt(s2);
    if (symmetric) {  // cosh(be y) / cosh(be c)
      const double t = std::tanh(be * c);
      f[1][0] = 1, f[1][1] = be * t, f[1][2] = s2, f[1][3] = s2 * be * t;
    } else {  // sinh(be y) / (be cosh(be c)), finite as be -> 0
      const double t = be > 0 ? std::tanh(be * c) / be : c;
      f[1][0] = t, f[1][1] = 1, f[1][2] = s2 * t, f[1][3] = s2;
    }
  } else {
    const double be = std::sqrt(-s2);
    if (symmetric) {  // cos(be y)
      f[1][0] = std::cos(be * c), f[1][1] = -be * std::sin(be * c), f[1][2] = s2 * std::cos(be * c),
      f[1][3] = -s2 * be * std::sin(be * c);
    } else {  // sin(be y) / be
      const double sn = std::sin(be * c) / be;
      f[1][0] = sn, f[1][1] = std::cos(be * c), f[1][2] = s2 * sn, f[1][3] = s2 * std::cos(be * c);
    }
  }
  double M[2], V[2];
  for (int j = 0; j < 2; ++j) {
    M[j] = f[j][2] - p.nu * k2 * f[j][0];
    V[j] = f[j][3] - g * k2 * f[j][1];
  }
  return M[0] * V[1] - M[1] * V[0];
}

// The lowest `count` circular frequencies (rad/s), by scanning lambda and bisecting sign changes.
inline std::vector<double> Frequencies(const Plate& p, int count, double omega_max) {
  std::vector<double> omegas;
  const double lmax = p.rho_h * omega_max * omega_max;
  for (int m = 1; m <= 12; ++m) {
    for (bool sym : {true, false}) {
      const int steps = 40000;
      double l0 = lmax * 1e-6, d0 = Determinant(p, m, l0, sym);
      for (int i = 1; i <= steps; ++i) {
        const double l1 = lmax * i / steps, d1 = Determinant(p, m, l1, sym);
        if (std::isfinite(d0) && std::isfinite(d1) && (d0 > 0) != (d1 > 0)) {
          double lo = l0, hi = l1, dlo = d0;
          for (int it = 0; it < 200; ++it) {
            const double mid = 0.5 * (lo + hi), dm = Determinant(p, m, mid, sym);
            if ((dm > 0) == (dlo > 0))
              lo = mid, dlo = dm;
            else
              hi = mid;
          }
          omegas.push_back(std::sqrt(0.5 * (lo + hi) / p.rho_h));
        }
        l0 = l1, d0 = d1;
      }
    }
  }
  std::sort(omegas.begin(), omegas.end());
  if (static_cast<int>(omegas.size()) > count) omegas.resize(count);
  return omegas;
}

}  // namespace levy

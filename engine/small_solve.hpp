// Gaussian elimination with partial pivoting for the small dense systems of the time loop
// (one row per contact): in place, no allocation.
#pragma once

#include <cmath>
#include <utility>

namespace bridgemc {

// Solves A x = b for n x n row-major A; b is overwritten with x, A with its factors.
// Returns false if A is singular to working precision.
inline bool SolveSmall(int n, double* A, double* b) {
  for (int col = 0; col < n; ++col) {
    int piv = col;
    double best = std::abs(A[col * n + col]);
    for (int r = col + 1; r < n; ++r) {
      const double v = std::abs(A[r * n + col]);
      if (v > best) best = v, piv = r;
    }
    if (!(best > 0)) return false;
    if (piv != col) {
      for (int k = 0; k < n; ++k) std::swap(A[col * n + k], A[piv * n + k]);
      std::swap(b[col], b[piv]);
    }
    const double inv = 1 / A[col * n + col];
    for (int r = col + 1; r < n; ++r) {
      const double f = A[r * n + col] * inv;
      if (f == 0) continue;
      for (int k = col + 1; k < n; ++k) A[r * n + k] -= f * A[col * n + k];
      b[r] -= f * b[col];
    }
  }
  for (int r = n - 1; r >= 0; --r) {
    double s = b[r];
    for (int k = r + 1; k < n; ++k) s -= A[r * n + k] * b[k];
    b[r] = s / A[r * n + r];
  }
  return true;
}

}  // namespace bridgemc

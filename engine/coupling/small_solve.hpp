// The small dense systems of the time loop (one row per contact): an LU factorisation with
// partial pivoting that many right-hand sides share (FactorLU, then SolveLU for the lanes of a
// batch), and both at once for one system (SolveSmall). No allocation; every multiply-add is
// an explicit std::fma, so a lane's result is the same bits whatever the number of lanes.
#pragma once

#include <cmath>
#include <utility>

#include "coupling/lane_ops.hpp"

namespace bridgemc::internal {

// LU factors of n x n row-major A in place, with partial pivoting: row col was exchanged with
// row piv[col]. Returns false if A is singular to working precision.
inline bool FactorLU(int n, double* A, int* piv) {
  for (int col = 0; col < n; ++col) {
    int p = col;
    double best = std::abs(A[col * n + col]);
    for (int r = col + 1; r < n; ++r) {
      const double v = std::abs(A[r * n + col]);
      if (v > best) best = v, p = r;
    }
    piv[col] = p;
    if (!(best > 0)) return false;
    if (p != col) {
      for (int k = 0; k < n; ++k) std::swap(A[col * n + k], A[p * n + k]);
    }
    const double inv = 1 / A[col * n + col];
    for (int r = col + 1; r < n; ++r) {
      const double f = A[r * n + col] * inv;
      A[r * n + col] = f;  // L below the diagonal (unit diagonal implied)
      for (int k = col + 1; k < n; ++k) A[r * n + k] = std::fma(-f, A[col * n + k], A[r * n + k]);
    }
  }
  return true;
}

// Solves with FactorLU's factors for W right-hand sides at once: row i of the system is
// b[i * stride + l], l < W (the lanes of a batch). Each lane's arithmetic is the same whatever W.
template <int W>
inline void SolveLU(int n, const double* LU, const int* piv, double* b, int stride) {
  for (int i = 0; i < n; ++i) {
    if (piv[i] != i) {
      double* __restrict x = b + i * stride;
      double* __restrict y = b + piv[i] * stride;
      for (int l = 0; l < W; ++l) std::swap(x[l], y[l]);
    }
  }
  for (int i = 1; i < n; ++i) {
    double* __restrict bi = b + i * stride;
    for (int k = 0; k < i; ++k) FmaRow<W>(-LU[i * n + k], b + k * stride, bi);
  }
  for (int i = n - 1; i >= 0; --i) {
    double* __restrict bi = b + i * stride;
    for (int k = i + 1; k < n; ++k) FmaRow<W>(-LU[i * n + k], b + k * stride, bi);
    const double d = LU[i * n + i];
    for (int l = 0; l < W; ++l) bi[l] = bi[l] / d;
  }
}

// Solves A x = b for n x n row-major A (FactorLU, then SolveLU); b is overwritten with x, A with
// its factors. Returns false if A is singular to working precision. n <= 64.
inline bool SolveSmall(int n, double* A, double* b) {
  int piv[64];
  if (n > 64 || !FactorLU(n, A, piv)) return false;
  SolveLU<1>(n, A, piv, b, 1);
  return true;
}

}  // namespace bridgemc::internal

// The small dense systems of the time loop (one row per contact): an LU factorisation with
// partial pivoting that many right-hand sides share (FactorLU, then SolveLU for the lanes of a
// batch), and both at once for one system (SolveSmall). No allocation; every multiply-add is
// an explicit std::fma, so a lane's result is the same bits whatever the number of lanes.
#pragma once

#include <cmath>
#include <cstddef>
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

// W systems at once, one per lane, each lane with its own pivots: lane l's n x n matrix is
// row-major with the lanes interleaved, A[(r * n + k) * W + l], its row exchanges piv[col * W + l]
// and regular[l] (0: singular to working precision; its factors are then not to be used).
// Lane by lane the arithmetic of FactorLU (the same pivot choice, products and multiply-adds in
// the same order): each lane's factors are the bits FactorLU gives its matrix alone.
template <int W>
inline void FactorLULanes(int n, double* __restrict A, int* __restrict piv,
                          char* __restrict regular) {
  const std::ptrdiff_t row = static_cast<std::ptrdiff_t>(n) * W;  // one row of every lane
  for (int l = 0; l < W; ++l) regular[l] = 1;
  for (int col = 0; col < n; ++col) {
    double* d = A + col * row + col * W;
    double best[W], p[W];  // the pivot's row as a double: a blend the vectors make
#ifdef BRIDGEMC_AVX2
    if constexpr (W % 4 == 0) {
      const __m256d sign = _mm256_set1_pd(-0.0);
      for (int v = 0; v < W; v += 4) {
        __m256d b = _mm256_andnot_pd(sign, _mm256_loadu_pd(d + v)), q = _mm256_set1_pd(col);
        for (int r = col + 1; r < n; ++r) {
          const __m256d a = _mm256_andnot_pd(sign, _mm256_loadu_pd(A + r * row + col * W + v));
          const __m256d larger = _mm256_cmp_pd(a, b, _CMP_GT_OQ);
          b = _mm256_blendv_pd(b, a, larger);
          q = _mm256_blendv_pd(q, _mm256_set1_pd(r), larger);
        }
        _mm256_storeu_pd(best + v, b);
        _mm256_storeu_pd(p + v, q);
      }
    } else
#endif
    {
      for (int l = 0; l < W; ++l) best[l] = std::abs(d[l]), p[l] = col;
      for (int r = col + 1; r < n; ++r) {
        const double* a = A + r * row + col * W;
        for (int l = 0; l < W; ++l) {
          const double v = std::abs(a[l]);
          if (v > best[l]) best[l] = v, p[l] = r;
        }
      }
    }
    for (int l = 0; l < W; ++l) {
      const int pl = static_cast<int>(p[l]);
      piv[col * W + l] = pl;
      if (!(best[l] > 0)) regular[l] = 0;
      if (pl == col) continue;
      for (int k = 0; k < n; ++k) std::swap(A[col * row + k * W + l], A[pl * row + k * W + l]);
    }
    const double* c = A + col * row;
    double inv[W];
    for (int l = 0; l < W; ++l) inv[l] = 1.0;
    DivideRowLanes<W>(d, inv);
    for (int r = col + 1; r < n; ++r) {
      // L's entry f = a_r,col / pivot, then row r -= f row col (FactorLU's fma(-f, ., .)).
      double* a = A + r * row;
      double* f = a + col * W;
      for (int l = 0; l < W; ++l) f[l] *= inv[l];
      for (int k = col + 1; k < n; ++k) FmaLanes<W, true>(f, c + k * W, a + k * W);
    }
  }
}

// Solves with FactorLULanes' factors, lane l's right-hand side in b[i * W + l]: lane by lane
// the arithmetic of SolveLU<1> on that lane's factors.
template <int W>
inline void SolveLULanes(int n, const double* __restrict LU, const int* __restrict piv,
                         double* __restrict b) {
  const std::ptrdiff_t row = static_cast<std::ptrdiff_t>(n) * W;
  for (int l = 0; l < W; ++l) {
    for (int i = 0; i < n; ++i) {
      const int p = piv[i * W + l];
      if (p != i) std::swap(b[i * W + l], b[p * W + l]);
    }
  }
  for (int i = 1; i < n; ++i) {
    const double* a = LU + i * row;
    for (int k = 0; k < i; ++k) FmaLanes<W, true>(a + k * W, b + k * W, b + i * W);
  }
  for (int i = n - 1; i >= 0; --i) {
    const double* a = LU + i * row;
    for (int k = i + 1; k < n; ++k) FmaLanes<W, true>(a + k * W, b + k * W, b + i * W);
    DivideRowLanes<W>(a + i * W, b + i * W);
  }
}

// The largest system SolveSmall solves.
inline constexpr int kMaxSmallSystem = 64;

// Solves A x = b for n x n row-major A (FactorLU, then SolveLU); b is overwritten with x, A with
// its factors. Returns false if A is singular to working precision or n > kMaxSmallSystem (b
// is then left as it was).
inline bool SolveSmall(int n, double* A, double* b) {
  int piv[kMaxSmallSystem];
  if (n > kMaxSmallSystem || !FactorLU(n, A, piv)) return false;
  SolveLU<1>(n, A, piv, b, 1);
  return true;
}

}  // namespace bridgemc::internal

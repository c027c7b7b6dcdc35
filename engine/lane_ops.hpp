// Row operations over the W lanes of a batch (rows of W doubles, lanes contiguous), written so
// that the lanes are the vector dimension: with AVX2 and FMA, four lanes per instruction; without,
// plain std::fma. (AVX-512 was measured on this project's Xeon: +0-10 % at batches of 8 and 16,
// against 800 false warnings of GCC 12 in Eigen's intrinsics; the build keeps it off.) Both round
// every multiply-add once, exactly, so a lane's bits are the same whichever code runs and whatever
// W is. (Left to itself, GCC vectorises these loops across the rows instead, with shuffles that
// cost more than the arithmetic.)
#pragma once

#include <cmath>

#if defined(__AVX2__) && defined(__FMA__)
#include <immintrin.h>
#define BRIDGEMC_AVX2 1
#endif

namespace bridgemc {

// y[l] += a x[l] for l < W.
template <int W>
inline void FmaRow(double a, const double* __restrict x, double* __restrict y) {
#ifdef BRIDGEMC_AVX2
  if constexpr (W % 4 == 0) {
    const __m256d av = _mm256_set1_pd(a);
    for (int v = 0; v < W; v += 4)
      _mm256_storeu_pd(y + v, _mm256_fmadd_pd(av, _mm256_loadu_pd(x + v), _mm256_loadu_pd(y + v)));
    return;
  }
  if constexpr (W == 2) {
    _mm_storeu_pd(y, _mm_fmadd_pd(_mm_set1_pd(a), _mm_loadu_pd(x), _mm_loadu_pd(y)));
    return;
  }
#endif
  for (int l = 0; l < W; ++l) y[l] = std::fma(a, x[l], y[l]);
}

// y_i += sum_k A(i, k) x_k for rows i < m, A given transposed (AT row k holds A(., k), m values,
// stride lda), x and y rows of W lanes. The sum runs over k in ascending order for every lane,
// starting from y's value. k is the inner loop of a block of rows whose sums stay in registers
// (a dot product per lane would be one chain of dependent multiply-adds, bound by their latency;
// a row at a time would load and store y at every step).
template <int W>
inline void AddProductLanes(const double* __restrict AT, int lda, const double* __restrict x, int n,
                            int m, double* __restrict y) {
#ifdef BRIDGEMC_AVX2
  if constexpr (W % 4 == 0) {
    constexpr int V = W / 4;
    // Rows per block: IB x V accumulators, V loads of x and a broadcast in 16 registers.
    constexpr int IB = V == 1 ? 12 : V == 2 ? 6 : 2;
    int i0 = 0;
    for (; i0 + IB <= m; i0 += IB) {
      __m256d acc[IB][V];
      for (int b = 0; b < IB; ++b)
        for (int v = 0; v < V; ++v)
          acc[b][v] = _mm256_loadu_pd(y + static_cast<std::ptrdiff_t>(i0 + b) * W + 4 * v);
      for (int k = 0; k < n; ++k) {
        const double* __restrict a = AT + static_cast<std::ptrdiff_t>(k) * lda + i0;
        const double* __restrict xk = x + static_cast<std::ptrdiff_t>(k) * W;
        __m256d xv[V];
        for (int v = 0; v < V; ++v) xv[v] = _mm256_loadu_pd(xk + 4 * v);
        for (int b = 0; b < IB; ++b) {
          const __m256d ab = _mm256_set1_pd(a[b]);
          for (int v = 0; v < V; ++v) acc[b][v] = _mm256_fmadd_pd(ab, xv[v], acc[b][v]);
        }
      }
      for (int b = 0; b < IB; ++b)
        for (int v = 0; v < V; ++v)
          _mm256_storeu_pd(y + static_cast<std::ptrdiff_t>(i0 + b) * W + 4 * v, acc[b][v]);
    }
    for (int i = i0; i < m; ++i) {  // the rows left over, one at a time
      __m256d acc[V];
      for (int v = 0; v < V; ++v)
        acc[v] = _mm256_loadu_pd(y + static_cast<std::ptrdiff_t>(i) * W + 4 * v);
      for (int k = 0; k < n; ++k) {
        const __m256d a = _mm256_set1_pd(AT[static_cast<std::ptrdiff_t>(k) * lda + i]);
        const double* __restrict xk = x + static_cast<std::ptrdiff_t>(k) * W;
        for (int v = 0; v < V; ++v)
          acc[v] = _mm256_fmadd_pd(a, _mm256_loadu_pd(xk + 4 * v), acc[v]);
      }
      for (int v = 0; v < V; ++v)
        _mm256_storeu_pd(y + static_cast<std::ptrdiff_t>(i) * W + 4 * v, acc[v]);
    }
    return;
  }
  if constexpr (W == 2) {
    constexpr int IB = 12;
    int i0 = 0;
    for (; i0 + IB <= m; i0 += IB) {
      __m128d acc[IB];
      for (int b = 0; b < IB; ++b)
        acc[b] = _mm_loadu_pd(y + static_cast<std::ptrdiff_t>(i0 + b) * 2);
      for (int k = 0; k < n; ++k) {
        const double* __restrict a = AT + static_cast<std::ptrdiff_t>(k) * lda + i0;
        const __m128d xv = _mm_loadu_pd(x + static_cast<std::ptrdiff_t>(k) * 2);
        for (int b = 0; b < IB; ++b) acc[b] = _mm_fmadd_pd(_mm_set1_pd(a[b]), xv, acc[b]);
      }
      for (int b = 0; b < IB; ++b)
        _mm_storeu_pd(y + static_cast<std::ptrdiff_t>(i0 + b) * 2, acc[b]);
    }
    for (int k = 0; k < n; ++k) {
      const double* __restrict a = AT + static_cast<std::ptrdiff_t>(k) * lda;
      for (int i = i0; i < m; ++i)
        FmaRow<2>(a[i], x + static_cast<std::ptrdiff_t>(k) * 2,
                  y + static_cast<std::ptrdiff_t>(i) * 2);
    }
    return;
  }
#endif
  for (int k = 0; k < n; ++k) {
    const double* __restrict a = AT + static_cast<std::ptrdiff_t>(k) * lda;
    const double* __restrict xk = x + static_cast<std::ptrdiff_t>(k) * W;
    for (int i = 0; i < m; ++i) FmaRow<W>(a[i], xk, y + static_cast<std::ptrdiff_t>(i) * W);
  }
}

// The same from y = 0.
template <int W>
inline void ProductLanes(const double* __restrict AT, int lda, const double* __restrict x, int n,
                         int m, double* __restrict y) {
  for (int i = 0; i < m * W; ++i) y[i] = 0.0;
  AddProductLanes<W>(AT, lda, x, n, m, y);
}

}  // namespace bridgemc

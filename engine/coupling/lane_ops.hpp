// Row operations over the W lanes of a batch (rows of W doubles, lanes contiguous), written so
// that the lanes are the vector dimension: with AVX2 and FMA, four lanes per instruction; without,
// plain std::fma. (AVX-512 was measured on this project's Xeon: +0-10 % at batches of 8 and 16,
// against 800 false warnings of GCC 12 in Eigen's intrinsics; the build keeps it off.) Both round
// every multiply-add once, exactly, so a lane's bits are the same whichever code runs and whatever
// W is. (Left to itself, GCC vectorises these loops across the rows instead, with shuffles that
// cost more than the arithmetic.)
#pragma once

#include <algorithm>
#include <cmath>

#if defined(__AVX2__) && defined(__FMA__)
#include <immintrin.h>
#define BRIDGEMC_AVX2 1
#endif

namespace bridgemc::internal {

// y[l] = y[l] + x[l] a for l < W, multiplied and added apart (two roundings: the static
// reference's sums, as their scalar code rounds them).
template <int W>
inline void MulAddRow(double a, const double* __restrict x, double* __restrict y) {
#ifdef BRIDGEMC_AVX2
  if constexpr (W % 4 == 0) {
    const __m256d av = _mm256_set1_pd(a);
    for (int v = 0; v < W; v += 4)
      _mm256_storeu_pd(
          y + v, _mm256_add_pd(_mm256_loadu_pd(y + v), _mm256_mul_pd(_mm256_loadu_pd(x + v), av)));
    return;
  }
#endif
  for (int l = 0; l < W; ++l) y[l] += x[l] * a;
}

// y[l] /= d[l] for l < W.
template <int W>
inline void DivideRowLanes(const double* __restrict d, double* __restrict y) {
#ifdef BRIDGEMC_AVX2
  if constexpr (W % 4 == 0) {
    for (int v = 0; v < W; v += 4)
      _mm256_storeu_pd(y + v, _mm256_div_pd(_mm256_loadu_pd(y + v), _mm256_loadu_pd(d + v)));
    return;
  }
#endif
  for (int l = 0; l < W; ++l) y[l] = y[l] / d[l];
}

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

// y[l] += a[l] x[l] for l < W (kMinus: y[l] -= a[l] x[l]), rounded once: every lane its own
// coefficient.
template <int W, bool kMinus = false>
inline void FmaLanes(const double* __restrict a, const double* __restrict x, double* __restrict y) {
#ifdef BRIDGEMC_AVX2
  if constexpr (W % 4 == 0) {
    for (int v = 0; v < W; v += 4) {
      const __m256d av = _mm256_loadu_pd(a + v), xv = _mm256_loadu_pd(x + v);
      const __m256d yv = _mm256_loadu_pd(y + v);
      _mm256_storeu_pd(y + v, kMinus ? _mm256_fnmadd_pd(av, xv, yv) : _mm256_fmadd_pd(av, xv, yv));
    }
    return;
  }
  if constexpr (W == 2) {
    const __m128d av = _mm_loadu_pd(a), xv = _mm_loadu_pd(x), yv = _mm_loadu_pd(y);
    _mm_storeu_pd(y, kMinus ? _mm_fnmadd_pd(av, xv, yv) : _mm_fmadd_pd(av, xv, yv));
    return;
  }
#endif
  for (int l = 0; l < W; ++l) y[l] = std::fma(kMinus ? -a[l] : a[l], x[l], y[l]);
}

// hi[l] = max(hi[l], v[l]), lo[l] = min(lo[l], v[l]): an effect's extremes over time.
template <int W>
inline void ExtremesRow(const double* __restrict v, double* __restrict hi, double* __restrict lo) {
#ifdef BRIDGEMC_AVX2
  if constexpr (W % 4 == 0) {
    for (int l = 0; l < W; l += 4) {
      const __m256d x = _mm256_loadu_pd(v + l);
      _mm256_storeu_pd(hi + l, _mm256_max_pd(_mm256_loadu_pd(hi + l), x));
      _mm256_storeu_pd(lo + l, _mm256_min_pd(_mm256_loadu_pd(lo + l), x));
    }
    return;
  }
#endif
  for (int l = 0; l < W; ++l) hi[l] = std::max(hi[l], v[l]), lo[l] = std::min(lo[l], v[l]);
}

// hi = max(hi, |v|) lane by lane, with t where |v| exceeds hi strictly (the time of the largest
// |v|: ties keep the earlier time, a NaN never replaces it), and run = max(run, |v|).
template <int W>
inline void MaxAbsRow(const double* __restrict v, double* __restrict hi, double* __restrict at,
                      double t, double* __restrict run) {
#ifdef BRIDGEMC_AVX2
  if constexpr (W % 4 == 0) {
    const __m256d sign = _mm256_set1_pd(-0.0), tt = _mm256_set1_pd(t);
    for (int l = 0; l < W; l += 4) {
      const __m256d a = _mm256_andnot_pd(sign, _mm256_loadu_pd(v + l));
      const __m256d h = _mm256_loadu_pd(hi + l);
      const __m256d gt = _mm256_cmp_pd(a, h, _CMP_GT_OQ);
      _mm256_storeu_pd(hi + l, _mm256_blendv_pd(h, a, gt));
      _mm256_storeu_pd(at + l, _mm256_blendv_pd(_mm256_loadu_pd(at + l), tt, gt));
      // std::max(run, a) is (run < a) ? a : run: _mm256_max_pd(a, run) returns run when either
      // is NaN, as std::max does with run first.
      _mm256_storeu_pd(run + l, _mm256_max_pd(a, _mm256_loadu_pd(run + l)));
    }
    return;
  }
#endif
  for (int l = 0; l < W; ++l) {
    const double a = std::abs(v[l]);
    if (a > hi[l]) hi[l] = a, at[l] = t;
    run[l] = std::max(run[l], a);
  }
}

#ifdef BRIDGEMC_AVX2
// Whether this CPU has AVX-512F: the products of 8 and 16 lanes then use 512-bit vectors. The
// arithmetic is the same multiply-adds in the same order, each rounded once, so the bits are those
// of the AVX2 and the scalar code; only the speed differs.
inline bool HasAvx512() {
  static const bool has = __builtin_cpu_supports("avx512f");
  return has;
}

template <int W, bool kFromZero>
__attribute__((target("avx512f"))) inline void AddProductLanes512(const double* __restrict AT,
                                                                  int lda,
                                                                  const double* __restrict x, int n,
                                                                  int m, double* __restrict y) {
  constexpr int V = W / 8;
  constexpr int IB = V == 1 ? 12 : 6;  // rows per block: IB x V accumulators in 32 registers
  int i0 = 0;
  for (; i0 + IB <= m; i0 += IB) {
    __m512d acc[IB][V];
    for (int b = 0; b < IB; ++b)
      for (int v = 0; v < V; ++v)
        acc[b][v] = kFromZero
                        ? _mm512_setzero_pd()
                        : _mm512_loadu_pd(y + static_cast<std::ptrdiff_t>(i0 + b) * W + 8 * v);
    for (int k = 0; k < n; ++k) {
      const double* __restrict a = AT + static_cast<std::ptrdiff_t>(k) * lda + i0;
      const double* __restrict xk = x + static_cast<std::ptrdiff_t>(k) * W;
      __m512d xv[V];
      for (int v = 0; v < V; ++v) xv[v] = _mm512_loadu_pd(xk + 8 * v);
      for (int b = 0; b < IB; ++b) {
        const __m512d ab = _mm512_set1_pd(a[b]);
        for (int v = 0; v < V; ++v) acc[b][v] = _mm512_fmadd_pd(ab, xv[v], acc[b][v]);
      }
    }
    for (int b = 0; b < IB; ++b)
      for (int v = 0; v < V; ++v)
        _mm512_storeu_pd(y + static_cast<std::ptrdiff_t>(i0 + b) * W + 8 * v, acc[b][v]);
  }
  for (int i = i0; i < m; ++i) {
    __m512d acc[V];
    for (int v = 0; v < V; ++v)
      acc[v] = kFromZero ? _mm512_setzero_pd()
                         : _mm512_loadu_pd(y + static_cast<std::ptrdiff_t>(i) * W + 8 * v);
    for (int k = 0; k < n; ++k) {
      const __m512d a = _mm512_set1_pd(AT[static_cast<std::ptrdiff_t>(k) * lda + i]);
      const double* __restrict xk = x + static_cast<std::ptrdiff_t>(k) * W;
      for (int v = 0; v < V; ++v) acc[v] = _mm512_fmadd_pd(a, _mm512_loadu_pd(xk + 8 * v), acc[v]);
    }
    for (int v = 0; v < V; ++v)
      _mm512_storeu_pd(y + static_cast<std::ptrdiff_t>(i) * W + 8 * v, acc[v]);
  }
}
#endif

// y_i += sum_k A(i, k) x_k for rows i < m, A given transposed (AT row k holds A(., k), m values,
// stride lda), x and y rows of W lanes. The sum runs over k in ascending order for every lane,
// starting from y's value. k is the inner loop of a block of rows whose sums stay in registers
// (a dot product per lane would be one chain of dependent multiply-adds, bound by their latency;
// a row at a time would load and store y at every step).
template <int W, bool kFromZero = false>
inline void AddProductLanes(const double* __restrict AT, int lda, const double* __restrict x, int n,
                            int m, double* __restrict y) {
#ifdef BRIDGEMC_AVX2
  if constexpr (W % 8 == 0) {
    if (HasAvx512()) {
      AddProductLanes512<W, kFromZero>(AT, lda, x, n, m, y);
      return;
    }
  }
  if constexpr (W % 4 == 0) {
    constexpr int V = W / 4;
    // Rows per block: IB x V accumulators, V loads of x and a broadcast in 16 registers.
    constexpr int IB = V == 1 ? 12 : V == 2 ? 6 : 2;
    int i0 = 0;
    for (; i0 + IB <= m; i0 += IB) {
      __m256d acc[IB][V];
      for (int b = 0; b < IB; ++b)
        for (int v = 0; v < V; ++v)
          acc[b][v] = kFromZero
                          ? _mm256_setzero_pd()
                          : _mm256_loadu_pd(y + static_cast<std::ptrdiff_t>(i0 + b) * W + 4 * v);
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
        acc[v] = kFromZero ? _mm256_setzero_pd()
                           : _mm256_loadu_pd(y + static_cast<std::ptrdiff_t>(i) * W + 4 * v);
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
        acc[b] = kFromZero ? _mm_setzero_pd()
                           : _mm_loadu_pd(y + static_cast<std::ptrdiff_t>(i0 + b) * 2);
      for (int k = 0; k < n; ++k) {
        const double* __restrict a = AT + static_cast<std::ptrdiff_t>(k) * lda + i0;
        const __m128d xv = _mm_loadu_pd(x + static_cast<std::ptrdiff_t>(k) * 2);
        for (int b = 0; b < IB; ++b) acc[b] = _mm_fmadd_pd(_mm_set1_pd(a[b]), xv, acc[b]);
      }
      for (int b = 0; b < IB; ++b)
        _mm_storeu_pd(y + static_cast<std::ptrdiff_t>(i0 + b) * 2, acc[b]);
    }
    if (kFromZero)
      for (int i = i0 * 2; i < m * 2; ++i) y[i] = 0.0;
    for (int k = 0; k < n; ++k) {
      const double* __restrict a = AT + static_cast<std::ptrdiff_t>(k) * lda;
      for (int i = i0; i < m; ++i)
        FmaRow<2>(a[i], x + static_cast<std::ptrdiff_t>(k) * 2,
                  y + static_cast<std::ptrdiff_t>(i) * 2);
    }
    return;
  }
#endif
  if (kFromZero)
    for (int i = 0; i < m * W; ++i) y[i] = 0.0;
  for (int k = 0; k < n; ++k) {
    const double* __restrict a = AT + static_cast<std::ptrdiff_t>(k) * lda;
    const double* __restrict xk = x + static_cast<std::ptrdiff_t>(k) * W;
    for (int i = 0; i < m; ++i) FmaRow<W>(a[i], xk, y + static_cast<std::ptrdiff_t>(i) * W);
  }
}

// AddProductLanes with a matrix per lane: AT holds every lane's A^T entry by entry (entry
// k lda + i, A(i, k), is a row of W lanes). Each lane's sum runs over k in ascending order from
// y's value (from +0 with kFromZero), as AddProductLanes's: a lane gets the bits AddProductLanes
// gives it with its own matrix.
template <int W, bool kFromZero = false>
inline void AddProductEachLane(const double* __restrict AT, int lda, const double* __restrict x,
                               int n, int m, double* __restrict y) {
  if (kFromZero)
    for (int i = 0; i < m * W; ++i) y[i] = 0.0;
  for (int k = 0; k < n; ++k) {
    const double* __restrict xk = x + static_cast<std::ptrdiff_t>(k) * W;
    for (int i = 0; i < m; ++i)
      FmaLanes<W>(AT + (static_cast<std::ptrdiff_t>(k) * lda + i) * W, xk,
                  y + static_cast<std::ptrdiff_t>(i) * W);
  }
}

// The same from y = 0 (the sums start in registers: y is only written).
template <int W>
inline void ProductLanes(const double* __restrict AT, int lda, const double* __restrict x, int n,
                         int m, double* __restrict y) {
  AddProductLanes<W, true>(AT, lda, x, n, m, y);
}

#ifdef BRIDGEMC_AVX2
// Row i's vector v of W lanes: store the value, update its running maximum and minimum.
__attribute__((target("avx512f"))) inline void StoreExtremes512(int i, int v, int W, __m512d value,
                                                                double* y, double* hi, double* lo) {
  const std::ptrdiff_t at = static_cast<std::ptrdiff_t>(i) * W + 8 * v;
  _mm512_storeu_pd(y + at, value);
  // max(h, x) = h > x ? h : x and min(h, x) = h < x ? h : x, as _mm256_max_pd / _mm256_min_pd
  // (x when either is NaN), by compare and blend (GCC 12 warns on _mm512_max_pd's undefined
  // pass-through operand).
  const __m512d h = _mm512_loadu_pd(hi + at), l = _mm512_loadu_pd(lo + at);
  _mm512_storeu_pd(hi + at,
                   _mm512_mask_blend_pd(_mm512_cmp_pd_mask(h, value, _CMP_GT_OQ), value, h));
  _mm512_storeu_pd(lo + at,
                   _mm512_mask_blend_pd(_mm512_cmp_pd_mask(l, value, _CMP_LT_OQ), value, l));
}

// The effects' outputs in one pass, AVX-512: y_i = sum_k A1(i, k) x1_k + sum_k A2(i, k) x2_k from
// zero (the same multiply-adds in the same order as ProductLanes then AddProductLanes, so the same
// bits), and hi_i = max(hi_i, y_i), lo_i = min(lo_i, y_i) as ExtremesRow, while y is in registers.
template <int W>
__attribute__((target("avx512f"))) inline void OutputLanes512(
    const double* __restrict AT1, int lda1, const double* __restrict x1, int n1,
    const double* __restrict AT2, int lda2, const double* __restrict x2, int n2, int m,
    double* __restrict y, double* __restrict hi, double* __restrict lo) {
  constexpr int V = W / 8;
  constexpr int IB = V == 1 ? 12 : 6;
  int i0 = 0;
  for (; i0 + IB <= m; i0 += IB) {
    __m512d acc[IB][V];
    for (int b = 0; b < IB; ++b)
      for (int v = 0; v < V; ++v) acc[b][v] = _mm512_setzero_pd();
    for (int part = 0; part < 2; ++part) {
      const double* AT = part ? AT2 : AT1;
      const double* x = part ? x2 : x1;
      const int lda = part ? lda2 : lda1, n = part ? n2 : n1;
      for (int k = 0; k < n; ++k) {
        const double* __restrict a = AT + static_cast<std::ptrdiff_t>(k) * lda + i0;
        const double* __restrict xk = x + static_cast<std::ptrdiff_t>(k) * W;
        __m512d xv[V];
        for (int v = 0; v < V; ++v) xv[v] = _mm512_loadu_pd(xk + 8 * v);
        for (int b = 0; b < IB; ++b) {
          const __m512d ab = _mm512_set1_pd(a[b]);
          for (int v = 0; v < V; ++v) acc[b][v] = _mm512_fmadd_pd(ab, xv[v], acc[b][v]);
        }
      }
    }
    for (int b = 0; b < IB; ++b)
      for (int v = 0; v < V; ++v) StoreExtremes512(i0 + b, v, W, acc[b][v], y, hi, lo);
  }
  for (int i = i0; i < m; ++i) {
    __m512d acc[V];
    for (int v = 0; v < V; ++v) acc[v] = _mm512_setzero_pd();
    for (int part = 0; part < 2; ++part) {
      const double* AT = part ? AT2 : AT1;
      const double* x = part ? x2 : x1;
      const int lda = part ? lda2 : lda1, n = part ? n2 : n1;
      for (int k = 0; k < n; ++k) {
        const __m512d a = _mm512_set1_pd(AT[static_cast<std::ptrdiff_t>(k) * lda + i]);
        const double* __restrict xk = x + static_cast<std::ptrdiff_t>(k) * W;
        for (int v = 0; v < V; ++v)
          acc[v] = _mm512_fmadd_pd(a, _mm512_loadu_pd(xk + 8 * v), acc[v]);
      }
    }
    for (int v = 0; v < V; ++v) StoreExtremes512(i, v, W, acc[v], y, hi, lo);
  }
}
#endif

// y = A1 x1 + A2 x2 (rows i < m, from zero, A1 and A2 given transposed) and every row's running
// extremes hi, lo: what ProductLanes, AddProductLanes and ExtremesRow do one after the other,
// fused where AVX-512 is there (the same bits either way).
template <int W>
inline void OutputLanes(const double* AT1, int lda1, const double* x1, int n1, const double* AT2,
                        int lda2, const double* x2, int n2, int m, double* y, double* hi,
                        double* lo) {
#ifdef BRIDGEMC_AVX2
  if constexpr (W % 8 == 0) {
    if (HasAvx512()) {
      OutputLanes512<W>(AT1, lda1, x1, n1, AT2, lda2, x2, n2, m, y, hi, lo);
      return;
    }
  }
#endif
  ProductLanes<W>(AT1, lda1, x1, n1, m, y);
  AddProductLanes<W>(AT2, lda2, x2, n2, m, y);
  for (int i = 0; i < m; ++i) {
    const std::ptrdiff_t at = static_cast<std::ptrdiff_t>(i) * W;
    ExtremesRow<W>(y + at, hi + at, lo + at);
  }
}

}  // namespace bridgemc::internal

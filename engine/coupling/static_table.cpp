#include "coupling/static_table.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "coupling/lane_ops.hpp"
#include "coupling/small_solve.hpp"

namespace bridgemc::internal {

double ReferencePositions::At(long i) const { return std::min(end, begin + i * step); }

void BoundInfluences(int effects, int contacts, StaticTable* t) {
  const std::size_t ne = static_cast<std::size_t>(effects) * contacts;
  const long blocks = (t->positions + StaticTable::kBlock - 1) / StaticTable::kBlock;
  t->hi.assign(blocks * ne, -std::numeric_limits<double>::infinity());
  t->lo.assign(blocks * ne, std::numeric_limits<double>::infinity());
  for (long i = 0; i < t->positions; ++i) {
    const double* f = &t->influence[i * ne];
    double* hi = &t->hi[(i / StaticTable::kBlock) * ne];
    double* lo = &t->lo[(i / StaticTable::kBlock) * ne];
    for (std::size_t e = 0; e < ne; ++e)
      hi[e] = std::max(hi[e], f[e]), lo[e] = std::min(lo[e], f[e]);
  }
}

StaticReference EmptyReference(int effects, double step) {
  StaticReference ref;
  ref.step = step;
  ref.max.assign(effects, -std::numeric_limits<double>::infinity());
  ref.min.assign(effects, std::numeric_limits<double>::infinity());
  ref.w_max_abs.assign(effects, 0.0);
  ref.at_front_x.assign(effects, 0.0);
  return ref;
}

namespace {

// One effect's value at one position into its extremes (AddToReference's rule for one effect).
void AddValue(double x, double w, int p, StaticReference* ref) {
  ref->max[p] = std::max(ref->max[p], w);
  ref->min[p] = std::min(ref->min[p], w);
  if (std::abs(w) > ref->w_max_abs[p]) {
    ref->w_max_abs[p] = std::abs(w);
    ref->at_front_x[p] = x;
  }
}

}  // namespace

void AddToReference(const CrossingTables& tab, double x, const double* w, const double* wc,
                    StaticReference* ref) {
  for (int p = 0; p < tab.no; ++p) {
    AddValue(x, w[p], p, ref);
    if (tab.is_deflection[p]) ref->w_scale = std::max(ref->w_scale, std::abs(w[p]));
  }
  for (int j = 0; j < tab.nc; ++j) ref->w_scale = std::max(ref->w_scale, std::abs(wc[j]));
}

void ReferencesFromTable(const StaticTable& t, const CrossingTables& tab,
                         const ReferencePositions& at, std::span<VehicleVariant* const> variants,
                         bool prune) {
  // kL variants at a time, one per lane (the last chunk padded with its first). Stages per
  // chunk: every position's wheel forces (each lane's system as StaticEffects makes it: the same
  // flexibilities, products and order, solved as SolveSmall solves it, lane by lane: invariant
  // 1; a singular system keeps the static loads, as SolveSmall leaves them) with the deflections
  // under the wheels and each
  // block's range of forces; then effect by effect, the blocks whose bounds can reach its
  // extremes (invariant 2), their positions evaluated in order as the tabulated linear map of
  // the forces; last the deflection scale.
  constexpr int kL = 8;
  constexpr int kB = StaticTable::kBlock;
  const int nc = tab.nc, no = tab.no;
  const std::size_t n2 = static_cast<std::size_t>(nc) * nc, ne = static_cast<std::size_t>(no) * nc;
  const long positions = at.count + 1;
  const long blocks = (positions + kB - 1) / kB;
  std::vector<double> S(n2 * kL), A(n2 * kL), Wl(static_cast<std::size_t>(nc) * kL);
  std::vector<double> P(positions * nc * kL);  // every position's forces: (i nc + k) kL + l
  std::vector<double> pmin(blocks * nc * kL), pmax(blocks * nc * kL);
  std::vector<double> up(blocks * kL), low(blocks * kL), margin(blocks * kL);
  std::vector<int> piv(static_cast<std::size_t>(nc) * kL);
  char regular[kL];
  double wc_scale[kL];
  char finite[kL];  // every force of the lane finite: else its bounds do not bound (no pruning)
  for (std::size_t first = 0; first < variants.size(); first += kL) {
    const int lanes = static_cast<int>(std::min<std::size_t>(kL, variants.size() - first));
    for (int l = 0; l < kL; ++l) {
      const VehicleVariant& v = *variants[first + (l < lanes ? l : 0)];
      for (int r = 0; r < nc; ++r) {
        Wl[r * kL + l] = v.W[r];
        for (int j = 0; j < nc; ++j) S[(r * nc + j) * kL + l] = v.S(r, j);
      }
      wc_scale[l] = 0;
      finite[l] = 1;
    }
    std::fill(pmin.begin(), pmin.end(), std::numeric_limits<double>::infinity());
    std::fill(pmax.begin(), pmax.end(), -std::numeric_limits<double>::infinity());
    // 1. The forces at every position.
    for (long i = 0; i < positions; ++i) {
      const double* flex = &t.flex[i * n2];
      const char* on = &t.on[i * nc];
      // A = I + S G over the wheels on the deck, each entry's terms in the order of j.
      for (int r = 0; r < nc; ++r) {
        for (int k = 0; k < nc; ++k) {
          double a[kL];
          for (int l = 0; l < kL; ++l) a[l] = r == k ? 1.0 : 0.0;
          if (on[k]) {
            for (int j = 0; j < nc; ++j) {
              if (!on[j]) continue;
              MulAddRow<kL>(flex[j * nc + k], &S[(r * nc + j) * kL], a);
            }
          }
          std::copy(a, a + kL, &A[(r * nc + k) * kL]);
        }
      }
      double* Pi = &P[i * nc * kL];
      std::copy(Wl.begin(), Wl.end(), Pi);
      if (nc <= kMaxSmallSystem) {
        FactorLULanes<kL>(nc, A.data(), piv.data(), regular);
        SolveLULanes<kL>(nc, A.data(), piv.data(), Pi);
        for (int l = 0; l < kL; ++l) {
          if (regular[l]) continue;
          for (int r = 0; r < nc; ++r) Pi[r * kL + l] = Wl[r * kL + l];
        }
      }
      // The deflections under the wheels on the deck (the scale's share of them).
      for (int j = 0; j < nc; ++j) {
        if (!on[j]) continue;
        double wj[kL];
        for (int l = 0; l < kL; ++l) wj[l] = 0;
        for (int k = 0; k < nc; ++k) {
          const double f = flex[j * nc + k];
          const double* __restrict pk = &Pi[k * kL];
          for (int l = 0; l < kL; ++l) wj[l] -= f * pk[l];
        }
        for (int l = 0; l < kL; ++l) wc_scale[l] = std::max(wc_scale[l], std::abs(wj[l]));
      }
      double* mn = &pmin[(i / kB) * nc * kL];
      double* mx = &pmax[(i / kB) * nc * kL];
      for (int e = 0; e < nc * kL; ++e) {
        mn[e] = std::min(mn[e], Pi[e]), mx[e] = std::max(mx[e], Pi[e]);
        if (!(std::abs(Pi[e]) <= std::numeric_limits<double>::max())) finite[e % kL] = 0;
      }
    }
    // 2. Effect by effect.
    for (int l = 0; l < lanes; ++l) variants[first + l]->statics = EmptyReference(no, at.step);
    auto value = [&](long i, int p, int l) {
      const double* f = &t.influence[i * ne + static_cast<std::size_t>(p) * nc];
      const double* Pi = &P[i * nc * kL + l];
      double w = 0;
      for (int k = 0; k < nc; ++k) w += f[k] * Pi[k * kL];
      return w;
    };
    auto add_block = [&](long b, int p, int l, StaticReference* ref) {
      for (long i = b * kB; i < std::min(positions, (b + 1) * kB); ++i)
        AddValue(at.At(i), value(i, p, l), p, ref);
    };
    for (int p = 0; p < no; ++p) {
      // Unpruned (asked for, or a lane with a force that is not finite): every block.
      for (int l = 0; l < lanes; ++l) {
        if (prune && finite[l]) continue;
        for (long b = 0; b < blocks; ++b) add_block(b, p, l, &variants[first + l]->statics);
      }
      if (!prune) continue;
      // Each block's bounds: the interval sum of influence x force over the block's ranges, and
      // a margin of 1e-12 of the sum of their magnitudes, far above the rounding of either
      // sum (nc + 4 roundings of 1.1e-16 each).
      for (long b = 0; b < blocks; ++b) {
        const double* hi = &t.hi[b * ne + static_cast<std::size_t>(p) * nc];
        const double* lo = &t.lo[b * ne + static_cast<std::size_t>(p) * nc];
        double u[kL], d[kL], m[kL];
        for (int l = 0; l < kL; ++l) u[l] = d[l] = m[l] = 0;
        for (int k = 0; k < nc; ++k) {
          const double h = hi[k], o = lo[k], size = std::max(std::abs(h), std::abs(o));
          const double* __restrict mx = &pmax[(b * nc + k) * kL];
          const double* __restrict mn = &pmin[(b * nc + k) * kL];
          for (int l = 0; l < kL; ++l) {
            const double a = h * mx[l], c = h * mn[l], e = o * mx[l], g = o * mn[l];
            u[l] += std::max(std::max(a, c), std::max(e, g));
            d[l] += std::min(std::min(a, c), std::min(e, g));
            m[l] += size * std::max(std::abs(mx[l]), std::abs(mn[l]));
          }
        }
        for (int l = 0; l < kL; ++l) {
          up[b * kL + l] = u[l], low[b * kL + l] = d[l];
          margin[b * kL + l] = 1e-12 * m[l] + 1e-300;
        }
      }
      for (int l = 0; l < lanes; ++l) {
        if (!finite[l]) continue;  // evaluated everywhere above
        StaticReference* ref = &variants[first + l]->statics;
        // The blocks of the largest upper and the smallest lower bound, exactly: values that
        // are; then every block that can reach them, in order (invariant 2).
        long bmax = 0, bmin = 0;
        for (long b = 1; b < blocks; ++b) {
          if (up[b * kL + l] > up[bmax * kL + l]) bmax = b;
          if (low[b * kL + l] < low[bmin * kL + l]) bmin = b;
        }
        double reach_max = -std::numeric_limits<double>::infinity();
        double reach_min = std::numeric_limits<double>::infinity();
        for (long i = bmax * kB; i < std::min(positions, (bmax + 1) * kB); ++i)
          reach_max = std::max(reach_max, value(i, p, l));
        for (long i = bmin * kB; i < std::min(positions, (bmin + 1) * kB); ++i)
          reach_min = std::min(reach_min, value(i, p, l));
        for (long b = 0; b < blocks; ++b) {
          const double u = up[b * kL + l], d = low[b * kL + l], m = margin[b * kL + l];
          if (u + m < reach_max && d - m > reach_min) continue;  // NaN bounds: evaluated
          add_block(b, p, l, ref);
        }
      }
    }
    // 3. The deflection scale: the largest static |w| of the deflections and under the wheels
    //    (the maximum of every position's, so the same whichever positions reached it).
    for (int l = 0; l < lanes; ++l) {
      StaticReference& ref = variants[first + l]->statics;
      for (int p = 0; p < no; ++p)
        if (tab.is_deflection[p]) ref.w_scale = std::max(ref.w_scale, ref.w_max_abs[p]);
      ref.w_scale = std::max(ref.w_scale, wc_scale[l]);
    }
  }
}

}  // namespace bridgemc::internal

// The static reference of many vehicles from one table (coupling/static_table.hpp): its
// invariants 1 (a vehicle's reference is the bits of that vehicle alone, whatever its chunk) and
// 2 (pruning changes no bit), against the scalar computation it replaced, written out here: per
// position A = I + S G over the wheels on the deck, SolveSmall, every effect the tabulated map of
// the forces, the extremes by AddToReference's rule. The table is made up (smooth influences
// with peaks in other blocks, ties, wheels entering and leaving), so that the extremes fall
// anywhere; the crossing's own table is checked by test_vehicle_parameters.cpp.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <limits>

#include "coupling/small_solve.hpp"
#include "coupling/static_table.hpp"

using namespace bridgemc;
using namespace bridgemc::internal;

namespace {

constexpr int kContacts = 6, kEffects = 7;

struct Made {
  StaticTable table;
  CrossingTables tab;
  ReferencePositions at;
};

Made MakeTable(long positions) {
  Made m;
  m.tab.nc = kContacts, m.tab.no = kEffects;
  m.tab.is_deflection = {1, 1, 0, 0, 1, 0, 0};
  m.at.begin = -12.0, m.at.step = 0.02, m.at.count = positions - 1;
  m.at.end = m.at.begin + m.at.count * m.at.step - 0.007;  // the last position clamped
  StaticTable& t = m.table;
  t.positions = positions;
  const int nc = kContacts, no = kEffects;
  t.flex.assign(positions * nc * nc, 0.0);
  t.influence.assign(positions * no * nc, 0.0);
  t.on.assign(positions * nc, 0);
  for (long i = 0; i < positions; ++i) {
    const double s = static_cast<double>(i) / positions;
    for (int j = 0; j < nc; ++j) {
      // Wheel j on the deck from 3 % + 5 j % of the way to 5 j % before the end.
      t.on[i * nc + j] = s > 0.03 + 0.05 * j && s < 1.0 - 0.05 * j;
    }
    for (int j = 0; j < nc; ++j) {
      if (!t.on[i * nc + j]) continue;
      for (int k = 0; k < nc; ++k) {
        if (!t.on[i * nc + k]) continue;
        t.flex[(i * nc + j) * nc + k] =
            1e-7 * (1.0 + 0.5 * std::sin(3.0 * s)) * std::exp(-std::abs(j - k) * 0.7);
      }
      for (int p = 0; p < no; ++p) {
        // Peaks at other places per effect; a plateau for p = 3 (wheel 0's force alone over 40 %
        // of the way: values within a few per cent of each other over a dozen blocks, whose
        // largest the bounds must leave in); a sign change for p = 5; zero for p = 6 until
        // halfway.
        const double c = 0.15 + 0.11 * p + 0.01 * j;
        double v = std::exp(-std::pow((s - c) / 0.05, 2)) -
                   0.3 * std::exp(-std::pow((s - c - 0.2) / 0.04, 2));
        if (p == 3) v = j == 0 && s > 0.3 && s < 0.7 ? 1e-3 : 0.0;
        if (p == 5) v = std::sin(9.0 * s + j) * 1e3;
        if (p == 6) v = s < 0.5 ? 0.0 : (s - 0.5) * 1e-3;
        t.influence[(i * no + p) * nc + j] = v;
      }
    }
  }
  BoundInfluences(no, nc, &t);
  return m;
}

VehicleVariant MakeVehicle(int which) {
  VehicleVariant v;
  v.S = Eigen::MatrixXd::Zero(kContacts, kContacts);
  for (int j = 0; j < kContacts; ++j) {
    v.W.push_back(4e4 + 7e3 * ((j + which) % 3) + 100.0 * which);
    v.S(j, j) = 8e5 * (1.0 + 0.1 * which) + 1e4 * j;
    if (j + 1 < kContacts) v.S(j, j + 1) = v.S(j + 1, j) = -2e5 * (1.0 + 0.05 * which);
  }
  return v;
}

// The scalar computation, position by position (what Crossing computed before the table's
// chunks): the same flexibilities, products and order, SolveSmall, AddToReference.
// `w3`, if given: effect 3 at every position.
StaticReference Scalar(const Made& m, const VehicleVariant& v, std::vector<double>* w3 = nullptr) {
  const int nc = kContacts, no = kEffects;
  StaticReference ref = EmptyReference(no, m.at.step);
  std::vector<double> A(nc * nc), P(nc), w(no), wc(nc);
  for (long i = 0; i <= m.at.count; ++i) {
    const double* flex = &m.table.flex[i * nc * nc];
    const double* infl = &m.table.influence[i * no * nc];
    const char* on = &m.table.on[i * nc];
    std::fill(A.begin(), A.end(), 0.0);
    std::copy(v.W.begin(), v.W.end(), P.begin());
    for (int j = 0; j < nc; ++j) A[j * nc + j] = 1.0;
    for (int j = 0; j < nc; ++j) {
      if (!on[j]) continue;
      for (int k = 0; k < nc; ++k) {
        if (!on[k]) continue;
        const double g = flex[j * nc + k];
        for (int r = 0; r < nc; ++r) A[r * nc + k] += v.S(r, j) * g;
      }
    }
    SolveSmall(nc, A.data(), P.data());
    for (int p = 0; p < no; ++p) {
      double x = 0;
      for (int k = 0; k < nc; ++k) x += infl[p * nc + k] * P[k];
      w[p] = x;
    }
    for (int j = 0; j < nc; ++j) {
      double x = 0;
      for (int k = 0; k < nc; ++k) x -= flex[j * nc + k] * P[k];
      wc[j] = on[j] ? x : 0.0;
    }
    AddToReference(m.tab, m.at.At(i), w.data(), wc.data(), &ref);
    if (w3) w3->push_back(w[3]);
  }
  return ref;
}

bool Same(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0 || (std::isnan(a) && std::isnan(b));
}

void RequireSameBits(const StaticReference& a, const StaticReference& b) {
  REQUIRE(a.max.size() == b.max.size());
  for (std::size_t p = 0; p < a.max.size(); ++p) {
    INFO("effect " << p);
    CHECK(Same(a.max[p], b.max[p]));
    CHECK(Same(a.min[p], b.min[p]));
    CHECK(Same(a.w_max_abs[p], b.w_max_abs[p]));
    CHECK(Same(a.at_front_x[p], b.at_front_x[p]));
  }
  CHECK(Same(a.w_scale, b.w_scale));
  CHECK(a.step == b.step);
}

}  // namespace

TEST_CASE("drawn vehicles' static references from one table: each the scalar bits, pruned or not",
          "[unit]") {
  // 11 vehicles: a chunk of 8 and one of 3 (padded); one has an infinite static load, so that
  // its forces are not finite (no bound holds: it is evaluated everywhere).
  const Made m = MakeTable(1000);  // 32 blocks, the last short
  std::vector<VehicleVariant> vehicles;
  for (int i = 0; i < 11; ++i) vehicles.push_back(MakeVehicle(i));
  vehicles[9].W[2] = std::numeric_limits<double>::infinity();
  std::vector<VehicleVariant*> all;
  for (auto& v : vehicles) all.push_back(&v);

  std::vector<VehicleVariant> unpruned = vehicles;
  std::vector<VehicleVariant*> all_unpruned;
  for (auto& v : unpruned) all_unpruned.push_back(&v);
  ReferencesFromTable(m.table, m.tab, m.at, all);
  ReferencesFromTable(m.table, m.tab, m.at, all_unpruned, false);
  for (int i = 0; i < 11; ++i) {
    INFO("vehicle " << i);
    const StaticReference scalar = Scalar(m, vehicles[i]);
    RequireSameBits(vehicles[i].statics, scalar);
    RequireSameBits(unpruned[i].statics, scalar);
    // Alone, in another chunk: the same bits (invariant 1).
    VehicleVariant alone = MakeVehicle(i);
    alone.W = vehicles[i].W;
    VehicleVariant* one = &alone;
    ReferencesFromTable(m.table, m.tab, m.at, {&one, 1});
    RequireSameBits(alone.statics, scalar);
  }
  // The made-up table puts the extremes where pruning must find them: the largest values of
  // the effects lie in at least four different blocks; effect 3's plateau is that flat.
  std::vector<long> blocks;
  for (int p = 0; p < kEffects; ++p) {
    const long b = std::lround((vehicles[0].statics.at_front_x[p] - m.at.begin) / m.at.step) /
                   StaticTable::kBlock;
    if (std::find(blocks.begin(), blocks.end(), b) == blocks.end()) blocks.push_back(b);
  }
  CHECK(blocks.size() >= 4);
  std::vector<double> w3;
  Scalar(m, vehicles[0], &w3);
  double top = 0, bottom = std::numeric_limits<double>::infinity();
  long plateau = 0;
  for (double w : w3) {
    if (w == 0) continue;
    ++plateau, top = std::max(top, w), bottom = std::min(bottom, w);
  }
  CHECK(plateau >= 12 * StaticTable::kBlock);
  CHECK(top - bottom < 0.1 * top);
  CHECK(vehicles[0].statics.max[3] == top);
}

TEST_CASE("the lanes' LU factors are FactorLU's and SolveLU's bits, lane by lane", "[unit]") {
  // Eight systems of 5 with pivots of their own (one needs an exchange at every column, one is
  // singular: a column of zeros): FactorLULanes / SolveLULanes against FactorLU / SolveLU<1> on
  // each alone.
  constexpr int n = 5, W = 8;
  std::vector<double> A(n * n * W), b(n * W);
  std::vector<std::vector<double>> one(W, std::vector<double>(n * n)),
      rhs(W, std::vector<double>(n));
  for (int l = 0; l < W; ++l) {
    for (int r = 0; r < n; ++r) {
      for (int k = 0; k < n; ++k) {
        double a = std::sin(1.3 * r + 0.7 * k + l) + (r == k ? 2.0 + 0.1 * l : 0.0);
        if (l == 3) a = (k == (r + 1) % n ? 5.0 : 0.1 * std::cos(r + 2.0 * k));  // exchanges
        if (l == 6 && k == 2) a = 0.0;  // a zero column: a zero pivot, exactly
        one[l][r * n + k] = a;
        A[(r * n + k) * W + l] = a;
      }
      rhs[l][r] = std::cos(0.9 * r + l);
      b[r * W + l] = rhs[l][r];
    }
  }
  std::vector<int> piv(n * W);
  char regular[W];
  FactorLULanes<W>(n, A.data(), piv.data(), regular);
  SolveLULanes<W>(n, A.data(), piv.data(), b.data());
  for (int l = 0; l < W; ++l) {
    INFO("lane " << l);
    int p1[n];
    const bool ok = FactorLU(n, one[l].data(), p1);
    CHECK(static_cast<bool>(regular[l]) == ok);
    if (!ok) continue;
    SolveLU<1>(n, one[l].data(), p1, rhs[l].data(), 1);
    for (int e = 0; e < n * n; ++e) CHECK(Same(A[e * W + l], one[l][e]));
    for (int r = 0; r < n; ++r) {
      CHECK(piv[r * W + l] == p1[r]);
      CHECK(Same(b[r * W + l], rhs[l][r]));
    }
  }
  CHECK_FALSE(regular[6]);
  CHECK(piv[0 * W + 3] != 0);
}

// The static reference of many vehicles on one crossing (drawn vehicles: a study draws one per
// sample), from a table of what they share: per leader position, which wheels are on the deck,
// the static flexibility between them and every effect per unit force of each wheel. A vehicle
// then costs one small system per position (its static stiffness S against that flexibility)
// instead of an evaluation of the deck there.
//
// Invariants:
//   1. A vehicle's reference is the same bits whether computed alone or with others, in any
//      order or chunk (ReferencesFromTable: a lane of a SIMD chunk has the arithmetic of one
//      vehicle alone, lane by lane; FactorLULanes and SolveLULanes).
//   2. Pruning changes no bit: the effects are evaluated only in the blocks of positions whose
//      bounds can reach the effect's extremes; a block left out holds, with a margin that covers
//      the rounding of both the bound and the value, only values strictly inside (min, max) and
//      of |value| strictly below the largest, so the extremes, the largest |value|, its first
//      position and the deflection scale are those of every position evaluated (tested:
//      test_vehicle_parameters.cpp, pruned against unpruned).
#pragma once

#include <span>
#include <vector>

#include "bridgemc/crossing.hpp"
#include "coupling/crossing_tables.hpp"

namespace bridgemc::internal {

// Per position of the static reference (Crossing::TabulateStatics): which wheels are on the deck,
// the flexibility between them (nc x nc), and every effect per unit force of each (no x nc);
// per block of kBlock positions, each effect's per-unit-force influence's largest and
// smallest value there (no x nc), the bounds that prune (invariant 2).
struct StaticTable {
  static constexpr int kBlock = 32;
  long positions = 0;
  std::vector<double> flex, influence;
  std::vector<char> on;
  std::vector<double> hi, lo;
};

// The leader positions of the reference: begin + i step for i = 0..count, the last clamped to
// end (Crossing::Positions()).
struct ReferencePositions {
  double begin = 0, end = 0, step = 0;
  long count = 0;
  double At(long i) const;
};

// The table's bounds per block, from its influences (TabulateStatics, once).
void BoundInfluences(int effects, int contacts, StaticTable* table);

// A reference with nothing seen yet, and one position's values added to it (w: every effect,
// wc: the deflection under every wheel, x: the foremost contact there): the one rule of a
// reference's extremes, its largest |value| (the first position that reaches it) and the
// deflection scale.
StaticReference EmptyReference(int effects, double step);
void AddToReference(const CrossingTables& tables, double x, const double* w, const double* wc,
                    StaticReference* ref);

// Every variant's statics from the table (its S and static loads W), eight at a time; `prune`
// false evaluates every effect at every position (the test of invariant 2).
void ReferencesFromTable(const StaticTable& table, const CrossingTables& tables,
                         const ReferencePositions& positions,
                         std::span<VehicleVariant* const> variants, bool prune = true);

}  // namespace bridgemc::internal

// Eigen's dense products (the Ritz eigenproblems, the static basis, the crossing's tables) cut
// their operands into blocks sized from the CPU's cache sizes, which Eigen reads from the CPU
// when it first needs them. The block sizes fix the order in which partial sums are added, so
// without this the same binary computes different bits on CPUs with different caches (measured:
// a 32 KiB L1 and a 48 KiB L1 gave DAFs 3.5e-9 apart, which an iterative coupling amplifies from
// the modes' last bits; the fixtures in tests/data were made on a 48 KiB L1).
//
// Invariant: every Eigen product of the engine runs with the cache sizes below, whatever CPU it
// runs on; PinEigenBlocking() is called by the constructors of BeamBasis and TransverseBasis,
// which every deck (RitzPlate) and static basis (StaticBasis) builds before its first product,
// and by the finite-element deck's (FeDeck) before its eigen-solve. A
// sample's bits are then a function of its inputs and the binary (test_batch.cpp: "a sample's bits
// do not depend on the CPU's cache sizes").
#pragma once

namespace bridgemc::internal {

// The sizes Eigen blocks for, in bytes: an L1 data cache of 48 KiB, an L2 of 1.25 MiB and an L3
// of 32 MiB (a recent x86-64 core). Only speed depends on how well they fit the CPU.
constexpr long kEigenL1Bytes = 48 * 1024, kEigenL2Bytes = 1280 * 1024,
               kEigenL3Bytes = 32 * 1024 * 1024;

// Sets Eigen's cache sizes to the ones above unless they are set already (thread-safe).
void PinEigenBlocking();

}  // namespace bridgemc::internal

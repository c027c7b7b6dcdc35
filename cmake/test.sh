#!/bin/sh
# The whole test suite on a fresh machine: install what is missing, build, run every test with
# ctest; then build the fuzz targets with Clang and the sanitizers (build-fuzz) and fuzz each
# for a short while. BRIDGEMC_LONG=1 runs the checks labelled "long" in their full form and
# fuzzes each target for 10 minutes.
set -eu
cd "$(dirname "$0")/.."
./cmake/build.sh -DBRIDGEMC_WERROR=ON
ctest --test-dir build -j "$(nproc)" --output-on-failure
cmake -S . -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ -DBRIDGEMC_FUZZ=ON -DBRIDGEMC_TESTS=OFF -DBRIDGEMC_WERROR=ON \
  -DBRIDGEMC_NATIVE=OFF -DBRIDGEMC_MPI=OFF -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build build-fuzz -j "$(nproc)"
ctest --test-dir build-fuzz -j "$(nproc)" -L fuzz --output-on-failure

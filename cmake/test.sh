#!/bin/sh
# The whole test suite on a fresh machine: install what is missing, build, run every test with
# ctest. BRIDGEMC_LONG=1 runs the checks labelled "long" in their full form.
set -eu
cd "$(dirname "$0")/.."
./cmake/build.sh
ctest --test-dir build -j "$(nproc)" --output-on-failure

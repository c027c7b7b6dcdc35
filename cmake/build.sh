#!/bin/sh
# Installs what is missing and builds bridgemc (Release) in ./build. Shared by main.sh and test.sh;
# its arguments go to cmake's configuration (test.sh: -DBRIDGEMC_WERROR=ON).
set -eu
cd "$(dirname "$0")/.."
./cmake/bootstrap.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
cmake --build build -j "$(nproc)"

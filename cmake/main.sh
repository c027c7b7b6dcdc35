#!/bin/sh
# The main job on a fresh machine: install what is missing, build Release, and run the example
# (the modes of the paper's deck).
set -eu
cd "$(dirname "$0")/.."
./cmake/build.sh
build/bridgemc modes examples/paper.json

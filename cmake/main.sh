#!/bin/sh
# The main job on a fresh machine: install what is missing, build Release, run the example study
# (examples/study_small.json) into build/study_small.sqlite on every core, and print its report.
set -eu
cd "$(dirname "$0")/.."
./cmake/build.sh
build/bridgemc study run examples/study_small.json --db build/study_small.sqlite --threads "$(nproc)" --replace
build/bridgemc study report --db build/study_small.sqlite

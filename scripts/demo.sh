#!/usr/bin/env bash
# Builds the examples and runs the demo: the replay tool on a bundled
# non-smooth command stream for joint theta32, printing a summary.
# Usage: scripts/demo.sh
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
cmake -S . -B build-demo -DCMAKE_BUILD_TYPE=Release -DARMS_BUILD_TESTS=OFF -DARMS_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build build-demo -j "$(nproc)" --target arms_replay
build-demo/examples/replay/arms_replay --joint theta32 --input examples/data/nonsmooth.csv \
  --output build-demo/nonsmooth_replayed.csv --summary
echo "replayed stream written to build-demo/nonsmooth_replayed.csv"

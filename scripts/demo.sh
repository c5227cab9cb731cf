#!/usr/bin/env bash
# Builds the examples and runs the demo:
#  1. the paper's Exp. 1 on the mock plant (joint theta32: trajectory
#     modification + PSMC): prints the numbers a reader checks and writes the
#     CSV and the figure into build-demo/exp1/;
#  2. the replay tool on the bundled non-smooth command stream, with a summary.
# Usage: scripts/demo.sh
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh python3-matplotlib
cmake -S . -B build-demo -DCMAKE_BUILD_TYPE=Release -DARMS_BUILD_TESTS=OFF -DARMS_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build build-demo -j "$(nproc)" --target exp1_joint_control arms_replay
build-demo/examples/exp1_joint_control/exp1_joint_control --output-dir build-demo/exp1
echo
build-demo/examples/replay/arms_replay --joint theta32 --input examples/data/nonsmooth.csv \
  --output build-demo/nonsmooth_replayed.csv --summary
echo "replayed stream written to build-demo/nonsmooth_replayed.csv"

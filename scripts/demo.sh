#!/usr/bin/env bash
# Builds the examples and runs the demo:
#  1. the paper's Exp. 1 on the mock plant (joint theta32: trajectory
#     modification + PSMC): prints the numbers a reader checks and writes the
#     CSV and the figure into build-demo/exp1/;
#  2. the replay tool on the bundled non-smooth command stream, with a summary;
#  3. the whole robot: arms_rt_runner, the two real-time threads on the mock
#     board, 10 s of the bundled demo scenario (stand up, stand down, walk,
#     drive), with the latency statistics; log in build-demo/rt_runner_log.csv.
# Usage: scripts/demo.sh [--no-plot]
#   --no-plot: no figure, so Debian's matplotlib (a few dozen packages) is not installed either.
set -euo pipefail
cd "$(dirname "$0")/.."
plot=yes
case ${1:-} in
  "") ;;
  --no-plot) plot=no ;;
  --help|-h) sed -n '2,/^set /p' "$0" | sed '$d; s/^# \{0,1\}//'; exit 0 ;;
  *) echo "demo.sh: unknown argument '$1' (--no-plot, --help)" >&2; exit 2 ;;
esac
if [[ $plot == yes ]]; then
  echo "demo: the build's packages, and python3-matplotlib for the Exp. 1 figure (skip it: --no-plot)"
  scripts/install-deps.sh python3-matplotlib
else
  scripts/install-deps.sh
fi
echo "demo: building exp1_joint_control, arms_replay and arms_rt_runner into build-demo/ ..."
cmake -S . -B build-demo -DCMAKE_BUILD_TYPE=Release -DARMS_BUILD_TESTS=OFF -DARMS_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build build-demo -j "$(nproc)" --target exp1_joint_control arms_replay arms_rt_runner >/dev/null
exp1_options=(--output-dir build-demo/exp1)
[[ $plot == no ]] && exp1_options+=(--no-plot)
build-demo/examples/exp1_joint_control/exp1_joint_control "${exp1_options[@]}"
echo
build-demo/examples/replay/arms_replay --joint theta32 --input examples/data/nonsmooth.csv \
  --output build-demo/nonsmooth_replayed.csv --summary
echo "replayed stream written to build-demo/nonsmooth_replayed.csv"
echo
# --watchdog-ms 100: the default 2 ms is for a real-time kernel; a VM's descheduling exceeds it (26 ms seen).
build-demo/examples/rt_runner/arms_rt_runner --duration 10 --scenario examples/scenarios/demo.csv \
  --watchdog-ms 100 --log build-demo/rt_runner_log.csv

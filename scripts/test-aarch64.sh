#!/usr/bin/env bash
# Cross-builds the per-sample test suites for 64-bit ARM Linux (g++-aarch64-linux-gnu, GoogleTest
# from Debian's sources) and runs them under qemu-aarch64 (qemu-user) through ctest. Never
# examples, benchmarks, MuJoCo, fuzzers, the KDL cross-check, package or tool tests.
# Usage: scripts/test-aarch64.sh [--all] [-- ctest arguments]   (build in build-aarch64/, or $ARMS_AARCH64_BUILD_DIR)
#   default: the largest per-sample suites (what CI runs: cross-compiling every suite on CI's
#            two cores takes longer than CI has);
#   --all:   every test of the trajectory, qp, control, kinematics and robot areas.
# The random-instance counts are scaled by ARMS_TEST_SCALE (default here 0.1, to keep the
# emulated run short).
set -euo pipefail
cd "$(dirname "$0")/.."
all=0
if [[ ${1:-} == --all ]]; then all=1; shift; fi
if [[ ${1:-} == -- ]]; then shift; fi
scripts/install-deps.sh g++-aarch64-linux-gnu qemu-user
build=${ARMS_AARCH64_BUILD_DIR:-build-aarch64}
executables="qp_test_rate_qp;trajectory_test_joint_trajectory_modifier;control_test_psmc;control_test_joint_controller;kinematics_test_leg_arm;robot_test_robot_controller"
if ((all)); then executables=""; fi
cmake -S . -B "$build" -DCMAKE_TOOLCHAIN_FILE=cmake/toolchains/aarch64-linux-gnu.cmake \
      -DCMAKE_BUILD_TYPE=Release -DARMS_WARNINGS_AS_ERRORS=ON \
      -DARMS_BUILD_EXAMPLES=OFF -DARMS_BUILD_BENCHMARKS=OFF \
      -DARMS_TEST_AREAS="trajectory;qp;control;kinematics;robot" -DARMS_TEST_EXECUTABLES="$executables" \
      -DARMS_TEST_SKIP=kinematics_test_kdl_crosscheck >/dev/null
build_start=$(date +%s)
cmake --build "$build" -j "$(nproc)"
test_start=$(date +%s)
ARMS_TEST_SCALE=${ARMS_TEST_SCALE:-0.1} ctest --test-dir "$build" --output-on-failure -j "$(nproc)" "$@"
end=$(date +%s)
echo "aarch64: build $((test_start - build_start)) s, tests under qemu-aarch64 $((end - test_start)) s"

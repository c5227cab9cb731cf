#!/usr/bin/env bash
# Builds arms_control with warnings as errors and runs the whole test suite.
# Usage: scripts/test.sh            (Release build in build/)
#        scripts/test.sh --sanitize (AddressSanitizer + UBSan build in build-asan/)
# Extra arguments after -- go to ctest, e.g. scripts/test.sh -- -R trajectory
set -euo pipefail
cd "$(dirname "$0")/.."
mode=release
if [[ ${1:-} == --sanitize ]]; then mode=sanitize; shift; fi
if [[ ${1:-} == -- ]]; then shift; fi
scripts/install-deps.sh
jobs=$(nproc)
if [[ $mode == sanitize ]]; then
  build=build-asan
  cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DARMS_WARNINGS_AS_ERRORS=ON \
        -DARMS_SANITIZE=address,undefined -DARMS_BUILD_BENCHMARKS=OFF >/dev/null
  export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
else
  build=build
  cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DARMS_WARNINGS_AS_ERRORS=ON >/dev/null
fi
cmake --build "$build" -j "$jobs"
ctest --test-dir "$build" --output-on-failure -j "$jobs" "$@"

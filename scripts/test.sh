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
  # -g1 (line tables: the sanitizers' stack traces keep function, file and line) instead of
  # RelWithDebInfo's full -g: the debug information of the Eigen-heavy tests was about 40 % of
  # this build's compile time; same -O2, so the tests run as fast as before. The Cortex-M7 image
  # is a cross build the sanitizers do not reach: the Release build runs it. The fuzz targets'
  # replays are left out: scripts/fuzz.sh runs the same inputs under clang's ASan + UBSan. So are
  # the packaging and C++17 checks (tests/CMakeLists.txt): they compile and install, and run no code
  # of this build.
  cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g1 -DNDEBUG" \
        -DARMS_WARNINGS_AS_ERRORS=ON -DARMS_SANITIZE=address,undefined -DARMS_BUILD_BENCHMARKS=OFF \
        -DARMS_WITH_CORTEX_M7=OFF -DARMS_FUZZ_REPLAYS=OFF >/dev/null
  export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
  # Half the random instances of the randomized tests (tests/support/test_main.cpp): the sanitizers look
  # for memory and undefined-behaviour faults on the same paths, the Release build runs them all.
  export ARMS_TEST_SCALE=${ARMS_TEST_SCALE:-0.5}
else
  build=build
  cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DARMS_WARNINGS_AS_ERRORS=ON >/dev/null
fi
cmake --build "$build" -j "$jobs"
ctest --test-dir "$build" --output-on-failure -j "$jobs" "$@"

#!/usr/bin/env bash
# Builds the libFuzzer targets of tests/fuzz with clang (ASan + UBSan) and runs each for a while
# on top of the committed seed corpus and regression inputs.
# Usage: scripts/fuzz.sh [seconds per target, default 60] [parallel targets, default 2] [target ...]
#   e.g. scripts/fuzz.sh 600 1 fuzz_trajectory
# Working corpora grow in build-fuzz/corpus/<name>/ (kept between runs, never committed);
# a crash leaves its input in build-fuzz/artifacts/<name>/: copy it to
# tests/fuzz/regression/<name>/ (CTest then replays it) and fix the cause.
# Exit status: 0 when every target ran its time without a crash, 1 otherwise.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
parallel=${2:-2}
shift $(( $# > 2 ? 2 : $# )) || true
scripts/install-deps.sh clang
major=$(clang++ --version | sed -n 's/.*clang version \([0-9]*\).*/\1/p' | head -1)
if ! ls "$(clang++ -print-resource-dir)"/lib/linux/libclang_rt.fuzzer-*.a >/dev/null 2>&1; then
  scripts/install-deps.sh "libclang-rt-${major}-dev"
fi
build=build-fuzz
CC=clang CXX=clang++ cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g1 -DNDEBUG" -DARMS_BUILD_FUZZERS=ON \
  -DARMS_BUILD_EXAMPLES=OFF -DARMS_BUILD_BENCHMARKS=OFF -DARMS_WARNINGS_AS_ERRORS=ON >/dev/null
if (( $# > 0 )); then
  targets=("$@")
  cmake --build "$build" -j "$(nproc)" --target "${targets[@]}"
else
  mapfile -t targets < <(cd tests/fuzz && ls fuzz_*.cpp | sed 's/\.cpp$//')
  cmake --build "$build" -j "$(nproc)" --target arms_fuzzers  # all at once: parallel across targets
fi
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
run_one() {
  local name=$1 short=${1#fuzz_}
  local corpus=$build/corpus/$short artifacts=$build/artifacts/$short
  mkdir -p "$corpus" "$artifacts"
  local seeds=(tests/fuzz/corpus/"$short")
  [[ -d tests/fuzz/regression/$short ]] && seeds+=(tests/fuzz/regression/"$short")
  local log=$build/$name.log
  if "$build/tests/fuzz/$name" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
       -artifact_prefix="$artifacts/" "$corpus" "${seeds[@]}" >"$log" 2>&1; then
    local runs
    runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
    echo "$name: ok, ${runs:-?} executions in ${seconds} s, corpus $(ls "$corpus" | wc -l) inputs"
  else
    echo "$name: FAILED (see $log; inputs in $artifacts/)"
    grep -m5 -E "promise broken|ERROR|runtime error|deadly signal" "$log" || true
    return 1
  fi
}
passed=0
failed=0
pids=()
collect() { if wait "$1"; then passed=$((passed + 1)); else failed=$((failed + 1)); fi; }
for name in "${targets[@]}"; do
  run_one "$name" &
  pids+=($!)
  if (( ${#pids[@]} >= parallel )); then
    collect "${pids[0]}"
    pids=("${pids[@]:1}")
  fi
done
for pid in "${pids[@]}"; do collect "$pid"; done
echo "fuzz: $passed passed, $failed failed"
(( failed == 0 ))

#!/usr/bin/env bash
# Instructions per call of the composed step, PSMC and one whole-robot period over the realistic, busy,
# worst and limit streams, counted by valgrind's callgrind (benchmarks/bench_instructions.cpp): repeatable on a
# shared, noisy machine, where times are not. Prints a Markdown table: median and maximum instructions per
# call, the call where the maximum is, and the maximum over the realistic median of the same row group.
# Usage: scripts/count_instructions.sh [build dir, default build] [what ...]   (what: step psmc robot)
#   e.g. scripts/count_instructions.sh build step
# Needs valgrind (Debian: valgrind) and a build with -DARMS_BUILD_BENCHMARKS=ON (Release); builds the
# driver. About 10 s per row (the per-call dumps dominate); the temporary dumps (up to 0.6 GB) are removed.
# Exit status: 0, 1 when a run failed, 2 on bad usage.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
shift $(( $# > 0 ? 1 : 0 )) || true
whats=("$@")
(( ${#whats[@]} > 0 )) || whats=(step psmc robot)
for w in "${whats[@]}"; do
  case $w in step|psmc|robot) ;; *) echo "count_instructions.sh: unknown target '$w' (step, psmc, robot)" >&2; exit 2 ;; esac
done
command -v valgrind >/dev/null || { echo "count_instructions.sh: valgrind is not installed (apt-get install valgrind)" >&2; exit 1; }
cmake --build "$build" --target bench_instructions -j2 >/dev/null
driver=$build/benchmarks/bench_instructions
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

echo "| what | stream | scalar | median | max | max at call | max / realistic median |"
echo "|---|---|---|---|---|---|---|"
for what in "${whats[@]}"; do
  for scalar in double float; do
    realistic_median=
    for stream in realistic busy worst limit; do
      rm -rf "$tmp/out" && mkdir "$tmp/out"
      valgrind --tool=callgrind --collect-atstart=no --instr-atstart=no --callgrind-out-file="$tmp/out/cg" \
        "$driver" "$what" "$stream" "$scalar" >"$tmp/log" 2>&1 || { cat "$tmp/log" >&2; exit 1; }
      # Dump n (cg.n, n >= 1): the first 16 bracket nothing (their median is the bracket's own cost).
      find "$tmp/out" -name 'cg.*' -print0 | xargs -0 awk '/^summary:/ { n = FILENAME; sub(/.*\./, "", n); print n, $2 }' |
        sort -n >"$tmp/counts"
      cal=$(head -n 16 "$tmp/counts" | awk '{ print $2 }' | sort -n | sed -n 8p)
      tail -n +17 "$tmp/counts" | awk -v c="$cal" '{ print $2 - c, NR - 1 }' >"$tmp/calls"  # instructions, call
      n=$(wc -l <"$tmp/calls")
      median=$(sort -n "$tmp/calls" | sed -n "$(( (n + 1) / 2 ))p" | awk '{ print $1 }')
      read -r max at < <(sort -k1,1nr -k2,2n "$tmp/calls" | head -n 1)
      [[ -n $realistic_median ]] || realistic_median=$median
      ratio=$(awk -v a="$max" -v b="$realistic_median" 'BEGIN { printf "%.2f", a / b }')
      echo "| $what | $stream | $scalar | $median | $max | $at | $ratio |"
    done
  done
done

#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Runs every shell block of README.md (```sh ... ```) as written, in order, from a tree whose
# entries are the source tree's top-level entries (symbolic links) and whose `build` is this
# build tree: `build/examples/...` in the README is what this build made, whatever its
# directory is called. A block right after a line
#   <!-- readme-test: skip REASON -->
# is not run (the quick start itself, long runs, hardware); the README says so beside it (the
# markers may be indented, like a block inside a list item). A block
# right after
#   <!-- readme-test: needs COMMAND -->
# runs only where COMMAND succeeds (e.g. matplotlib, which scripts/demo.sh installs and
# scripts/test.sh does not); otherwise it is listed as not run.
#
#   tests/readme/readme_commands.sh SOURCE_DIR BINARY_DIR WORK_DIR
set -euo pipefail
source_dir=$1 binary_dir=$2 work_dir=$3
rm -rf "$work_dir"
mkdir -p "$work_dir/tree"
for entry in "$source_dir"/* "$source_dir"/.ci; do
  name=$(basename "$entry")
  [[ -e $entry && $name != build* ]] && ln -s "$entry" "$work_dir/tree/$name"
done
ln -s "$binary_dir" "$work_dir/tree/build"

# Split the README into blocks: block_N.sh, and skipped.txt for those not run.
awk -v dir="$work_dir" '
  function flush_marker() { skip = 0 }
  !in_block && /^ *<!-- readme-test: skip .* -->/ { skip = 1; reason = $0; sub(/^ *<!-- readme-test: skip /, "", reason); sub(/ -->.*/, "", reason); next }
  !in_block && /^ *<!-- readme-test: needs .* -->/ { need = $0; sub(/^ *<!-- readme-test: needs /, "", need); sub(/ -->.*/, "", need); next }
  !in_block && /^ *```sh *$/ { in_block = 1; n++; start = NR; skipped = skip; skip = 0; needs = need; need = ""; text = ""; next }
  !in_block && NF > 0 { skip = 0; need = ""; next }
  in_block && /^ *``` *$/ {
    in_block = 0
    if (skipped) { printf "README.md:%d, %s:\n%s", start, reason, text >> (dir "/skipped.txt") }
    else {
      file = dir "/block_" sprintf("%03d", n) ".sh"
      printf "# README.md:%d\n%s", start, text > file
      if (needs != "") { print needs > (file ".needs") }
    }
    next
  }
  in_block { line = $0; sub(/^  /, "", line); text = text line "\n" }
  END { if (in_block) { print "README.md: a ```sh block is not closed" > "/dev/stderr"; exit 1 } }
' "$source_dir/README.md"

run=0
for block in "$work_dir"/block_*.sh; do
  [[ -e $block ]] || break
  where=$(head -1 "$block" | sed 's/^# //')
  if [[ -e $block.needs ]] && ! (cd "$work_dir/tree" && bash -c "$(cat "$block.needs")") >/dev/null 2>&1; then
    { echo "$where, needs $(cat "$block.needs") (not here):"; tail -n +2 "$block"; } >>"$work_dir/skipped.txt"
    echo "$where: not run (needs $(cat "$block.needs"))"
    continue
  fi
  if ! (cd "$work_dir/tree" && bash -euo pipefail "$block") >"$block.out" 2>&1; then
    echo "$where: the block failed:"; cat "$block"; echo "--- output:"; tail -40 "$block.out"
    exit 1
  fi
  echo "$where: ok"
  run=$((run + 1))
done
if ((run == 0)); then echo "README.md: no shell block was run"; exit 1; fi
echo "$run shell blocks run; not run:"
[[ -e $work_dir/skipped.txt ]] && sed 's/^/  /' "$work_dir/skipped.txt"
exit 0

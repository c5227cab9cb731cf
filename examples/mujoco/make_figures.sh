#!/bin/sh
# SPDX-License-Identifier: MIT
# Makes the figures docs/simulation.md shows: docs/figures/sim_NAME.png and sim_NAME_filmstrip.png for
# NAME in stand, exp2, exp3, exp6, exp4, exp7, exp5 (arms_sim with the defaults; the filmstrips halved and recompressed).
# Usage: examples/mujoco/make_figures.sh [BUILD_DIR [NAME ...]] (default: build, all of them), from the
# repository root.
set -eu
build=${1:-build}
[ $# -gt 0 ] && shift
names=${*:-stand exp2 exp3 exp6 exp4 exp7 exp5}
work=$(mktemp -d)
for e in $names; do
  "$build/examples/mujoco/arms_sim" --experiment "$e" --output-dir "$work/$e"
  cp "$work/$e/$e.png" "docs/figures/sim_$e.png"
  /usr/bin/python3 -c "
import sys, matplotlib
matplotlib.use('Agg')
import matplotlib.image as mi, matplotlib.pyplot as plt
a = mi.imread(sys.argv[1])
plt.imsave(sys.argv[2], a[::2, ::2])
" "$work/$e/${e}_filmstrip.png" "docs/figures/sim_${e}_filmstrip.png"
done
rm -rf "$work"

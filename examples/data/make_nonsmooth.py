#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Writes nonsmooth.csv: a deterministic, non-smooth command stream for theta32.

theta32 limits (include/arms/robot/arms_joints.hpp): angle -110..110 deg
(+-1.9199 rad), velocity +-14.97 rad/s, acceleration +-200 rad/s^2 (assumed).
6 s at T = 0.5 ms (12000 rows, columns t,cmd, rad), in segments:

  0.0-0.3 s  rest at 0
  0.3-1.2 s  steps: 0.6, -0.4, 0.2 rad (infinite velocity)
  1.2-2.0 s  a ramp at 25 rad/s, steeper than the velocity limit, -1 -> 1 rad
  2.0-3.0 s  beyond the angle limits: a ramp to 2.5 rad, then a step to -2.3 rad
  3.0-4.2 s  a square wave +-0.8 rad at 5 Hz
  4.2-6.0 s  a sine 0.6 sin(2 pi 1 Hz t) rad, inside all limits (3.8 rad/s, 24 rad/s^2)

Usage: /usr/bin/python3 make_nonsmooth.py > nonsmooth.csv
"""
import math
import sys

PERIOD = 0.0005  # T, s
SAMPLES = 12000


def command(t):
    """The command at time t, rad."""
    if t < 0.3:
        return 0.0
    if t < 1.2:  # steps
        return 0.6 if t < 0.6 else (-0.4 if t < 0.9 else 0.2)
    if t < 2.0:  # hold at -1, ramp at 25 rad/s to 1, hold
        return min(1.0, max(-1.0, -1.0 + 25.0 * (t - 1.4)))
    if t < 3.0:  # ramp at 5 rad/s from 1 to 2.5 (limit 1.92), hold, then below -1.92
        return min(2.5, 1.0 + 5.0 * (t - 2.0)) if t < 2.6 else -2.3
    if t < 4.2:  # square wave, 5 Hz
        return 0.8 if math.fmod(t - 3.0, 0.2) < 0.1 else -0.8
    return 0.6 * math.sin(2.0 * math.pi * (t - 4.2))


def main():
    out = sys.stdout
    out.write("t,cmd\n")
    for k in range(SAMPLES):
        t = k * PERIOD
        # 6 significant digits keep the file small; the sine stays well inside the limits.
        out.write("%.6g,%.6g\n" % (round(t, 4), command(t)))


if __name__ == "__main__":
    main()

#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Speed of the Python module against the C++ loop it wraps.

Usage: PYTHONPATH=build/python /usr/bin/python3 bindings/python/benchmarks/bench_run.py BUILD_DIR [ROUNDS]

The input: examples/data/nonsmooth.csv's commands tiled to 10^6 samples (theta32, T = 0.5 ms).
Measured, in alternating rounds so that machine noise hits both sides alike:
  * JointTrajectoryModifier.run() over the 10^6 samples (a fresh modifier each time);
  * the same loop in C++ (BUILD_DIR/bindings/python/arms_python_replay_loop: arms_replay's loop
    without its CSV parsing and printing, writing the same eight arrays);
  * arms_replay itself on the same 10^6 rows as CSV (parsing + stepping + printing);
  * step() called from a Python loop (per call), and the bare Python loop around a no-op
    C function (per call) for the interpreter's own share.
Prints medians over the rounds and the ratio run() / C++ loop.
"""
import os
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np

import arms_control as ac

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.join(HERE, "..", "..", "..")
N = 1_000_000


def main():
    build = sys.argv[1]
    rounds = int(sys.argv[2]) if len(sys.argv) > 2 else 7
    loop_exe = os.path.join(build, "bindings", "python", "arms_python_replay_loop")
    replay_exe = os.path.join(build, "examples", "replay", "arms_replay")
    base = np.genfromtxt(os.path.join(ROOT, "examples", "data", "nonsmooth.csv"), delimiter=",", names=True)["cmd"]
    cmd = np.resize(base, N)
    limits = ac.joint("theta32").limits
    start = float(np.clip(cmd[0], limits.angle_min, limits.angle_max))
    with tempfile.TemporaryDirectory() as tmp:
        raw = os.path.join(tmp, "cmd.f64")
        cmd.astype("<f8").tofile(raw)
        csv_in, csv_out = os.path.join(tmp, "in.csv"), os.path.join(tmp, "out.csv")
        with open(csv_in, "w") as f:
            f.write("cmd\n" + "".join(repr(float(c)) + "\n" for c in cmd))
        py, cpp, replay = [], [], []
        for _ in range(rounds):
            m = ac.JointTrajectoryModifier(limits, ac.TrajectorySettings(), start)
            t0 = time.perf_counter()
            out = m.run(cmd)
            py.append(time.perf_counter() - t0)
            cpp.append(float(subprocess.run([loop_exe, raw, "1"], check=True, capture_output=True, text=True).stdout))
            t0 = time.perf_counter()
            subprocess.run([replay_exe, "--joint", "theta32", "--input", csv_in, "--output", csv_out], check=True)
            replay.append(time.perf_counter() - t0)
        modified = float(np.mean(out["modified"]))
    # Per-call overhead of step() from Python.
    values = [float(c) for c in cmd[:100_000]]
    m = ac.JointTrajectoryModifier(limits, ac.TrajectorySettings(), start)
    step, noop = [], []
    for _ in range(rounds):
        t0 = time.perf_counter()
        for c in values:
            m.step(c)
        step.append((time.perf_counter() - t0) / len(values))
        t0 = time.perf_counter()
        for c in values:
            abs(c)
        noop.append((time.perf_counter() - t0) / len(values))
    med = statistics.median
    print("input: %d samples (examples/data/nonsmooth.csv tiled), QP/lookahead modified %.0f %%" % (N, 100 * modified))
    print("rounds: %d; load average %.2f %.2f %.2f" % ((rounds,) + os.getloadavg()))
    print("run() over 10^6 samples:          %7.1f ms (min %.1f)" % (1e3 * med(py), 1e3 * min(py)))
    print("C++ loop (same arrays):           %7.1f ms (min %.1f)" % (1e3 * med(cpp), 1e3 * min(cpp)))
    print("ratio run() / C++ loop:           %7.2f (median of the rounds' ratios %.2f)"
          % (med(py) / med(cpp), med([p / c for p, c in zip(py, cpp)])))
    print("arms_replay on the CSV (all I/O): %7.1f ms" % (1e3 * med(replay)))
    print("step() from a Python loop:        %7.0f ns per call" % (1e9 * med(step)))
    print("  of which the loop + a no-op C call: %5.0f ns; run() per sample: %.0f ns"
          % (1e9 * med(noop), 1e9 * med(py) / N))


if __name__ == "__main__":
    main()

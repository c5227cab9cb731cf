# SPDX-License-Identifier: MIT
"""run() releases the GIL: another Python thread keeps running during a long run().
With the GIL held for the whole call the main thread would stall for all of it; the test
asserts its longest stall is well under the call's duration."""
import threading
import time

import numpy as np

import arms_control as ac


def test_run_releases_the_gil():
    m = ac.JointTrajectoryModifier(ac.joint("theta32").limits)
    cmd = np.resize(np.array([0.0, 1.0, -1.0, 3.0]), 1_000_000)
    span = {}

    def work():
        t0 = time.perf_counter()
        m.run(cmd)
        span["run"] = (t0, time.perf_counter())

    thread = threading.Thread(target=work)
    stamps = []
    thread.start()
    while thread.is_alive():
        stamps.append(time.perf_counter())
    thread.join()
    start, end = span["run"]
    inside = np.array([s for s in stamps if start <= s <= end])
    edges = np.concatenate([[start], inside, [end]])
    longest_stall = np.diff(edges).max()
    assert longest_stall < 0.5 * (end - start), (longest_stall, end - start)

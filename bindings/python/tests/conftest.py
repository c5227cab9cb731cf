# SPDX-License-Identifier: MIT
"""Shared helpers of the arms_control pytest suite.

Every test compares the module with an independent computation in numpy (an
oracle written from the paper's equations or the library's documented
contract), never with the module's own output, except where the claim *is*
an identity (run() equals the step() loop bit for bit).
Random instances are seeded; ARMS_TEST_SCALE=N multiplies their counts.
"""
import os

import numpy as np
import pytest

import arms_control as ac

SCALE = max(1, int(os.environ.get("ARMS_TEST_SCALE", "1")))


@pytest.fixture
def rng(request):
    """A generator seeded from the test's name: reproducible, different per test."""
    seed = sum(ord(c) * (i + 1) for i, c in enumerate(request.node.name)) % (2**32)
    return np.random.default_rng(seed)


def arms_replay_path():
    """The arms_replay executable CTest passes in ARMS_REPLAY, or None."""
    path = os.environ.get("ARMS_REPLAY")
    return path if path and os.path.exists(path) else None


def adversarial_streams(rng, limits, period, n=2000):
    """Command streams an adversary would send (rad): steps far beyond the limits, ramps beyond
    vmax, noise, sines beyond every limit, NaN/inf bursts, huge values, a random walk, chirps."""
    lo = limits.angle_min if np.isfinite(limits.angle_min) else -3.0
    hi = limits.angle_max if np.isfinite(limits.angle_max) else 3.0
    t = np.arange(n) * period
    span = hi - lo
    streams = []
    steps = np.repeat(rng.uniform(lo - span, hi + span, n // 50 + 1), 50)[:n]
    streams.append(steps)
    streams.append(rng.uniform(lo - span, hi + span, n))  # white noise beyond the range
    streams.append(np.cumsum(rng.normal(0.0, 0.05, n)))  # random walk
    streams.append(2.0 * span * np.sin(2 * np.pi * 7.0 * t))  # sine beyond v, a and the angle limits
    streams.append(span * np.sin(2 * np.pi * (1.0 + 200.0 * t) * t))  # chirp
    bursts = rng.uniform(lo, hi, n)
    for _ in range(20):
        k = int(rng.integers(0, n))
        bursts[k : k + int(rng.integers(1, 6))] = rng.choice([np.nan, np.inf, -np.inf, 1e308, -1e308, 1e200])
    streams.append(bursts)
    alternating = np.where(np.arange(n) % 2 == 0, 1e300, -1e300)
    streams.append(alternating)
    ramp = lo + (hi - lo) * np.clip(t / (t[-1] / 3.0), 0.0, 3.0)  # a ramp beyond vmax, then held beyond hi
    streams.append(ramp)
    streams.append(np.full(n, hi + 5.0))  # held beyond a limit
    return streams


def check_invariants(cmd_start, theta_ref, limits, period, dtype=np.float64):
    """(I1)-(I3) in numpy, to 16 ulps of the per-sample scale
    S_k = max(1, |finite limits|, |theta_ref[k..k-2]|, T max|v|, T^2 max|a|).
    The state before the first sample is at rest at `cmd_start`."""
    ref = np.concatenate([[cmd_start, cmd_start], theta_ref]).astype(np.float64)
    eps = np.finfo(dtype).eps
    finite_limits = [abs(x) for x in (limits.angle_min, limits.angle_max) if np.isfinite(x)]
    rate = max(period * max(-limits.velocity_min, limits.velocity_max),
               period**2 * max(-limits.acceleration_min, limits.acceleration_max))
    window = np.maximum.reduce([np.abs(ref[2:]), np.abs(ref[1:-1]), np.abs(ref[:-2])])
    scale = np.maximum(max([1.0, rate] + finite_limits), window)
    tol = 16.0 * eps * scale
    assert np.all(np.isfinite(theta_ref)), "a reference is not finite"
    r0, r1, r2 = ref[2:], ref[1:-1], ref[:-2]
    # (I1)
    assert np.all(r0 >= limits.angle_min - tol), "(I1) angle_min violated"
    assert np.all(r0 <= limits.angle_max + tol), "(I1) angle_max violated"
    # (I2)
    d1 = r0 - r1
    assert np.all(d1 >= period * limits.velocity_min - tol), "(I2) velocity_min violated"
    assert np.all(d1 <= period * limits.velocity_max + tol), "(I2) velocity_max violated"
    # (I3)
    d2 = (r0 - r1) - (r1 - r2)
    assert np.all(d2 >= period**2 * limits.acceleration_min - tol), "(I3) acceleration_min violated"
    assert np.all(d2 <= period**2 * limits.acceleration_max + tol), "(I3) acceleration_max violated"


def start_angle(cmd0, limits):
    """Where arms_replay starts the joint: at rest at cmd[0] clamped into the angle limits (0 if not finite)."""
    x = cmd0 if np.isfinite(cmd0) else 0.0
    return float(min(max(x, limits.angle_min), limits.angle_max))


def theta32():
    return ac.joint("theta32")

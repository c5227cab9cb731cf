# SPDX-License-Identifier: MIT
"""JointTrajectoryModifier: (I1)-(I3) on random and adversarial arrays (numpy oracle),
run() == the step() loop bit for bit, pass-through of feasible commands, and run() ==
arms_replay's output on the same input."""
import csv
import os
import subprocess

import numpy as np
import pytest

import arms_control as ac
from conftest import SCALE, adversarial_streams, arms_replay_path, check_invariants, start_angle

MODES = [ac.TrajectoryMode.Paper, ac.TrajectoryMode.NoOvershoot]


def one_sided():
    return ac.JointLimits(angle_min=-0.5, velocity_min=-3.0, velocity_max=2.0, acceleration_min=-50.0,
                          acceleration_max=80.0)


JOINTS = {
    "theta32": lambda: ac.joint("theta32").limits,
    "wheel": lambda: ac.joint("theta_w").limits,
    "one_sided": one_sided,
}


@pytest.mark.parametrize("mode", MODES, ids=str)
@pytest.mark.parametrize("joint", sorted(JOINTS))
@pytest.mark.parametrize("cls,dtype", [(ac.JointTrajectoryModifier, np.float64),
                                       (ac.JointTrajectoryModifierFloat, np.float32)], ids=["double", "float"])
def test_invariants_on_adversarial_and_random_streams(rng, mode, joint, cls, dtype):
    limits = JOINTS[joint]()
    settings = ac.TrajectorySettings(period=0.0005, w1=float(rng.uniform(0.1, 10)), w2=float(rng.uniform(0.1, 10)),
                                     mode=mode)
    streams = adversarial_streams(rng, limits, settings.period)
    for _ in range(4 * SCALE):  # random streams: smooth plus steps plus noise at random scales
        n = 2000
        t = np.arange(n) * settings.period
        streams.append(rng.uniform(0.1, 3) * np.sin(2 * np.pi * rng.uniform(0.1, 20) * t)
                       + np.repeat(rng.uniform(-1, 1, n // 100), 100) + rng.normal(0, rng.uniform(0, 0.1), n))
    for cmd in streams:
        with np.errstate(over="ignore"):
            cmd = cmd.astype(dtype)  # 1e300 becomes inf in float
        start = start_angle(float(cmd[0]), limits)
        m = cls(limits, settings, start)
        out = m.run(cmd)
        assert out["theta_ref"].dtype == dtype
        # The modifier starts at rest at the start angle in its scalar type, clamped into its range [-R, R].
        r = m.range
        check_invariants(min(max(float(dtype(start)), -r), r), out["theta_ref"], limits, settings.period, dtype)


@pytest.mark.parametrize("mode", MODES, ids=str)
@pytest.mark.parametrize("cls", [ac.JointTrajectoryModifier, ac.JointTrajectoryModifierFloat],
                         ids=["double", "float"])
def test_run_equals_the_step_loop_bit_for_bit(rng, mode, cls):
    limits = ac.joint("theta32").limits
    settings = ac.TrajectorySettings(mode=mode)
    for cmd in adversarial_streams(rng, limits, settings.period, n=1500):
        a = cls(limits, settings, 0.1)
        b = cls(limits, settings, 0.1)
        with np.errstate(over="ignore"):
            cmd = cmd.astype(np.float32 if cls is ac.JointTrajectoryModifierFloat else np.float64)
        out = a.run(cmd)
        samples = [b.step(float(c)) for c in cmd]
        for key in ("theta_ref", "phi_ref", "velocity", "acceleration"):
            expected = np.array([getattr(s, key) for s in samples], dtype=out[key].dtype)
            # Bitwise (NaN never occurs: the references are always finite).
            assert np.array_equal(out[key].view(np.uint8), expected.view(np.uint8)), key
        assert np.array_equal(out["active_rows"], [s.active_rows for s in samples])
        assert np.array_equal(out["modified"], [s.modified for s in samples])
        assert np.array_equal(out["braking"], [s.braking for s in samples])
        assert np.array_equal(out["status"], [int(s.status) for s in samples])
        # run() continues from the state: the two objects agree afterwards.
        assert a.reference == b.reference and a.velocity == b.velocity


def test_feasible_command_passes_bit_identical_two_samples_late(rng):
    spec = ac.joint("theta32")
    limits = spec.limits
    period = 0.0005
    n = 4000
    t = np.arange(n) * period
    for _ in range(5 * SCALE):
        # A sine well inside the limits: |v| <= 0.5 vmax, |a| <= 0.5 amax, |angle| < limit.
        amp = rng.uniform(0.05, 0.5)
        w = min(0.5 * limits.velocity_max / amp, np.sqrt(0.5 * limits.acceleration_max / amp)) * rng.uniform(0.2, 1)
        cmd = amp * (np.cos(w * t) - 1.0)  # starts at rest at 0
        out = ac.JointTrajectoryModifier(limits, ac.TrajectorySettings(), 0.0).run(cmd)
        assert np.array_equal(out["theta_ref"][2:], cmd[:-2])
        assert not out["modified"][2:].any() and not out["braking"].any()


def test_status_flags_on_bad_input():
    limits = ac.joint("theta32").limits
    m = ac.JointTrajectoryModifier(limits, ac.TrajectorySettings(), 0.0)
    out = m.run(np.array([0.0, np.nan, 0.0, 0.0, 0.0, 1e308, 0.0]))
    assert ac.TrajectoryStatus(out["status"][1]) == ac.TrajectoryStatus.NonFiniteCommand
    assert out["braking"][1]
    assert ac.TrajectoryStatus(out["status"][5]) == ac.TrajectoryStatus.CommandOutOfRange
    assert ac.TrajectoryStatus.NonFiniteCommand.text == "non-finite command, braking"


def test_run_accepts_any_array_like_and_rejects_2d():
    m = ac.JointTrajectoryModifier(ac.joint("theta32").limits)
    assert m.run([0.0, 0.0])["theta_ref"].shape == (2,)
    assert m.run(np.zeros(3, dtype=np.int64))["theta_ref"].dtype == np.float64
    assert m.run(np.zeros(0))["theta_ref"].shape == (0,)
    with pytest.raises(ValueError):
        m.run(np.zeros((2, 2)))


def write_csv(path, cmd):
    with open(path, "w", newline="") as f:
        f.write("cmd\n")
        for c in cmd:
            f.write(repr(float(c)) + "\n")  # repr: the shortest text that reads back as the same double


@pytest.mark.skipif(arms_replay_path() is None, reason="arms_replay not built (ARMS_REPLAY unset)")
@pytest.mark.parametrize("mode", MODES, ids=str)
def test_run_equals_arms_replay(tmp_path, rng, mode):
    limits = ac.joint("theta32").limits
    streams = adversarial_streams(rng, limits, 0.0005, n=3000)
    cmd = np.concatenate(streams[:6])
    src, dst = tmp_path / "in.csv", tmp_path / "out.csv"
    write_csv(src, cmd)
    subprocess.run([arms_replay_path(), "--joint", "theta32", "--mode", str(ac.to_string(mode)), "--input", str(src),
                    "--output", str(dst)], check=True)
    ref = np.genfromtxt(dst, delimiter=",", names=True)
    out = ac.JointTrajectoryModifier(limits, ac.TrajectorySettings(mode=mode), start_angle(cmd[0], limits)).run(cmd)
    for key in ("phi_ref", "theta_ref", "velocity", "acceleration"):
        assert np.array_equal(out[key], ref[key]), key
    for key in ("active_rows", "modified", "braking", "status"):
        assert np.array_equal(out[key].astype(np.int64), ref[key].astype(np.int64)), key

# SPDX-License-Identifier: MIT
"""The scenario reader and sampler, and the 12-motor RobotController on numpy arrays:
keyframes read back as written, bad input named by line and field, the sampler passes
through its keyframes, and the robot's references keep (I1)-(I3) of each motor (Table I) and
its torques |tau_j| <= F_j (numpy checks)."""
import os

import numpy as np
import pytest

import arms_control as ac
from conftest import check_invariants

ROOT = os.path.join(os.path.dirname(__file__), "..", "..", "..")
DEMO = os.path.join(ROOT, "examples", "scenarios", "demo.csv")


def test_scenario_reads_back_and_names_bad_input():
    s = ac.read_scenario_file(DEMO)
    k = s.keyframes()
    assert k.shape == (len(s), 15) and ac.SCENARIO_COLUMNS[0] == "t"
    assert np.array_equal(ac.read_scenario(s.to_csv()).keyframes(), k)
    assert np.array_equal(ac.Scenario.from_array(k).keyframes(), k)
    text = ",".join(ac.SCENARIO_COLUMNS) + "\n0" + ",0" * 14 + "\n1,0,0,abc" + ",0" * 11 + "\n"
    with pytest.raises(ValueError, match="line 3, field a1z: not a number"):
        ac.read_scenario(text)
    bad = k.copy()
    bad[2, 0] = bad[1, 0]
    with pytest.raises(ValueError, match="keyframe 2, field t"):
        ac.Scenario.from_array(bad)


def test_sampler_passes_through_the_keyframes():
    s = ac.read_scenario_file(DEMO)
    k = s.keyframes()
    out = ac.ScenarioSampler(s).sample(k[:, 0])
    # Arms 1-3 and the heading are interpolated through the keyframes (Arm 4 is projected onto
    # its sphere; the wheel angle integrates the rate): equal at the keyframe times.
    assert np.allclose(out["command"][:, :10], k[:, 1:11], rtol=0, atol=1e-12)
    assert np.allclose(out["wheel_rate"], k[:, 14], rtol=0, atol=1e-12)


def test_robot_controller_keeps_every_motors_limits():
    s = ac.read_scenario_file(DEMO)
    sampler = ac.ScenarioSampler(s)
    T = 0.0005
    t = np.arange(0.0, 4.0, T)
    cmd = sampler.sample(t)["command"]
    robot = ac.RobotController(np.zeros(12))
    refs = np.empty((len(t), 12))
    measured = np.zeros(12)
    specs = ac.joints()
    tau_max = np.array([j.limits.torque_max for j in specs])
    for k in range(len(t)):
        refs[k] = robot.update(cmd[k])["current"]
        for _ in range(2):
            out = robot.control(measured)
            assert np.all(np.abs(out["tau"]) <= tau_max)
            measured = out["reference"]  # a joint that follows its reference exactly
    for j, spec in enumerate(specs):
        check_invariants(0.0, refs[:, j], spec.limits, T)


def test_robot_controller_rejects_bad_input():
    with pytest.raises(ValueError, match="not finite"):
        ac.RobotController(np.full(12, np.nan))
    robot = ac.RobotController(np.zeros(12))
    with pytest.raises(ValueError):
        robot.update(np.zeros(13))
    with pytest.raises(ValueError):
        robot.control(np.zeros(11))

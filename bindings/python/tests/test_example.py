# SPDX-License-Identifier: MIT
"""The Python Exp. 1 example (examples/python/exp1_joint_control.py): the reference keeps
(I1)-(I3) and the torque |tau| <= F on every controller sample, checked in numpy."""
import os
import sys

import numpy as np

from conftest import check_invariants

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "..", "examples", "python"))
import exp1_joint_control as exp1  # noqa: E402


def test_exp1_example_keeps_the_limits():
    config, d, out = exp1.run()
    check_invariants(0.0, d["theta_ref"], config.limits, exp1.T)
    assert np.all(np.abs(out["tau_c"]) <= config.limits.torque_max)
    assert np.abs(out["tau_c"]).max() == config.limits.torque_max  # it does saturate (contact, steps)
    sine = d["t"] >= 16.0
    assert np.sqrt(np.mean((d["theta"] - d["theta_ref"])[sine] ** 2)) < 5e-3  # tracked to a few mrad


def test_exp1_example_equals_the_cpp_example_bit_for_bit(tmp_path):
    import subprocess

    import pytest

    exe = os.environ.get("ARMS_EXP1")
    if not exe or not os.path.exists(exe):
        pytest.skip("exp1_joint_control not built (ARMS_EXP1 unset)")
    subprocess.run([exe, "--no-plot", "--output-dir", str(tmp_path)], check=True, stdout=subprocess.DEVNULL)
    cpp = np.genfromtxt(tmp_path / "exp1_joint_control.csv", delimiter=",", names=True)
    _, d, out = exp1.run()
    for key in ("cmd", "theta_ref", "theta", "tau"):
        assert np.array_equal(d[key], cpp[key]), key
    assert np.array_equal(out["proxy"], cpp["proxy"])

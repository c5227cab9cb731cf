# SPDX-License-Identifier: MIT
"""Per-arm kinematics: fk/ik round trips over arrays of rows, the Jacobians against central
differences of fk (numpy), and the per-row status on unreachable and invalid targets."""
import numpy as np
import pytest

import arms_control as ac
from conftest import SCALE

ARM_JOINTS = {1: ["theta11", "theta12", "theta13"], 2: ["theta21", "theta22", "theta23"],
              3: ["theta31", "theta32", "theta33"], 4: ["theta41", "theta42"]}


def random_q(rng, arm, n, margin=0.05):
    lims = [ac.joint(name).limits for name in ARM_JOINTS[arm]]
    lo = np.array([l.angle_min for l in lims]) + margin
    hi = np.array([l.angle_max for l in lims]) - margin
    return rng.uniform(lo, hi, (n, len(lims)))


@pytest.mark.parametrize("arm", [1, 2, 3, 4])
def test_fk_ik_round_trip(rng, arm):
    q = random_q(rng, arm, 300 * SCALE)
    target = ac.fk(arm, q)
    assert target.shape == (len(q), 4 if arm == 1 else 3)
    ok = 0
    for k in range(len(q)):  # current = the true angles: the closest branch is the one that made the target
        sol = ac.ik(arm, target[k], current=q[k])
        assert sol["status"][0] in (int(ac.IkStatus.Ok), int(ac.IkStatus.JointLimit))
        if sol["status"][0] == int(ac.IkStatus.Ok):
            ok += 1
            reached = ac.fk(arm, sol["q"])
            assert np.allclose(reached[:3], target[k][:3], rtol=0, atol=1e-9)
            assert sol["error"][0] <= 1e-9
    assert ok >= 0.95 * len(q)
    # The array form chains the rows: each answer is the next row's tie-breaker.
    chained = ac.ik(arm, target, current=q[0])
    assert chained["q"].shape == q.shape
    good = chained["status"] == int(ac.IkStatus.Ok)
    assert np.allclose(ac.fk(arm, chained["q"][good])[:, :3], target[good][:, :3], rtol=0, atol=1e-9)


@pytest.mark.parametrize("arm", [1, 2, 3, 4])
def test_jacobian_equals_central_differences(rng, arm):
    for q in random_q(rng, arm, 30 * SCALE):
        jac = ac.jacobian(arm, q)
        h = 1e-6
        numeric = np.column_stack([(ac.fk(arm, q + h * e) - ac.fk(arm, q - h * e)) / (2 * h)
                                   for e in np.eye(len(q))])
        rows = numeric.shape[0]  # arm 4: the tip rows (the angular rows are not fk outputs)
        assert np.allclose(jac[:rows], numeric, rtol=0, atol=1e-6)


@pytest.mark.parametrize("arm", [1, 2, 3, 4])
def test_bad_targets_give_a_status_per_row_never_nan(arm):
    width = 4 if arm == 1 else 3
    target = np.array([[1e200] * width, [np.nan] * width, [5.0] * width])
    sol = ac.ik(arm, target)
    assert np.all(np.isfinite(sol["q"]))
    far = (int(ac.IkStatus.Unreachable), int(ac.IkStatus.JointLimit))  # never Ok out of reach
    assert sol["status"][0] in far and sol["status"][2] in far
    assert sol["status"][1] == int(ac.IkStatus.InvalidTarget)
    assert np.isfinite(sol["error"][0]) and sol["error"][0] > 1e199


def test_shapes_are_checked():
    with pytest.raises(ValueError):
        ac.fk(2, np.zeros(2))
    with pytest.raises(ValueError):
        ac.fk(5, np.zeros(3))
    with pytest.raises(ValueError):
        ac.ik(4, np.zeros(3), branch=7)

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


def rotation(yaw, pitch, roll):
    """R_z(yaw) R_y(pitch) R_x(roll), written out in numpy."""
    cy, sy, cp, sp, cr, sr = np.cos(yaw), np.sin(yaw), np.cos(pitch), np.sin(pitch), np.cos(roll), np.sin(roll)
    rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    return rz @ ry @ rx


def random_pose(rng):
    return np.array([rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(0.2, 0.4), rng.uniform(-3, 3),
                     rng.uniform(-0.2, 0.2), rng.uniform(-0.2, 0.2)])


def test_end_effector_is_arm4_fk_moved_by_the_torso_pose(rng):
    for _ in range(50 * SCALE):
        pose, q4 = random_pose(rng), random_q(rng, 4, 1)[0]
        position, pointing = ac.end_effector(pose, q4)
        expected = pose[:3] + rotation(*pose[3:]) @ ac.fk(4, q4)
        assert np.allclose(position, expected, rtol=0, atol=1e-12)
        assert abs(np.linalg.norm(pointing) - 1.0) < 1e-12


def test_torso_ik_puts_the_feet_on_their_contacts(rng):
    done = 0
    for _ in range(50 * SCALE):
        pose = random_pose(rng)
        q = np.concatenate([random_q(rng, arm, 1)[0] for arm in (1, 2, 3, 4)])
        r, t = rotation(*pose[3:]), pose[:3]
        foot2 = t + r @ ac.fk(2, q[3:6])
        foot3 = t + r @ ac.fk(3, q[6:9])
        contacts = np.concatenate([[0.0, 0.0, 0.0, 0.0], foot2, foot3])  # the wheel's contact: whatever
        sol = ac.torso_ik(pose, contacts, q)
        assert np.all(np.isfinite(sol["q"]))
        assert np.array_equal(sol["q"][9:], q[9:])  # Arm 4 passed through
        for arm, foot, cols in ((2, foot2, slice(3, 6)), (3, foot3, slice(6, 9))):
            if sol["arm_status"][arm - 1] == int(ac.IkStatus.Ok):
                done += 1
                assert np.allclose(t + r @ ac.fk(arm, sol["q"][cols]), foot, rtol=0, atol=1e-9)
    assert done >= 80


def test_whole_body_solve_reaches_a_reachable_pose(rng):
    for _ in range(10 * SCALE):
        pose = random_pose(rng)
        q = np.concatenate([random_q(rng, arm, 1, margin=0.3)[0] for arm in (1, 2, 3, 4)])
        r, t = rotation(*pose[3:]), pose[:3]
        contacts = np.concatenate([[0.0, 0.0, 0.0, 0.0], t + r @ ac.fk(2, q[3:6]), t + r @ ac.fk(3, q[6:9])])
        start = ac.torso_ik(pose, contacts, q)
        # The wheel's contact here is not one the wheel reaches (that needs its rolling direction,
        # which the module does not expose), so most solves end "closest" or
        # "contacts_unreachable"; the check: finite answers always, the end-effector (numpy, from
        # fk) wherever "ok" is claimed.
        q4 = q[9:] + rng.uniform(-0.05, 0.05, 2)
        position = t + r @ ac.fk(4, q4)
        _, pointing = ac.end_effector(pose, q4)
        sol = ac.whole_body_solve(contacts, position, pointing, pose, start["q"])
        assert np.all(np.isfinite(sol["q"])) and np.all(np.isfinite(sol["pose"]))
        assert sol["status_text"] != "invalid_input"
        if sol["status_text"] == "ok":
            rs, ts = rotation(*sol["pose"][3:]), sol["pose"][:3]
            assert np.allclose(ts + rs @ ac.fk(4, sol["q"][9:]), position, rtol=0, atol=1e-8)

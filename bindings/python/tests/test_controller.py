# SPDX-License-Identifier: MIT
"""JointController: run() == the update_reference()/control() loop bit for bit, open and
closed loop; |tau| <= F; the closed loop equals `arms_replay --controller psmc --plant mock`."""
import subprocess

import numpy as np
import pytest

import arms_control as ac
from conftest import adversarial_streams, arms_replay_path, check_invariants

SUBSTEPS = 10  # arms_replay's mock plant (no gravity, no wall)


def config(spec, decimation=2):
    return ac.JointControllerConfig(spec.limits, ac.TrajectorySettings(), spec.default_gains(), decimation)


def plant_params(spec, tc):
    p = ac.JointPlantParams()
    p.inertia = spec.inertia
    p.wall_stiffness = 0.0
    p.wall_damping = 0.0
    p.dt = tc
    p.substeps = SUBSTEPS
    return p


@pytest.mark.parametrize("decimation", [1, 2, 3])
def test_open_loop_run_equals_the_loop(rng, decimation):
    spec = ac.joint("theta32")
    n = 2000
    cmd = adversarial_streams(rng, spec.limits, 0.0005, n)[0]
    theta = np.cumsum(rng.normal(0, 0.003, (n, decimation))).reshape(n, decimation)
    theta[rng.integers(0, n, 10), 0] = np.nan
    a, b = ac.JointController(config(spec, decimation), 0.0), ac.JointController(config(spec, decimation), 0.0)
    out = a.run(cmd, theta=theta)
    tau = np.empty((n, decimation))
    ref = np.empty(n)
    for k in range(n):
        ref[k] = b.update_reference(float(cmd[k])).theta_ref
        for i in range(decimation):
            tau[k, i] = b.control(float(theta[k, i])).tau
    assert np.array_equal(out["theta_ref"], ref)
    assert np.array_equal(out["tau_c"], tau)
    assert np.array_equal(out["tau"], tau[:, -1])
    assert np.all(np.abs(out["tau_c"]) <= spec.limits.torque_max)
    check_invariants(0.0, out["theta_ref"], spec.limits, 0.0005)


def test_closed_loop_run_equals_the_loop(rng):
    spec = ac.joint("theta22")
    cfg = config(spec)
    n = 3000
    cmd = np.repeat(rng.uniform(-1.5, 1.5, n // 500), 500)
    wall = (np.arange(n) > 1000) & (np.arange(n) < 2000)
    pp = plant_params(spec, cfg.controller_period())
    pp.wall_stiffness, pp.wall_damping, pp.wall_angle = 2e4, 20.0, -0.3
    a, pa = ac.JointController(cfg, 0.0), ac.JointPlant(pp, 0.0)
    b, pb = ac.JointController(cfg, 0.0), ac.JointPlant(pp, 0.0)
    out = a.run(cmd, plant=pa, wall=wall)
    theta = np.empty(n)
    for k in range(n):
        pb.set_wall(bool(wall[k]))
        b.update_reference(float(cmd[k]))
        for _ in range(2):
            theta[k] = pb.angle
            pb.step(b.control(pb.angle).tau)
    assert np.array_equal(out["theta"], theta)
    assert pa.angle == pb.angle and pa.velocity == pb.velocity


def test_run_needs_exactly_one_measurement_source():
    spec = ac.joint("theta32")
    c = ac.JointController(config(spec), 0.0)
    with pytest.raises(ValueError):
        c.run(np.zeros(3))
    with pytest.raises(ValueError):
        c.run(np.zeros(3), theta=np.zeros(3), plant=ac.JointPlant())
    with pytest.raises(ValueError):
        c.run(np.zeros(3), theta=np.zeros((3, 5)))


@pytest.mark.skipif(arms_replay_path() is None, reason="arms_replay not built (ARMS_REPLAY unset)")
def test_closed_loop_equals_arms_replay(tmp_path, rng):
    spec = ac.joint("theta32")
    cmd = np.concatenate(adversarial_streams(rng, spec.limits, 0.0005, 1500)[:4])
    src, dst = tmp_path / "in.csv", tmp_path / "out.csv"
    with open(src, "w") as f:
        f.write("cmd\n" + "".join(repr(float(c)) + "\n" for c in cmd))
    subprocess.run([arms_replay_path(), "--joint", "theta32", "--controller", "psmc", "--plant", "mock",
                    "--input", str(src), "--output", str(dst)], check=True)
    ref = np.genfromtxt(dst, delimiter=",", names=True)
    cfg = config(spec)
    start = float(np.clip(cmd[0], spec.limits.angle_min, spec.limits.angle_max))
    out = ac.JointController(cfg, start).run(cmd, plant=ac.JointPlant(plant_params(spec, cfg.controller_period()),
                                                                      start))
    for key in ("theta_ref", "tau", "proxy", "theta"):
        assert np.array_equal(out[key], ref[key]), key

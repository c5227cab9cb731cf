#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""The paper's Exp. 1 (joint theta32: trajectory modification + PSMC on a mock joint) from the
Python module arms_control alone: the scenario of examples/exp1_joint_control, run in one C++
call (JointController.run with the mock plant), its numbers printed and its figure drawn.

Usage: PYTHONPATH=build/python /usr/bin/python3 examples/python/exp1_joint_control.py [FIGURE.png] [--no-plot]

0-1 s rest; 1-5.2 s a non-smooth command beyond the angle, velocity and acceleration limits;
6-10 s the command steps below the ground at -0.6 rad (the plant's wall is on); 10 s the ground
is removed; 15-25 s a sine 0.6 cos(2 pi t) inside all limits. The plant is not the controller's
model (inertia 0.03 instead of 0.025 kg m^2, friction, a leg weight). The figure needs Debian's
matplotlib (python3-matplotlib); the numbers need only numpy.
"""
import math
import os
import sys

import numpy as np

import arms_control as ac

T = 0.0005  # s, the trajectory period
N = 2  # PSMC samples per trajectory sample: Tc = 0.25 ms
SAMPLES = 50000  # 25 s
ANGLE_MIN = -1.75  # rad, the paper's changed minimum angle
TORQUE_FRACTION = 0.6  # the paper's torque saturation: 60 % of Table I
GROUND = -0.6  # rad
CONTACT = -1.2  # rad, the command while pressing on the ground
WALL = (12000, 20000)  # samples: the ground is there from 6 s to 10 s


def smoothstep(x):
    s = np.clip(x, 0.0, 1.0)
    return s * s * (3.0 - 2.0 * s)


def command(t):
    """theta_cmd(t), rad (the C++ example's command, vectorised)."""
    conditions = [t < 1.0, t < 1.5, t < 2.0, t < 2.6, t < 3.6, t < 4.2, t < 5.2, t < 5.8, t < 6.0, t < 13.0, t < 14.0,
                  t < 15.0]
    choices = [np.zeros_like(t), np.full_like(t, 0.8), np.full_like(t, -0.6), np.minimum(1.2, -0.6 + 30.0 * (t - 2.0)),
               np.full_like(t, -2.2), np.full_like(t, 0.4), np.maximum(-2.0, 0.4 - 20.0 * (t - 4.2)),
               -2.0 + 2.0 * smoothstep((t - 5.2) / 0.6), np.zeros_like(t), np.full_like(t, CONTACT),
               CONTACT + (0.6 - CONTACT) * smoothstep(t - 13.0), np.full_like(t, 0.6)]
    # math.cos (the C library's, as the C++ example) rather than numpy's vectorised cos, which may
    # differ by an ulp: the two examples then agree bit for bit.
    sine = 0.6 * np.array([math.cos(x) for x in 2.0 * np.pi * (t - 15.0)])
    return np.select(conditions, choices, default=sine)


def setup():
    spec = ac.joint("theta32")
    limits = spec.limits
    limits.angle_min = ANGLE_MIN
    limits.torque_max = TORQUE_FRACTION * spec.limits.torque_max  # 6.36 Nm
    gains = spec.default_gains()  # M = 0.025, w = 50 rad/s, H = 3/w
    gains.F = limits.torque_max
    config = ac.JointControllerConfig(limits, ac.TrajectorySettings(period=T), gains, N)
    plant = ac.JointPlantParams()
    plant.inertia = 0.03  # the controller assumes 0.025: a deliberate mismatch
    plant.viscous = 0.05
    plant.coulomb = 0.3
    plant.gravity = 1.0  # m g l of the leg, Nm
    plant.gravity_offset = np.pi / 2.0  # horizontal at 0, pulled towards negative angles
    plant.wall_angle = GROUND
    plant.wall_side = ac.WallSide.Below
    plant.dt = T / N
    plant.substeps = 10
    return config, plant


def rates(x):
    """Backward differences over T (0 for the first samples), as the C++ example's CSV."""
    v = np.zeros_like(x)
    a = np.zeros_like(x)
    v[1:] = (x[1:] - x[:-1]) / T
    a[2:] = (v[2:] - v[1:-1]) / T
    return v, a


def run():
    config, plant_params = setup()
    t = np.arange(SAMPLES) * T
    cmd = command(t)
    wall = (np.arange(SAMPLES) >= WALL[0]) & (np.arange(SAMPLES) < WALL[1])
    joint = ac.JointController(config, 0.0)
    out = joint.run(cmd, plant=ac.JointPlant(plant_params, 0.0), wall=wall)
    d = {"t": t, "cmd": cmd, "theta_ref": out["theta_ref"], "theta": out["theta"], "tau": out["tau"]}
    d["cmd_vel"], d["cmd_acc"] = rates(cmd)
    d["ref_vel"], d["ref_acc"] = rates(out["theta_ref"])
    d["theta_vel"], d["theta_acc"] = rates(out["theta"])
    return config, d, out


def main():
    args = [a for a in sys.argv[1:] if a != "--no-plot"]
    plot = "--no-plot" not in sys.argv[1:]
    config, d, out = run()
    lim = config.limits
    ref = d["theta_ref"]
    sine = d["t"] >= 16.0
    print("Exp. 1 from the Python bindings (theta32, T = 0.5 ms, Tc = 0.25 ms, F = %g Nm)" % lim.torque_max)
    print("  theta_ref in [%.6f, %.6f] rad, limits [%g, %.6f]" % (ref.min(), ref.max(), lim.angle_min, lim.angle_max))
    print("  max |theta_ref'|  = %.6f rad/s, limit %g" % (np.abs(d["ref_vel"]).max(), lim.velocity_max))
    print("  max |theta_ref''| = %.6f rad/s^2, limit %g" % (np.abs(d["ref_acc"]).max(), lim.acceleration_max))
    print("  max |tau| = %.6f Nm (every controller sample), F = %g Nm" % (np.abs(out["tau_c"]).max(), lim.torque_max))
    print("  sine 16-25 s: RMS theta - theta_ref = %.3f mrad" % (1e3 * np.sqrt(np.mean((d["theta"] - ref)[sine] ** 2))))
    if not plot:
        return 0
    here = os.path.dirname(os.path.abspath(__file__))
    sys.path.insert(0, os.path.join(here, "..", "exp1_joint_control"))
    import argparse

    import plot_exp1  # the C++ example's plotting code: the same figure, here from arrays

    path = args[0] if args else "exp1_joint_control_python.png"
    limits = argparse.Namespace(angle_min=lim.angle_min, angle_max=lim.angle_max, velocity_max=lim.velocity_max,
                                acceleration_max=lim.acceleration_max, torque_limit=lim.torque_max)
    plot_exp1.main_figure(d, limits, path)
    print("  figure: %s" % path)
    return 0


if __name__ == "__main__":
    sys.exit(main())

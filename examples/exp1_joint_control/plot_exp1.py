#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Draws the figures of exp1_joint_control (the paper's Exp. 1, Fig. 4(b)).

Usage: /usr/bin/python3 plot_exp1.py DATA_DIR [FIGURE_DIR] [--angle-min RAD] [--angle-max RAD]
           [--velocity-max RAD/S] [--acceleration-max RAD/S^2] [--torque-limit NM]

Reads DATA_DIR/exp1_joint_control.csv and DATA_DIR/exp1_pid_comparison.csv
(written by exp1_joint_control) and writes FIGURE_DIR/exp1_joint_control.png
(angle, velocity, acceleration and torque of command, reference and
response, limits as grey bands) and FIGURE_DIR/exp1_pid_comparison.png (PSMC
and the PIDs around the release). FIGURE_DIR defaults to DATA_DIR. The limit
defaults are Exp. 1's (theta32, minimum angle -1.75 rad, 60 % torque).
Needs numpy and matplotlib (Debian: python3-matplotlib); exit status 3 without them.
"""
import argparse
import os
import sys

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
except ImportError as error:  # the caller prints how to plot later
    sys.stderr.write("plot_exp1.py: %s (install python3-matplotlib)\n" % error)
    sys.exit(3)

CONTACT = (6.0, 10.0)  # s, the ground is there
COLORS = {"cmd": "0.55", "ref": "tab:blue", "theta": "tab:red"}


def read(path):
    return np.genfromtxt(path, delimiter=",", names=True)


def limit_bands(ax, low, high, span):
    """Grey bands beyond the limits [low, high] (the paper's style); the axis shows `span` around them."""
    margin = span * (high - low)
    ax.axhspan(high, high + 1e9, color="0.85", zorder=0)
    ax.axhspan(low - 1e9, low, color="0.85", zorder=0)
    ax.set_ylim(low - margin, high + margin)


def contact_span(ax):
    ax.axvspan(*CONTACT, color="tab:green", alpha=0.07, zorder=0)


def main_figure(d, args, path):
    t = d["t"]
    fig, axes = plt.subplots(4, 1, sharex=True, figsize=(8.0, 9.0))
    ax = axes[0]
    ax.plot(t, d["cmd"], color=COLORS["cmd"], lw=1.0, label=r"command $\theta^\mathrm{cmd}$")
    ax.plot(t, d["theta_ref"], color=COLORS["ref"], lw=1.0, label=r"reference $\theta^\mathrm{ref}$")
    ax.plot(t, d["theta"], color=COLORS["theta"], lw=0.8, ls="--", label=r"response $\theta$")
    limit_bands(ax, args.angle_min, args.angle_max, 0.15)
    ax.set_ylabel("angle [rad]")
    ax.legend(loc="upper right", fontsize=8, ncol=3)
    ax.text(8.0, -0.55, "ground", ha="center", va="bottom", fontsize=8, color="tab:green")
    ax.axhline(-0.6, xmin=CONTACT[0] / t[-1], xmax=CONTACT[1] / t[-1], color="tab:green", lw=1.0)

    ax = axes[1]
    ax.plot(t, d["cmd_vel"], color=COLORS["cmd"], lw=0.8)
    ax.plot(t, d["ref_vel"], color=COLORS["ref"], lw=1.0)
    ax.plot(t, d["theta_vel"], color=COLORS["theta"], lw=0.8, ls="--")
    limit_bands(ax, -args.velocity_max, args.velocity_max, 0.25)
    ax.set_ylabel("velocity [rad/s]")

    ax = axes[2]
    ax.plot(t, d["cmd_acc"], color=COLORS["cmd"], lw=0.8)
    ax.plot(t, d["ref_acc"], color=COLORS["ref"], lw=1.0)
    ax.plot(t, d["theta_acc"], color=COLORS["theta"], lw=0.5, ls="--")
    limit_bands(ax, -args.acceleration_max, args.acceleration_max, 0.25)
    ax.set_ylabel(r"acceleration [rad/s$^2$]")

    ax = axes[3]
    ax.plot(t, d["tau"], color=COLORS["theta"], lw=0.8, label=r"torque $\tau$")
    limit_bands(ax, -args.torque_limit, args.torque_limit, 0.25)
    ax.set_ylabel("torque [Nm]")
    ax.set_xlabel("time [s]")
    for ax in axes:
        contact_span(ax)
        ax.grid(True, lw=0.3)
    axes[0].set_xlim(0.0, t[-1])
    fig.suptitle(
        r"Exp. 1 on the mock plant: $\theta_{32}$, trajectory modification + PSMC "
        "(grey: limits; green: ground contact; command spikes clipped)",
        fontsize=9,
    )
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)


def comparison_figure(c, args, path):
    window = (c["t"] >= 9.5) & (c["t"] < 13.0)
    t = c["t"][window]
    ref = c["theta_ref"][window]
    runs = [
        ("psmc", "PSMC (library)", "tab:red", "-"),
        ("pid", "PID, saturated, no anti-windup", "tab:gray", "-"),
        ("pid_conditional", "PID, conditional integration", "tab:orange", "--"),
        ("pid_backcalc", "PID, back-calculation", "tab:purple", ":"),
    ]
    fig, axes = plt.subplots(3, 1, sharex=True, figsize=(8.0, 7.5))
    ax = axes[0]
    ax.plot(t, ref, color=COLORS["ref"], lw=1.2, label=r"reference $\theta^\mathrm{ref}$")
    low = ref.min() - 0.35
    for key, label, color, style in runs:
        theta = c["theta_" + key][window]
        if theta.min() < low:
            label += " (off scale: %.1f rad)" % theta.min()
        ax.plot(t, theta, color=color, ls=style, lw=1.1, label=label)
    ax.set_ylim(low, -0.45)
    ax.set_ylabel("angle [rad]")
    ax.legend(loc="upper right", fontsize=8)
    ax = axes[1]
    for key, label, color, style in runs:
        error = 1e3 * (c["theta_" + key][window] - ref)
        ax.plot(t, error, color=color, ls=style, lw=1.1)
    ax.axhline(0.0, color="k", lw=0.5)
    ax.set_ylim(-150.0, 60.0)
    ax.set_ylabel(r"$\theta - \theta^\mathrm{ref}$ [mrad]")
    ax = axes[2]
    for key, label, color, style in runs:
        ax.plot(t, c["tau_" + key][window], color=color, ls=style, lw=1.0)
    limit_bands(ax, -args.torque_limit, args.torque_limit, 0.25)
    ax.set_ylabel("torque [Nm]")
    ax.set_xlabel("time [s]")
    for ax in axes:
        ax.axvline(CONTACT[1], color="tab:green", lw=0.8)
        ax.grid(True, lw=0.3)
    axes[0].set_xlim(t[0], t[-1])
    fig.suptitle("Release after 4 s of blocked contact (ground removed at 10 s): PSMC vs saturated PIDs", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("data_dir")
    parser.add_argument("figure_dir", nargs="?")
    parser.add_argument("--angle-min", type=float, default=-1.75)
    parser.add_argument("--angle-max", type=float, default=1.9198621771937625)
    parser.add_argument("--velocity-max", type=float, default=14.97)
    parser.add_argument("--acceleration-max", type=float, default=200.0)
    parser.add_argument("--torque-limit", type=float, default=6.36)
    args = parser.parse_args()
    figure_dir = args.figure_dir or args.data_dir
    os.makedirs(figure_dir, exist_ok=True)
    main_figure(read(os.path.join(args.data_dir, "exp1_joint_control.csv")), args,
                os.path.join(figure_dir, "exp1_joint_control.png"))
    comparison_figure(read(os.path.join(args.data_dir, "exp1_pid_comparison.csv")), args,
                      os.path.join(figure_dir, "exp1_pid_comparison.png"))


if __name__ == "__main__":
    main()

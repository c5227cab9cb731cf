#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Draws docs/figures/modes.png: the paper's trajectory mode against the
no-overshoot mode, from the CSV files written by examples/modes
(arms_modes).

    arms_modes /tmp/modes
    /usr/bin/python3 docs/make_modes_figure.py /tmp/modes docs/figures/modes.png

Uses only the standard library and Debian's python3-matplotlib (run it with
/usr/bin/python3, not another python3 on PATH).
"""
import csv
import os
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

PANELS = [
    ("step 1 rad amax 200 w 1.0", "1 rad step (200 rad/s$^2$, w1 = w2 = 1)"),
    ("ramp 2.0 vmax to 1 rad", "ramp at 2 vmax to 1 rad, then hold"),
    ("ramp 0.5 vmax to 1 rad", "ramp at 0.5 vmax to 1 rad, then hold (feasible)"),
    ("sine 3 rad 1 Hz (beyond vmax)", "sine 3 rad, 1 Hz (18.8 rad/s > vmax)"),
]

# The peers' figures come from a review of the library (not measured here).
PEERS = [
    "Peers, figures from a review (not measured here):",
    "  Ruckig: no overshoot, but 0.059 rad RMS on a feasible 1 Hz sine fed as positions only",
    "  libfranka limitRate: overshoots steps by 34-344 %",
]


def read(directory):
    traces = defaultdict(lambda: defaultdict(list))
    with open(os.path.join(directory, "modes_traces.csv"), newline="") as f:
        for row in csv.DictReader(f):
            series = traces[row["scenario"]]
            for key in ("t", "cmd", "paper", "no_overshoot"):
                series[key].append(float(row[key]))
    metrics = defaultdict(dict)
    with open(os.path.join(directory, "modes_metrics.csv"), newline="") as f:
        for row in csv.DictReader(f):
            metrics[row["scenario"]][row["metric"]] = (row["unit"], float(row["paper"]), float(row["no_overshoot"]))
    return traces, metrics


def fmt(value, unit):
    if unit == "s":
        return f"{value:.3f} s"
    if value == 0:
        return "0"
    return f"{value:.3g} rad"


def table_rows(metrics):
    rows = []
    for scenario, wanted in [
        ("step 1 rad amax 200 w 1.0", ["overshoot", "settle 1%", "landed exactly"]),
        ("step 1 rad amax 200 w 10.0", ["overshoot", "settle 1%"]),
        ("step 1 rad amax 200 w 0.1", ["overshoot", "settle 1%"]),
        ("step 1 rad amax 2000 w 1.0", ["overshoot", "settle 1%", "landed exactly"]),
        ("ramp 2.0 vmax to 1 rad", ["overshoot", "settle 1%"]),
        ("ramp 0.5 vmax to 1 rad", ["overshoot"]),
        ("sine 3 rad 1 Hz (beyond vmax)", ["RMS error"]),
        ("sine 1 rad 1 Hz (feasible)", ["RMS error"]),
        ("sine 1 rad 1 Hz + noise 0.01", ["RMS error"]),
        ("sine 1 rad 1 Hz held 4 samples", ["RMS error"]),
    ]:
        for name in wanted:
            if name not in metrics.get(scenario, {}):
                continue
            unit, paper, fresh = metrics[scenario][name]
            rows.append([scenario, name, fmt(paper, unit), fmt(fresh, unit)])
    return rows


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    traces, metrics = read(sys.argv[1])
    fig = plt.figure(figsize=(13, 15))
    grid = fig.add_gridspec(4, 2, height_ratios=[1, 1, 1.35, 0.22], hspace=0.35, wspace=0.18,
                            top=0.95, bottom=0.02, left=0.06, right=0.98)
    for i, (scenario, title) in enumerate(PANELS):
        ax = fig.add_subplot(grid[i // 2, i % 2])
        s = traces[scenario]
        ax.plot(s["t"], s["cmd"], color="0.55", lw=1.0, ls="--", label="command")
        ax.plot(s["t"], s["paper"], color="tab:red", lw=1.3, label="paper mode")
        ax.plot(s["t"], s["no_overshoot"], color="tab:blue", lw=1.3, label="no-overshoot mode")
        m = metrics[scenario]
        if "overshoot" in m:
            _, a, b = m["overshoot"]
            note = f"overshoot: paper {fmt(a, 'rad')}, no-overshoot {fmt(b, 'rad')}"
            if "settle 1%" in m:
                _, a, b = m["settle 1%"]
                note += f"\nsettling to 1 %: paper {a:.3f} s, no-overshoot {b:.3f} s"
            if "own braking distance" in m:
                _, a, _ = m["own braking distance"]
                note += f"\nbound: the ramp's own braking distance {a:.3f} rad"
        else:
            _, a, b = m["RMS error"]
            note = f"RMS error over 1-5 s: paper {a:.3f} rad, no-overshoot {b:.3f} rad"
        ax.text(0.98, 0.04, note, transform=ax.transAxes, ha="right", va="bottom", fontsize=8.5,
                bbox=dict(boxstyle="round", fc="white", ec="0.8"))
        ax.set_title(title, fontsize=10)
        ax.set_xlabel("t [s]")
        ax.set_ylabel("angle [rad]")
        ax.grid(alpha=0.3)
        if i == 0:
            ax.legend(loc="center right", fontsize=8.5)
    ax = fig.add_subplot(grid[2, :])
    ax.axis("off")
    rows = table_rows(metrics)
    table = ax.table(cellText=rows, colLabels=["scenario", "figure", "paper mode", "no-overshoot mode"],
                     loc="upper center", cellLoc="left", colWidths=[0.4, 0.17, 0.17, 0.2])
    table.auto_set_font_size(False)
    table.set_fontsize(8.5)
    table.scale(1, 1.3)
    notes = fig.add_subplot(grid[3, :])
    notes.axis("off")
    notes.text(0.0, 1.0, "\n".join(PEERS) + "\nT = 0.5 ms, vmax = 14.97 rad/s, amax = 200 rad/s$^2$ unless stated, "
            "angle limits far away; time-optimal rest-to-rest 1 rad: 0.141 s (200), 0.074 s (2000).\n"
            "Settling and landing are measured from the command's change; 'landed exactly' = theta_ref equals the "
            "command bit for bit from then on.", transform=notes.transAxes, fontsize=9, va="top")
    fig.suptitle("Trajectory modes: the paper's eq. (1)-(3) against the no-overshoot mode", fontsize=12,
                 y=0.985)
    fig.savefig(sys.argv[2], dpi=90)


if __name__ == "__main__":
    main()

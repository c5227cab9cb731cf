#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""The figure of one arms_sim run: DIR/NAME.png from DIR/log.csv and DIR/summary.json.

Usage: /usr/bin/python3 plot_sim.py DIR NAME [OUT.png]
Panels: torso path seen from above (with the planned path), torso height and tilt against time,
tracking errors (motor angle - reference) of the 12 motors, torques against Table I's F.
"""
import csv
import json
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

MOTORS = ["theta11", "theta12", "theta13", "theta21", "theta22", "theta23", "theta31", "theta32", "theta33",
          "theta41", "theta42", "theta_w"]
F = [20.8, 20.8, 20.8, 20.8, 10.6, 10.6, 20.8, 10.6, 10.6, 10.6, 10.6, 20.1]


def main():
    if len(sys.argv) < 3:
        print(__doc__, file=sys.stderr)
        return 2
    directory, name = sys.argv[1], sys.argv[2]
    out = sys.argv[3] if len(sys.argv) > 3 else f"{directory}/{name}.png"
    with open(f"{directory}/log.csv") as f:
        rows = list(csv.DictReader(f))
    with open(f"{directory}/summary.json") as f:
        summary = json.load(f)
    col = {k: [float(r[k]) for r in rows] for k in rows[0]}
    t = col["t"]
    fig, ax = plt.subplots(2, 2, figsize=(11, 7.5))
    a = ax[0][0]
    a.plot(col["planned_x"], col["planned_y"], "k--", lw=1, label="planned")
    a.plot(col["x"], col["y"], "C0", lw=1.5, label="torso (simulated)")
    a.set_xlabel("x, m")
    a.set_ylabel("y, m")
    a.set_aspect("equal", adjustable="datalim")
    a.set_title("torso path seen from above")
    a.legend(loc="best", fontsize=8)
    a = ax[0][1]
    a.plot(t, col["z"], "C0", label="height, m")
    a.set_xlabel("t, s")
    a.set_ylabel("torso height, m")
    b = a.twinx()
    tilt = [math.degrees(math.acos(max(-1.0, min(1.0, math.cos(r) * math.cos(p)))))
            for r, p in zip(col["roll"], col["pitch"])]
    b.plot(t, tilt, "C3", lw=1, label="tilt, deg")
    b.set_ylabel("tilt, deg", color="C3")
    a.set_title("torso height and tilt")
    a = ax[1][0]
    for i, m in enumerate(MOTORS):
        e = [1e3 * (x - r) for x, r in zip(col["angle_" + m], col["ref_" + m])]
        a.plot(t, e, lw=0.8, label=m, color=plt.cm.tab20(i))
    a.set_xlabel("t, s")
    a.set_ylabel("motor angle - reference, mrad")
    a.set_title("tracking errors (rms %.2g rad, max %.2g rad)" % (summary["rms_tracking_error_rad"],
                                                                   summary["max_tracking_error_rad"]))
    a.legend(ncol=4, fontsize=6)
    a = ax[1][1]
    for i, m in enumerate(MOTORS):
        a.plot(t, [x / F[i] for x in col["tau_" + m]], lw=0.8, label=m, color=plt.cm.tab20(i))
    a.axhline(1.0, color="k", ls=":", lw=1)
    a.axhline(-1.0, color="k", ls=":", lw=1)
    a.set_ylim(-1.1, 1.1)
    a.set_xlabel("t, s")
    a.set_ylabel("tau / F (Table I)")
    a.set_title("torques against F")
    fig.suptitle("arms_sim %s: passed %s, distance %.2f m (plan %.2f), heading %.0f deg (plan %.0f), "
                 "real-time factor %.1f" % (name, summary["passed"], summary["distance_m"],
                                            summary["planned_distance_m"], summary["heading_change_deg"],
                                            summary["planned_heading_change_deg"], summary["real_time_factor"]))
    fig.tight_layout()
    fig.savefig(out, dpi=90)
    return 0


if __name__ == "__main__":
    sys.exit(main())

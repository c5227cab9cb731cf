#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""A bounded sweep of arms_sim over the option ranges: prints a Markdown table and the pass rate.

Usage: /usr/bin/python3 sweep.py ARMS_SIM WORK_DIR EXPERIMENT [EXPERIMENT ...]
Each run varies one option from the defaults (mass scale, friction, payload, seed), plus the corners
of mass scale x friction, plus the terrain experiments' own options (TERRAIN_CASES: their ranges' ends
and middle, and the steepest terrain at the low friction and the high mass; exp4's at 0.75, the lowest
friction its 15 deg incline holds, docs/simulation.md "Sweep"). Rendering off.
"""
import itertools
import json
import subprocess
import sys


def run(sim, work, experiment, args):
    out = f"{work}/{experiment}_" + "_".join(a.lstrip("-") for a in args).replace(".", "p")
    r = subprocess.run([sim, "--experiment", experiment, "--output-dir", out, "--no-render"] + args,
                       capture_output=True, text=True)
    if r.returncode != 0:
        return None, r.stderr.strip()
    with open(f"{out}/summary.json") as f:
        return json.load(f), r.stdout.strip().splitlines()[0]


TERRAIN_CASES = {
    "exp4": [["--slope-deg", v] for v in ("0", "5", "15")] +
            [["--slope-deg", "15", "--friction", "0.75"], ["--slope-deg", "15", "--mass-scale", "1.2", "--friction", "0.75"]],
    "exp7": [["--step-mm", v] for v in ("40", "50", "60", "70")] + [["--slope-deg", v] for v in ("6", "10")] +
            [["--step-mm", "80", "--slope-deg", "10", "--friction", "0.5"],
             ["--step-mm", "80", "--slope-deg", "10", "--mass-scale", "1.2", "--friction", "0.5"],
             ["--step-mm", "80", "--slope-deg", "10", "--mass-scale", "0.8", "--friction", "0.5"]],
    "exp5": [["--block-height-mm", v] for v in ("20", "35", "60")] +
            [["--block-seed", v] for v in ("0", "7", "12345")] +
            [["--block-height-mm", "60", "--block-seed", v] for v in ("2", "9")] +
            [["--block-height-mm", "60", "--friction", "0.5"], ["--block-height-mm", "60", "--mass-scale", "1.2"]],
}


def main():
    if len(sys.argv) < 4:
        print(__doc__, file=sys.stderr)
        return 2
    sim, work, experiments = sys.argv[1], sys.argv[2], sys.argv[3:]
    cases = [[]]
    cases += [["--mass-scale", str(m)] for m in (0.8, 0.9, 1.1, 1.2)]
    cases += [["--friction", str(m)] for m in (0.5, 0.65, 1.0, 1.2)]
    cases += [["--payload-kg", str(m)] for m in (0.5, 1.0)]
    cases += [["--seed", str(s)] for s in (2, 3, 4)]
    cases += [["--mass-scale", str(m), "--friction", str(f)] for m, f in itertools.product((0.8, 1.2), (0.5, 1.2))]
    cases += [["--trajectory-mode", "paper"]]
    total = passed = 0
    print("| experiment | options | passed | distance m (plan) | progress m | heading deg (plan) | max tilt deg | rms err rad | sat. fraction |")
    print("|---|---|---|---|---|---|---|---|---|")
    for e in experiments:
        for c in cases + TERRAIN_CASES.get(e, []):
            s, line = run(sim, work, e, c)
            total += 1
            if s is None:
                print(f"| {e} | {' '.join(c) or 'defaults'} | error: {line} | | | | | | |")
                continue
            passed += bool(s["passed"])
            print(f"| {e} | {' '.join(c) or 'defaults'} | {s['passed']} | {s['distance_m']:.3f} ({s['planned_distance_m']:.3f}) | {s['progress_m']:.3f} | "
                  f"{s['heading_change_deg']:.1f} ({s['planned_heading_change_deg']:.1f}) | {s['max_tilt_deg']:.2f} | "
                  f"{s['rms_tracking_error_rad']:.2g} | {s['torque_saturation_fraction']:.2g} |", flush=True)
    print(f"\npassed {passed} of {total}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/python3
"""The three phases of a run's front and of its 99 %-mass front, side by side.

    /usr/bin/python3 tests/validation/front_phases.py CASE_OUT [CASE_OUT ...]

For each run folder (a `runout run` OUT or a study's cases/<case>) reads metrics.json and
timeseries.csv and fits the report's continuous three-segment line (acceleration, constant speed,
deceleration; validation_report.front_phases) to (x - L_ini) / L_ini against t / t_c, once for
the front (front_m, the farthest x where the deposit is thicker than 0.01 H_ini) and once for the
99 %-mass front (front_mass99_m), each up to its own arrest time by the report's rule. Prints
the three durations and the end, in t_c.

Lajeunesse et al. (2005) give 0.8, 1.9 and 0.6 t_c. The report checks the front's phases; the
99 %-mass front leaves out the thin tip, so the two side by side tell whether a long deceleration
is the tip's (docs/validation.md, "Why the unmet checks are unmet", the three phases).
"""
import json
import os
import sys

from validation_report import FRONTS, front_phases, number, read_csv


def main(folders):
    if not folders:
        print("usage: " + __doc__.strip().splitlines()[2].strip(), file=sys.stderr)
        return 2
    print("| run | cell size (m) | front | acceleration (t_c) | constant speed (t_c) | deceleration (t_c) | end (t_c) |")
    print("|---|---|---|---|---|---|---|")
    for folder in folders:
        with open(os.path.join(folder, "metrics.json")) as f:
            metrics = json.load(f)
        rows = read_csv(os.path.join(folder, "timeseries.csv"))
        L, t_c = number(metrics["L_ini_m"]), number(metrics["t_c_s"])
        times = [number(r["time_s"]) for r in rows]
        for label, column in FRONTS:
            found = front_phases(times, [number(r[column]) for r in rows], L, t_c)
            cells = " | ".join(f"{v:.2f}" for v in found[:4]) if found else "- | - | - | never stopped"
            print(f"| {os.path.basename(os.path.normpath(folder))} | {number(metrics['cell_size_m']):.5g} | {label} | {cells} |")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

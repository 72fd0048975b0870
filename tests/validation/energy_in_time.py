#!/usr/bin/python3
"""Where gravity's work goes while a run flows, at the same times for several runs.

    /usr/bin/python3 tests/validation/energy_in_time.py [--times T1,T2,...] CASE_OUT [CASE_OUT ...]

For each run folder (a `runout run` OUT or a study's cases/<case>) reads timeseries.csv and prints,
at each time (s; default 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.8), gravity's work, the kinetic energy,
what the material's plastic flow, the base and the transfers had taken (J per metre of width),
and the static and flowing areas (m2), each interpolated linearly between the rows around the
time. Runs of one scene at several cell sizes tell when their paths part: in the collapse (gravity's
work) or in the spreading after it (kinetic energy, flowing area). Used in docs/validation_history.md,
"The base's excess strength".
"""
import os
import sys

import numpy as np

from validation_report import DISSIPATIONS, number, read_csv

COLUMNS = ([("gravity's work", "gravity_work_J_m"), ("kinetic", "kinetic_J_m")] + DISSIPATIONS +
           [("static area", "static_area_m2"), ("flowing area", "flowing_area_m2")])
DEFAULT_TIMES = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.8]


def at_times(rows, times):
    """{column: [value at each time]}; NaN past the run's last row."""
    t = np.array([number(r["time_s"]) for r in rows])
    values = {}
    for _, key in COLUMNS:
        column = np.array([number(r[key]) for r in rows])
        values[key] = [float(np.interp(s, t, column)) if s <= t[-1] else float("nan") for s in times]
    return values


def main(args):
    times = DEFAULT_TIMES
    if args[:1] == ["--times"]:
        if len(args) < 2:
            raise SystemExit(__doc__)
        try:
            times = [float(s) for s in args[1].split(",")]
        except ValueError:
            raise SystemExit(f"--times: not a comma-separated list of seconds: {args[1]}")
        args = args[2:]
    if not args or any(a.startswith("-") for a in args):
        raise SystemExit(__doc__)
    print("case | t (s) | " + " | ".join(name for name, _ in COLUMNS))
    for case in args:
        path = os.path.join(case, "timeseries.csv")
        if not os.path.exists(path):
            raise SystemExit(f"{path} does not exist")
        values = at_times(read_csv(path), times)
        for k, s in enumerate(times):
            cells = [f"{values[key][k]:.4f}" if key.endswith("m2") else f"{values[key][k]:.1f}" for _, key in COLUMNS]
            print(f"{os.path.basename(os.path.normpath(case))} | {s:g} | " + " | ".join(cells))


if __name__ == "__main__":
    main(sys.argv[1:])

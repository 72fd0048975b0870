#!/usr/bin/python3
"""The points that keep a run from stopping: where they are, where they came from, what drives them.

    /usr/bin/python3 tests/validation/fast_points.py CASE_OUT [FROM_TIME_S]

A run stops once the largest point speed has stayed below metrics.stop_speed sqrt(g H_ini) for a
window after t_fin (ARCHITECTURE.md, "Front and stop"); a handful of fast points hold it off. For
each point frame (frames/points_NNNN.vtp, listed in run.pvd) from FROM_TIME_S on (default 0.5 s),
this prints how many points are faster than the stop speed (0.01 sqrt(g H_ini), the default; H_ini
from metrics.json), their height above the base and x, where they started (the first frame, by
point id), how many are opened (separated: field `opening` > 0), and the fastest one's speed. For
the fastest point it prints the horizontal grid velocity of the nodes at z = 0, h and 2 h above
the base in the column nearest it, from the grid frame of the same time (a `runout run` writes
both every output.frame_interval_s). Used in docs/validation_history.md, "A sheet ahead of the front".
Needs Debian's python3-vtk9.
"""
import math
import sys

import numpy as np

from basal_velocity import column
from run_frames import grid_frame, listed_frames, metrics_of, read_points


def main(argv):
    if not 1 <= len(argv) <= 2:
        raise SystemExit(__doc__)
    case = argv[0]
    from_time = float(argv[1]) if len(argv) > 1 else 0.5
    height = metrics_of(case)["H_ini_m"]
    stop_speed = 0.01 * math.sqrt(9.81 * height)
    frames = listed_frames(case, "points")
    start, start_fields = read_points(case, frames[0][1])
    start_row = {int(i): k for k, i in enumerate(start_fields["id"])}
    print(f"{case}: stop speed {stop_speed:.4f} m/s")
    print("t (s) | fast points | z (mm) | x (m) | started at z (m) | started at x (m) | opened | "
          "fastest (m/s) | grid v_x at z = 0, h, 2h under it (m/s)")
    for t, name in frames:
        if t < from_time - 1e-9:
            continue
        x, fields = read_points(case, name)
        speed = np.linalg.norm(fields["velocity"], axis=1)
        fast = np.nonzero(speed > stop_speed)[0]
        if fast.size == 0:
            print(f"{t:.3f} | 0 |")
            continue
        origin = np.array([start_row[int(i)] for i in fields["id"][fast]])
        fastest = fast[np.argmax(speed[fast])]
        _, grid = grid_frame(case, t)
        _, _, vx, _ = column(grid, x[fastest, 0])
        print(f"{t:.3f} | {fast.size} | {1000 * x[fast, 2].min():.2f}-{1000 * x[fast, 2].max():.2f} | "
              f"{x[fast, 0].min():.3f}-{x[fast, 0].max():.3f} | "
              f"{start[origin, 2].min():.3f}-{start[origin, 2].max():.3f} | "
              f"{start[origin, 0].min():.4f}-{start[origin, 0].max():.4f} | "
              f"{int((fields['opening'][fast] > 0).sum())} | {speed[fastest]:.3f} | "
              + ", ".join(f"{v:.3f}" for v in vx[:3]))


if __name__ == "__main__":
    main(sys.argv[1:])

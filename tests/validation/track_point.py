"""One point's history through a run's frames, by its id (the frames' `id` field, which the run's
messages name): position, velocity, volume against its first frame's, opening, mean pressure,
plastic strain.

    /usr/bin/python3 tests/validation/track_point.py OUT ID [FROM_TIME_S]

OUT is a run's output folder (run.pvd and frames/). Needs Debian's python3-vtk9.
"""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from run_frames import listed_frames, read_points  # noqa: E402


def main():
    if len(sys.argv) not in (3, 4):
        raise SystemExit(__doc__)
    case, point_id = sys.argv[1], int(sys.argv[2])
    start = float(sys.argv[3]) if len(sys.argv) == 4 else 0.0
    frames = listed_frames(case, "points")
    first_volume = None
    print("| t (s) | x (m) | z (mm) | v_x (m/s) | v_z (m/s) | volume / first | opening | mean pressure (Pa) | plastic strain |")
    print("|---|---|---|---|---|---|---|---|---|")
    for t, name in frames:
        x, fields = read_points(case, name)
        found = np.where(fields["id"] == point_id)[0]
        if found.size == 0:
            raise SystemExit(f"{case}/{name}: no point has id {point_id}")
        k = found[0]
        if first_volume is None:
            first_volume = fields["volume"][k]
        if t < start:
            continue
        v = fields["velocity"][k]
        print(f"| {t:.3f} | {x[k, 0]:.4f} | {1e3 * x[k, 2]:.3f} | {v[0]:.3f} | {v[2]:.3f} | "
              f"{fields['volume'][k] / first_volume:.3g} | {fields['opening'][k]:.4f} | "
              f"{fields['mean_pressure'][k]:.3g} | {fields['plastic_strain'][k]:.3g} |")


if __name__ == "__main__":
    main()

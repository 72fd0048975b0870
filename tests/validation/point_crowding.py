#!/usr/bin/python3
"""Where the material points crowd into lines and leave the cells between them empty.

    /usr/bin/python3 tests/validation/point_crowding.py CASE_OUT [CASE_OUT ...]
    /usr/bin/python3 tests/validation/point_crowding.py --plot X0 X1 Z1 OUT.png CASE_OUT [CASE_OUT ...]

Each material point carries its current volume (det F times its initial volume; field `volume` of
frames/points_NNNN.vtp). Where the points tile the material, the volume of the points inside a
square of the plane is at most the square's area. When the flow stretches the material a great
deal in one direction and shortens it in the other, the points, which move with the material,
end up close together along the shortened direction and far apart along the stretched one: in
lines with empty cells between them. Their volumes stay right (the total is conserved), but they
are packed into less room than they stand for, and the grid sees gaps.

For each point frame listed in run.pvd this prints the share of the points' volume that does not
fit in its square, sum over squares of max(0, V_square - A_square) / sum V, for squares of h, 2 h
and 4 h (h from metrics.json). A sheared deposit's uneven spacing alone gives a few per cent at
h; lines of points with gaps of cells between them still show at 4 h. At the end it prints
metrics.json's deposit_area_relative_change (the area under the deposit's surface against the
initial area) beside volume_relative_change: a deposit area well below the volume means points
packed into lines.

With --plot it draws each case's last frame in the window 0 <= z <= Z1, X0 <= x <= X1 (m), the
points coloured by their number (so a line of points of one colour was one column at seeding),
over the grid's cells, into OUT.png (cases side by side). Used in docs/validation_history.md, "Points in
lines". Needs Debian's python3-vtk9 (and python3-matplotlib for --plot).
"""
import os
import sys

import numpy as np

from run_frames import listed_frames, metrics_of, read_points

SQUARES_IN_CELLS = (1, 2, 4)


def read_frame(case, name):
    x, fields = read_points(case, name)
    return x, fields["volume"], fields["id"]


def excess_share(x, volume, square):
    """Share of the points' volume beyond the area of the square it lies in."""
    ix = np.floor(x[:, 0] / square).astype(np.int64)
    iz = np.floor(x[:, 2] / square).astype(np.int64)
    _, inverse = np.unique((ix - ix.min()) * (iz.max() - iz.min() + 1) + (iz - iz.min()), return_inverse=True)
    per_square = np.bincount(inverse, weights=volume)
    return np.maximum(0.0, per_square - square * square).sum() / volume.sum()


def report(case):
    metrics = metrics_of(case)
    h = metrics["cell_size_m"]
    print(f"{case}: h = {h:.5g} m")
    print("t (s) | " + " | ".join(f"volume beyond its square of {k} h" for k in SQUARES_IN_CELLS))
    for t, name in listed_frames(case, "points"):
        x, volume, _ = read_frame(case, name)
        print(f"{t:.3f} | " + " | ".join(f"{100 * excess_share(x, volume, k * h):.1f} %" for k in SQUARES_IN_CELLS))
    print(f"volume change {100 * metrics['volume_relative_change']:+.2f} %, "
          f"deposit area change {100 * metrics['deposit_area_relative_change']:+.1f} %")


def plot(window, out, cases):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    x0, x1, z1 = window
    figure, axes = plt.subplots(1, len(cases), figsize=(5 * len(cases), 5 * z1 / (x1 - x0) + 0.8), squeeze=False)
    for ax, case in zip(axes[0], cases):
        metrics = metrics_of(case)
        h = metrics["cell_size_m"]
        t, name = listed_frames(case, "points")[-1]
        x, _, ids = read_frame(case, name)
        inside = (x[:, 0] >= x0) & (x[:, 0] <= x1) & (x[:, 2] <= z1)
        for line in np.arange(0.0, x1 + h, h):
            ax.axvline(line, lw=0.3, color="0.7")
        for line in np.arange(0.0, z1 + h, h):
            ax.axhline(line, lw=0.3, color="0.7")
        ax.scatter(x[inside, 0], x[inside, 2], s=2, c=ids[inside], cmap="viridis")
        ax.set_xlim(x0, x1)
        ax.set_ylim(0.0, z1)
        ax.set_aspect("equal")
        ax.set_xlabel("x (m)")
        ax.set_ylabel("z (m)")
        ax.set_title(f"{os.path.normpath(case)}, {metrics['n_points']} points, t = {t:.2f} s", fontsize=9)
    figure.tight_layout()
    figure.savefig(out, dpi=90)


def main(argv):
    if argv[:1] == ["--plot"]:
        if len(argv) < 6:
            raise SystemExit(__doc__)
        plot((float(argv[1]), float(argv[2]), float(argv[3])), argv[4], argv[5:])
        return
    if not argv:
        raise SystemExit(__doc__)
    for case in argv:
        report(case)


if __name__ == "__main__":
    main(sys.argv[1:])

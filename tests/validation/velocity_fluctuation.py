#!/usr/bin/python3
"""How much of a run's kinetic energy the grid does not resolve, frame by frame.

    /usr/bin/python3 tests/validation/velocity_fluctuation.py CASE_OUT [CASE_OUT ...]

A transfer that keeps the points' own velocities (a FLIP blend, solver.flip_fraction > 0) can
carry velocity noise that the grid does not see. For each point frame of each case this bins the
points into squares of two cells (the cell size from metrics.json; about sixteen points a square
at two points a cell), fits each square's volume-weighted velocities with an affine field
v = a + G (x - x_c) by least squares (what APIC's transfer carries inside a cell), and prints the
kinetic energy of what is left, sum V |v - a - G (x - x_c)|^2 / 2, as a share of the kinetic
energy sum V |v|^2 / 2 (the density cancels; a point's volume stands in for its mass, which is
exact to the run's volume change). The last line of each case is the run's energy budget at its
end (timeseries.csv): what gravity did, and the shares the material, the base and the transfers
took. Used in docs/validation.md, "Options of the core and Young's modulus".
Needs Debian's python3-vtk9.
"""
import os
import sys

import numpy as np

from run_frames import listed_frames, metrics_of, read_points
from validation_report import dissipation_shares, read_csv


def unresolved_share(x, v, volume, square):
    """Kinetic energy outside each square's least-squares affine velocity field, over the total."""
    cell = np.floor(x / square).astype(np.int64)
    _, of = np.unique(cell, axis=0, return_inverse=True)
    of = of.ravel()
    weight = np.bincount(of, volume)
    centre = np.stack([np.bincount(of, volume * x[:, i]) for i in range(2)], 1) / weight[:, None]
    mean = np.stack([np.bincount(of, volume * v[:, i]) for i in range(2)], 1) / weight[:, None]
    dx, dv = x - centre[of], v - mean[of]
    moment = np.zeros((len(weight), 2, 2))
    cross = np.zeros((len(weight), 2, 2))
    for i in range(2):
        for j in range(2):
            moment[:, i, j] = np.bincount(of, volume * dx[:, i] * dx[:, j])
            cross[:, i, j] = np.bincount(of, volume * dx[:, i] * dv[:, j])
    # A square with its points on one line fits its mean only: a tiny Tikhonov term keeps it solvable.
    moment += 1e-9 * square ** 2 * weight[:, None, None] * np.eye(2)
    gradient = np.linalg.solve(moment, cross)  # gradient[s, i, j] = d v_j / d x_i
    left = dv - np.einsum("pi,pij->pj", dx, gradient[of])
    total = np.sum(volume * (v ** 2).sum(1))
    return np.sum(volume * (left ** 2).sum(1)) / total if total > 0 else 0.0


def main(argv):
    if not argv:
        raise SystemExit(__doc__)
    for case in argv:
        square = 2.0 * metrics_of(case)["cell_size_m"]
        print(f"{case}: kinetic energy outside an affine field over squares of {square:g} m")
        for time, name in listed_frames(case, "points"):
            position, fields = read_points(case, name)
            x, v = position[:, [0, 2]], fields["velocity"][:, [0, 2]]
            if np.any(v):
                print(f"  t = {time:.3f} s: {unresolved_share(x, v, fields['volume'], square):.2e}")
        last = read_csv(os.path.join(case, "timeseries.csv"))[-1]
        print(f"  at the end: gravity did {float(last['gravity_work_J_m']):.1f} J/m; dissipated by " +
              ", ".join(f"the {name} {100 * share:.1f} %" for name, share in dissipation_shares(last)))


if __name__ == "__main__":
    main(sys.argv[1:])

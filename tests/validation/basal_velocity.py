#!/usr/bin/python3
"""The flow's velocity just above the base: how much slides on the base, how much shears above it.

    /usr/bin/python3 tests/validation/basal_velocity.py X_M TIME_S CASE_OUT [CASE_OUT ...]

For each run folder (a `runout run` OUT or a study's cases/<case>), reads the grid frame
(frames/grid_NNNN.vti, listed in run.pvd) nearest to TIME_S with VTK's reader, takes the column of
nodes nearest to x = X_M, and prints the horizontal grid velocity (m/s) at the base (z = 0: the
slip) and at z = 6.25, 12.5, 25 and 50 mm above it, with the flow's depth there (the highest node
with mass). The grid velocity is the nodal value, momentum over mass, the quantity the base's
friction acts on (docs/theory.md, "Walls and base"); between nodes it is interpolated linearly, so
at a coarse size the heights below one cell are an interpolation, not a node's value. Read beside
the runout, it tells whether refining the grid changes how the flow meets the base
(docs/validation_history.md, "How the flow meets the base"). Needs Debian's python3-vtk9.
"""
import os
import sys

import numpy as np
from vtk.util.numpy_support import vtk_to_numpy

from run_frames import grid_frame

HEIGHTS_M = [0.0, 0.00625, 0.0125, 0.025, 0.05]


def column(grid, x_m):
    """Node heights above the base, nodal masses and horizontal velocities of the column nearest x."""
    nx, _, nz = grid.GetDimensions()
    ox, _, oz = grid.GetOrigin()
    h = grid.GetSpacing()[0]
    i = int(round((x_m - ox) / h))
    if not 0 <= i < nx:
        raise SystemExit(f"x = {x_m} m lies outside the grid ({ox:.4g} to {ox + (nx - 1) * h:.4g} m)")
    data = grid.GetPointData()
    mass = vtk_to_numpy(data.GetArray("mass_with_wall_images")).reshape(nz, nx)[:, i]
    vx = vtk_to_numpy(data.GetArray("velocity")).reshape(nz, nx, 3)[:, i, 0]
    z = oz + h * np.arange(nz)
    above = z >= -1e-9 * h
    return z[above], mass[above], vx[above], h


def main(argv):
    if len(argv) < 3:
        raise SystemExit(__doc__)
    x_m, time_s, cases = float(argv[0]), float(argv[1]), argv[2:]
    print(f"x = {x_m} m | case | h (m) | t (s) | depth (m) | " +
          " | ".join(f"v at z = {1000 * z:g} mm" for z in HEIGHTS_M))
    for case in cases:
        t, grid = grid_frame(case, time_s)
        z, mass, vx, h = column(grid, x_m)
        with_mass = np.nonzero(mass > 0)[0]
        depth = z[with_mass.max()] if with_mass.size else 0.0
        # Above the flow's surface there is nothing to measure: "-".
        values = [f"{np.interp(height, z, vx):.3f}" if height <= depth else "-" for height in HEIGHTS_M]
        print(f"{os.path.basename(os.path.normpath(case))} | {h:.5g} | {t:.3f} | {depth:.4f} | " + " | ".join(values))


if __name__ == "__main__":
    main(sys.argv[1:])

#!/usr/bin/python3
"""Mass-fraction fronts of finished runs: how far the mass has spread, quantile by quantile.

    /usr/bin/python3 tests/validation/mass_fronts.py CASE_OUT [CASE_OUT ...]

For each run folder (a `runout run` OUT or a study's cases/<case>), reads metrics.json and the last
point frame (frames/points_NNNN.vtp, the state at the end of the run) with VTK's reader, and prints
for q = 0.5, 0.9, 0.95, 0.99 and 0.999 the x that has the share q of the material behind it, less
L_ini. q = 0.5 is the median of the mass (near the back wall), 0.99 the 99 %-mass front of
timeseries.csv at the end. Points are weighed by their mass (the frames' `mass`): a split point's
halves carry half its mass each (until 2026-12-25 this script counted points, which put the 99 %
front 4.4 % too far in the default run, where half the points are halves; frames written before
then have no `mass`, and the script says so). The quantiles tell
the bulk's spread from the thin tip's, which dL (a thickness threshold) mixes (docs/validation_history.md,
"The bulk and the tip"). Needs Debian's python3-vtk9.
"""
import glob
import json
import os
import sys

import numpy as np
import vtk
from vtk.util.numpy_support import vtk_to_numpy

QUANTILES = [0.5, 0.9, 0.95, 0.99, 0.999]


def final_x(case):
    frames = sorted(glob.glob(os.path.join(case, "frames", "points_*.vtp")))
    if not frames:
        raise SystemExit(f"{case}: no frames/points_*.vtp (run with output.vtk = true)")
    reader = vtk.vtkXMLPolyDataReader()
    reader.SetFileName(frames[-1])
    reader.Update()
    data = reader.GetOutput()
    mass = data.GetPointData().GetArray("mass")
    if mass is None:
        raise SystemExit(f"{frames[-1]}: no point field 'mass' (a frame of runout before 2026-12-25)")
    return vtk_to_numpy(data.GetPoints().GetData())[:, 0], vtk_to_numpy(mass)


def main(cases):
    if not cases:
        raise SystemExit(__doc__)
    print("case | h (m) | dL (m) | " + " | ".join(f"q = {q}" for q in QUANTILES))
    for case in cases:
        with open(os.path.join(case, "metrics.json")) as f:
            metrics = json.load(f)
        x, mass = final_x(case)
        order = np.argsort(x, kind="stable")
        x = x[order]
        share = np.cumsum(mass[order]) / mass.sum()
        fronts = [x[np.searchsorted(share, q)] - metrics["L_ini_m"] for q in QUANTILES]
        print(f"{os.path.basename(os.path.normpath(case))} | {metrics['cell_size_m']:.5g} | {metrics['delta_L_m']:.4f} | " +
              " | ".join(f"{front:.4f}" for front in fronts))


if __name__ == "__main__":
    main(sys.argv[1:])

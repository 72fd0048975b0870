"""Reading a run's VTK frames (OUT/run.pvd and frames/) with VTK's own readers, for the scripts
beside this one. Needs Debian's python3-vtk9."""
import json
import os
import re

import vtk
from vtk.util.numpy_support import vtk_to_numpy


def listed_frames(case, kind):
    """(time, file) of every frame of `kind` ("points" or "grid") that run.pvd lists, in order."""
    suffix = "vtp" if kind == "points" else "vti"
    with open(os.path.join(case, "run.pvd")) as f:
        listed = re.findall(rf'timestep="([^"]+)"[^>]*file="(frames/{kind}_\d+\.{suffix})"', f.read())
    if not listed:
        raise SystemExit(f"{case}: run.pvd lists no {kind} frames" +
                         (" (run with output.vtk = true)" if kind == "grid" else ""))
    return [(float(t), name) for t, name in listed]


def read_points(case, name):
    """Positions (n x 3: x, y = 0, z) and every point field of a points frame, as NumPy arrays."""
    reader = vtk.vtkXMLPolyDataReader()
    reader.SetFileName(os.path.join(case, name))
    reader.Update()
    data = reader.GetOutput()
    fields = data.GetPointData()
    arrays = {fields.GetArrayName(i): vtk_to_numpy(fields.GetArray(i)) for i in range(fields.GetNumberOfArrays())}
    return vtk_to_numpy(data.GetPoints().GetData()), arrays


def grid_frame(case, time_s):
    """The time and the vtkImageData of the grid frame nearest to time_s."""
    t, name = min(listed_frames(case, "grid"), key=lambda frame: abs(frame[0] - time_s))
    reader = vtk.vtkXMLImageDataReader()
    reader.SetFileName(os.path.join(case, name))
    reader.Update()
    return t, reader.GetOutput()


def metrics_of(case):
    """The run's metrics.json, as a dict."""
    with open(os.path.join(case, "metrics.json")) as f:
        return json.load(f)

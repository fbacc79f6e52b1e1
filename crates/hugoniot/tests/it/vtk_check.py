#!/usr/bin/env python3
"""Read a Hugoniot VTU snapshot with VTK's own XML reader (the library ParaView is built on)
and print what it found as JSON: point count, the points, a point-data field, the time."""
import json
import sys

import vtk
from vtk.util.numpy_support import vtk_to_numpy

path, field = sys.argv[1], sys.argv[2]
reader = vtk.vtkXMLUnstructuredGridReader()
reader.SetFileName(path)
reader.Update()
grid = reader.GetOutput()
if reader.GetErrorCode() != 0 or grid is None:
    sys.exit(f"VTK could not read {path}")
arr = grid.GetPointData().GetArray(field)
if arr is None:
    sys.exit(f"VTK found no point array {field!r} in {path}")
time = grid.GetFieldData().GetArray("TimeValue")
print(json.dumps({
    "points": grid.GetNumberOfPoints(),
    "cells": grid.GetNumberOfCells(),
    "xyz": [float(v) for v in vtk_to_numpy(grid.GetPoints().GetData()).ravel()],
    "values": [float(v) for v in vtk_to_numpy(arr).ravel()],
    "components": arr.GetNumberOfComponents(),
    "time": float(time.GetValue(0)) if time is not None else None,
}))

"""Frames of an mgcd-pack run folder as NumPy arrays (reads its ParaView series with VTK)."""

from __future__ import annotations

import os
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np


@dataclass
class Frame:
    """One frame of a run: the particles at one simulated time.

    Attributes
    ----------
    time : float
        Simulated time (s), the frame's TimeValue.
    step : int
        The step it was written at (-1 if the file does not say).
    file : pathlib.Path
        The .vtu file.
    positions : (N, 3) float64 array
        Particle centres (m).
    arrays : dict of str to array
        The point arrays by name: id, radius, type, velocity, omega, force, coordination,
        grid_level (see the README's table of run files).
    """

    time: float
    step: int
    file: Path
    positions: np.ndarray
    arrays: dict[str, np.ndarray] = field(default_factory=dict)

    def __getitem__(self, name: str) -> np.ndarray:
        """A point array by name (``frame["radius"]``)."""
        return self.arrays[name]


def _read_vtu(path: Path):
    from vtkmodules.util.numpy_support import vtk_to_numpy
    from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader

    reader = vtkXMLUnstructuredGridReader()
    reader.SetFileName(os.fspath(path))
    reader.Update()
    grid = reader.GetOutput()
    if grid is None or reader.GetErrorCode() != 0:
        raise ValueError(f"'{path}': not a readable VTK unstructured grid")
    points = grid.GetPoints()
    positions = (vtk_to_numpy(points.GetData()).astype(np.float64, copy=False)
                 if points is not None else np.zeros((0, 3)))
    arrays = {}
    pd = grid.GetPointData()
    for k in range(pd.GetNumberOfArrays()):
        a = pd.GetArray(k)
        if a is not None:
            arrays[a.GetName()] = vtk_to_numpy(a)
    step = -1
    fd = grid.GetFieldData()
    s = fd.GetArray("step") if fd is not None else None
    if s is not None and s.GetNumberOfTuples() > 0:
        step = int(s.GetValue(0))
    return positions, arrays, step


def read_series(run_folder: str | os.PathLike, name: str = "series.pvd") -> list[Frame]:
    """The frames of a run, sorted by time.

    Reads ``run_folder/series.pvd`` (the collection mgcd-pack rewrites after every complete
    frame, so a run still going or killed is read up to its last complete frame) and each frame
    it lists. Needs VTK's Python bindings (Debian: python3-vtk9). Raises FileNotFoundError when
    the collection or a frame is missing, ValueError when a file cannot be parsed.
    """
    folder = Path(run_folder)
    pvd = folder / name
    if not pvd.is_file():
        raise FileNotFoundError(f"'{pvd}': no series collection (is this an mgcd-pack run folder?)")
    try:
        root = ET.parse(pvd).getroot()
    except ET.ParseError as e:
        raise ValueError(f"'{pvd}': {e}") from None
    entries = []
    for ds in root.iter("DataSet"):
        if "timestep" not in ds.attrib or "file" not in ds.attrib:
            raise ValueError(f"'{pvd}': a DataSet without timestep or file")
        entries.append((float(ds.attrib["timestep"]), ds.attrib["file"]))
    entries.sort(key=lambda e: e[0])
    frames = []
    for time, rel in entries:
        f = folder / rel
        if not f.is_file():
            raise FileNotFoundError(f"'{f}': listed in '{pvd}' but missing")
        positions, arrays, step = _read_vtu(f)
        frames.append(Frame(time=time, step=step, file=f, positions=positions, arrays=arrays))
    return frames

"""mgcd: multigrid contact detection and threaded DEM packings, from Python.

Contact detection on NumPy arrays::

    import numpy as np, mgcd
    pairs = mgcd.detect(boxes)                      # (N, 6) float64 -> (P, 2) int64
    contacts = mgcd.detect_spheres(centers, radii)  # touching spheres, exact test

Packings::

    sim = mgcd.Simulation(mgcd.Scenario.load("bed.toml"))
    sim.run_to_end()
    print(sim.packing_density()["value"], sim.state_hash)

Frames of an mgcd-pack run: ``mgcd.read_series("runs/default")``.
"""

from ._mgcd import (
    Detector,
    Scenario,
    Simulation,
    SimulationError,
    __version__,
    detect,
    detect_spheres,
    hardware_threads,
)
from .series import Frame, read_series

__all__ = [
    "Detector",
    "Frame",
    "Scenario",
    "Simulation",
    "SimulationError",
    "__version__",
    "detect",
    "detect_spheres",
    "hardware_threads",
    "read_series",
]

"""Type stubs of the extension module mgcd._mgcd (re-exported by the package mgcd)."""

import os
from collections.abc import Callable, Sequence
from typing import Any, TypedDict, overload

import numpy as np
import numpy.typing as npt

__version__: str

ArrayLike = npt.ArrayLike
DomainLike = Sequence[float] | Sequence[Sequence[float]] | npt.NDArray[np.float64]
Pairs = npt.NDArray[np.int64]
Shifts = npt.NDArray[np.int8]

def hardware_threads() -> int:
    """Hardware threads of this machine."""

def detect(
    boxes: ArrayLike,
    domain: DomainLike | None = None,
    periodic: str = "",
    method: str = "mgcd-single-insert",
    threads: int | None = None,
) -> Pairs | tuple[Pairs, Shifts]:
    """Every pair of overlapping boxes (closed: touching boxes overlap).

    boxes: (N, 6) rows xmin, ymin, zmin, xmax, ymax, zmax; a C-contiguous float64 array is read
    in place, other real dtypes and layouts are converted once, anything else is a ValueError.
    domain: six numbers or (lo, hi); default the boxes' bounding box, all axes open.
    periodic: periodic axes, e.g. "xy" (needs domain).
    method: "mgcd-single-insert" (default), "mgcd", "nbs", "boxing" or "brute": same pairs.
    threads: threads for this call (default all cores); the result does not depend on it.

    Returns (P, 2) int64 pairs (i < j, sorted by i then j, each once), a new array owning its
    memory; with periodic axes a tuple (pairs, shifts), shifts (P, 3) int8: box j moved by
    shifts * period overlaps box i. ValueError for bad boxes (naming the index) and arguments.
    """

def detect_spheres(
    centers: ArrayLike,
    radii: ArrayLike,
    domain: DomainLike | None = None,
    periodic: str = "",
    method: str = "mgcd-single-insert",
    threads: int | None = None,
) -> Pairs | tuple[Pairs, Shifts]:
    """Every pair of touching spheres, |x_i - x_j| <= r_i + r_j (minimum image if periodic).

    centers (N, 3), radii (N,): read in place when C-contiguous float64. The broad phase runs on
    the spheres' bounding cubes, then the exact sphere-sphere test. Result as detect().
    """

class LevelStats(TypedDict):
    cell_size: float
    cell_edge: tuple[float, float, float]
    native: int
    target: int
    native_cells: int
    target_cells: int
    entries: int
    pairs: int

class DetectStats(TypedDict):
    method: str
    n: int
    pairs: int
    candidates: int
    peak_bytes: int
    seconds: dict[str, float]
    levels: list[LevelStats]

class Detector:
    """A reusable contact detector: warm calls allocate nothing but the returned arrays.

    Calls on one Detector are serialised; the GIL is released while it runs, so separate
    Detector objects in separate Python threads run at the same time.
    """

    def __init__(
        self,
        method: str = "mgcd-single-insert",
        *,
        storage: str = "sorted",
        level_ratio: float | None = None,
        levels: Sequence[float] | None = None,
        concurrent_levels: bool = False,
    ) -> None: ...
    def detect(
        self,
        boxes: ArrayLike,
        domain: DomainLike | None = None,
        periodic: str = "",
        threads: int | None = None,
    ) -> Pairs | tuple[Pairs, Shifts]:
        """As mgcd.detect, on this detector's reused buffers."""
    def detect_spheres(
        self,
        centers: ArrayLike,
        radii: ArrayLike,
        domain: DomainLike | None = None,
        periodic: str = "",
        threads: int | None = None,
    ) -> Pairs | tuple[Pairs, Shifts]:
        """As mgcd.detect_spheres, on this detector's reused buffers."""
    @property
    def method(self) -> str:
        """The method's name."""
    @property
    def stats(self) -> DetectStats:
        """Statistics of the last call."""
    @property
    def last_input_address(self) -> int:
        """Address of the coordinates the last call read (boxes.ctypes.data when read in place)."""

class Scenario:
    """A packing scenario, parsed and checked once (README "Scenario files")."""

    @staticmethod
    def load(path: str | os.PathLike[str]) -> Scenario:
        """Reads and checks a scenario TOML file (FileNotFoundError, ValueError)."""
    @staticmethod
    def from_toml(text: str, source: str = "<text>", base_dir: str | os.PathLike[str] = ".") -> Scenario:
        """Parses scenario TOML text."""
    @staticmethod
    def from_dict(d: dict[str, Any], base_dir: str | os.PathLike[str] = ".") -> Scenario:
        """A scenario from a dict with the TOML's keys (ints for integer keys)."""
    @property
    def source(self) -> str: ...
    @property
    def hash(self) -> str:
        """The physics hash '0x…' (summary.json scenario_hash)."""
    @property
    def canonical(self) -> str: ...
    @property
    def seed(self) -> int: ...
    @property
    def threads(self) -> int: ...
    @property
    def dt(self) -> float: ...
    @property
    def growing_steps(self) -> int: ...
    @property
    def total_steps(self) -> int: ...
    @property
    def below_top(self) -> float: ...
    @property
    def output_folder(self) -> str: ...

class SimulationError(RuntimeError):
    """The run blew up; the message names the step and the particle."""

class StepInfo(TypedDict):
    step: int
    time: float
    stage: str
    kinetic_energy: float
    kinetic_translational: float
    kinetic_rotational: float
    elastic_energy: float
    contacts: int
    wall_contacts: int
    listed_pairs: int
    max_overlap: float
    max_overlap_ratio: float
    max_speed: float
    rebuilt: bool

class PackingDensity(TypedDict):
    value: float
    top: float
    plane: float
    below_top: float
    highest_top: float
    airborne: int

class Contacts(TypedDict):
    i: npt.NDArray[np.int64]
    j: npt.NDArray[np.int64]
    shift: npt.NDArray[np.int8]
    overlap: npt.NDArray[np.float64]
    normal_force: npt.NDArray[np.float64]

Progress = Callable[[dict[str, Any]], object]

class Simulation:
    """A DEM packing run of a Scenario, exactly as mgcd-pack runs it.

    The array properties are read-only views of the simulation's memory, valid until the next
    step (a step may renumber or reallocate): copy them to keep them. Row k is slot k; ids[k]
    names the particle there.
    """

    def __init__(self, scenario: Scenario, threads: int | None = None) -> None: ...
    @staticmethod
    def resume(scenario: Scenario, checkpoint: str | os.PathLike[str], threads: int | None = None) -> Simulation:
        """Continues a run from its checkpoint, bitwise as if it had never stopped."""
    def step(self) -> str:
        """One step; returns 'running', 'step limit' or 'settled' (SimulationError on a blow-up)."""
    def run(self, steps: int, progress: Progress | None = None, progress_every: int = 1000) -> str:
        """Up to `steps` steps. Ctrl-C: KeyboardInterrupt between steps, state intact."""
    def run_to_end(self, progress: Progress | None = None, progress_every: int = 1000) -> str:
        """Steps until total_steps, the settled criterion or an error."""
    def save_checkpoint(self, path: str | os.PathLike[str], overwrite: bool = False) -> None:
        """Writes the state in mgcd-pack's checkpoint format (atomically)."""
    @property
    def positions(self) -> npt.NDArray[np.float64]: ...
    @property
    def velocities(self) -> npt.NDArray[np.float64]: ...
    @property
    def angular_velocities(self) -> npt.NDArray[np.float64]: ...
    @property
    def forces(self) -> npt.NDArray[np.float64]: ...
    @property
    def torques(self) -> npt.NDArray[np.float64]: ...
    @property
    def radii(self) -> npt.NDArray[np.float64]: ...
    @property
    def target_radii(self) -> npt.NDArray[np.float64]: ...
    @property
    def ids(self) -> npt.NDArray[np.uint64]: ...
    @property
    def species(self) -> npt.NDArray[np.uint32]: ...
    def contacts(self) -> Contacts:
        """Touching contacts: i, j (j = -1: the floor), shift, overlap, normal_force."""
    def coordination(self) -> npt.NDArray[np.uint32]:
        """Contacts per particle (pairs, plus 1 when touching the floor)."""
    def packing_density(self, below_top: float | None = None) -> PackingDensity:
        """Eq. 17 under the bed's top, as summary.json's packing_density."""
    def density_profile(self, dz: float | None = None) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
        """phi(z) as (z_lo, phi) from the floor to the bed's top."""
    @property
    def state_hash(self) -> str:
        """'0x…': mgcd-pack's summary.json state_hash."""
    @property
    def step_count(self) -> int: ...
    @property
    def time(self) -> float: ...
    @property
    def stage(self) -> str: ...
    @property
    def status(self) -> str: ...
    @property
    def box(self) -> tuple[float, float, float]: ...
    @property
    def last_step(self) -> StepInfo: ...
    @property
    def rebuilds(self) -> int: ...
    @property
    def warnings(self) -> list[str]: ...
    @property
    def scenario(self) -> Scenario: ...
    def __len__(self) -> int: ...

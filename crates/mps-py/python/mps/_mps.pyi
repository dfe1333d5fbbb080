"""Type stubs of the compiled module `mps._mps` (the Rust core's adapter)."""

from os import PathLike
from pathlib import Path
from typing import Any, Callable, Dict, List, Literal, Optional, Tuple, Union, final

import numpy as np
import numpy.typing as npt

__all__ = ["Case", "CaseError", "EllipticalDrop", "MpsError", "Operators", "RunError", "Simulation", "StillWater", "__version__", "elliptical_drop_exact", "frame_forces", "frame_gauges", "frame_measures", "frame_pressure_at", "martin_moyce_errors", "option_set", "option_set_summary", "option_sets", "read_frame", "read_pvd", "sensor_measures", "spheric_gauge_error"]

__version__: str

class MpsError(Exception):
    """Root of the errors of the mps package."""

class CaseError(MpsError):
    """A case that cannot be read or accepted."""

    key: str
    value: str
    reason: str

class RunError(MpsError):
    """A run that had to stop."""

    step: int
    time: float
    reason: str

@final
class Case:
    """A validated case."""

    @staticmethod
    def from_toml(path: Union[str, PathLike[str]]) -> Case: ...
    @staticmethod
    def from_toml_str(text: str, name: str = "case", folder: Union[str, PathLike[str]] = ".") -> Case: ...
    def replace(self, overrides: Dict[str, Any]) -> Case: ...
    @property
    def name(self) -> str: ...
    @property
    def dimension(self) -> int: ...
    @property
    def spacing(self) -> float: ...
    @property
    def end_time(self) -> float: ...
    @property
    def output_folder(self) -> str: ...
    @property
    def toml(self) -> str: ...
    @property
    def option_set(self) -> Optional[str]: ...
    @property
    def warnings(self) -> List[str]: ...
    @property
    def probes(self) -> List[Dict[str, Any]]: ...
    @property
    def gauges(self) -> List[Dict[str, Any]]: ...
    @property
    def forces(self) -> List[Dict[str, Any]]: ...
    @property
    def particle_counts(self) -> Dict[str, int]: ...
    @property
    def resolved_tables(self) -> str: ...
    @property
    def parameters(self) -> Dict[str, Any]: ...

@final
class Simulation:
    """A running simulation on its own thread pool."""

    def __new__(cls, case: Case, threads: Optional[int] = None) -> Simulation: ...
    @staticmethod
    def load_checkpoint(
        case: Case, path: Union[str, PathLike[str]], threads: Optional[int] = None
    ) -> Simulation: ...
    def save_checkpoint(self, path: Union[str, PathLike[str]]) -> None: ...
    def step(self) -> Dict[str, Any]: ...
    def run(
        self,
        until: Optional[float] = None,
        steps: Optional[int] = None,
        every: int = 1,
        callback: Optional[Callable[[int, float], Any]] = None,
        output: bool = False,
        progress: Optional[bool] = None,
        keep_going: bool = False,
        overwrite: bool = False,
        restart: bool = False,
    ) -> Literal["finished", "limit", "interrupted"]: ...
    @property
    def time(self) -> float: ...
    @property
    def step_count(self) -> int: ...
    @property
    def finished(self) -> bool: ...
    @property
    def case(self) -> Case: ...
    @property
    def last_step(self) -> Optional[Dict[str, Any]]: ...
    @property
    def statistics(self) -> Dict[str, Any]: ...
    @property
    def positions(self) -> npt.NDArray[np.float64]: ...
    @positions.setter
    def positions(self, value: npt.NDArray[np.float64]) -> None: ...
    @property
    def velocities(self) -> npt.NDArray[np.float64]: ...
    @velocities.setter
    def velocities(self, value: npt.NDArray[np.float64]) -> None: ...
    def measures(self) -> Dict[str, float]: ...
    def probes(self) -> Dict[str, float]: ...
    def gauges(self) -> Dict[str, float]: ...
    def forces(self) -> Dict[str, npt.NDArray[np.float64]]: ...
    def pressure_at(self, points: npt.ArrayLike) -> npt.NDArray[np.float64]: ...
    @property
    def pressure(self) -> npt.NDArray[np.float64]: ...
    @property
    def number_density(self) -> npt.NDArray[np.float64]: ...
    @property
    def kind(self) -> npt.NDArray[np.int8]: ...
    @property
    def surface(self) -> npt.NDArray[np.bool_]: ...
    @property
    def id(self) -> npt.NDArray[np.uint32]: ...

@final
class Operators:
    """The MPS operators on a point set."""

    def __new__(
        cls,
        points: npt.NDArray[np.float64],
        spacing: float,
        radius: float = 2.1,
        weight: Union[str, Dict[str, Any], None] = None,
    ) -> Operators: ...
    def __len__(self) -> int: ...
    @property
    def n0(self) -> float: ...
    @property
    def lam(self) -> float: ...
    def neighbours(self, i: int) -> npt.NDArray[np.uint32]: ...
    def number_density(self) -> npt.NDArray[np.float64]: ...
    def gradient(self, field: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]: ...
    def divergence(self, field: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]: ...
    def laplacian(self, field: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]: ...

@final
class EllipticalDrop:
    """A run of Monaghan's elliptical drop against the exact one."""

    PRESSURE_FROM_FRACTION: float
    def __new__(
        cls,
        positions: npt.NDArray[np.float64],
        *,
        spacing: float,
        strain_rate: float,
        density: float,
        pressure_from: float = 0.0,
    ) -> EllipticalDrop: ...
    @property
    def radius(self) -> float: ...
    def exact(self, t: float) -> Dict[str, float]: ...
    def add(
        self,
        t: float,
        positions: npt.NDArray[np.float64],
        pressure: npt.NDArray[np.float64],
    ) -> Dict[str, Any]: ...
    def figures(self) -> Optional[Dict[str, Any]]: ...

@final
class StillWater:
    """A still-water run of a case, measured as the validation matrix scores it."""

    def __new__(cls, case: Case, *, settled: float = 1.0) -> StillWater: ...
    def add(
        self,
        t: float,
        positions: npt.NDArray[np.float64],
        velocities: npt.NDArray[np.float64],
        pressure: npt.NDArray[np.float64],
        number_density: npt.NDArray[np.float64],
        surface: npt.NDArray[np.bool_],
    ) -> None: ...
    def figures(self) -> Optional[Dict[str, float]]: ...

def elliptical_drop_exact(radius: float, strain_rate: float, t: float, *, density: float) -> Dict[str, float]: ...
def read_pvd(path: Union[str, PathLike[str]]) -> List[Tuple[float, Path]]: ...
def read_frame(path: Union[str, PathLike[str]]) -> Dict[str, npt.NDArray[np.float64]]: ...
def frame_forces(
    case: Case,
    positions: npt.NDArray[np.float64],
    kind: npt.NDArray[np.int8],
    pressure: npt.NDArray[np.float64],
) -> Dict[str, npt.NDArray[np.float64]]: ...
def frame_gauges(case: Case, positions: npt.NDArray[np.float64], kind: npt.NDArray[np.int8]) -> List[float]: ...
def frame_pressure_at(
    case: Case,
    positions: npt.NDArray[np.float64],
    kind: npt.NDArray[np.int8],
    pressure: npt.NDArray[np.float64],
    points: npt.NDArray[np.float64],
) -> npt.NDArray[np.float64]: ...
def frame_measures(
    case: Case,
    positions: npt.NDArray[np.float64],
    velocities: npt.NDArray[np.float64],
    kind: npt.NDArray[np.int8],
    pressure: npt.NDArray[np.float64],
    number_density: npt.NDArray[np.float64],
    surface: npt.NDArray[np.bool_],
) -> Dict[str, float]: ...
def sensor_measures(
    times: npt.NDArray[np.float64],
    pressure: npt.NDArray[np.float64],
    *,
    height: float,
    density: float,
    gravity: float,
) -> Dict[str, Any]: ...
def martin_moyce_errors(
    times: npt.NDArray[np.float64],
    front: npt.NDArray[np.float64],
    column_height: npt.NDArray[np.float64],
    *,
    gravity: float,
    front_reference: npt.NDArray[np.float64],
    height_reference: npt.NDArray[np.float64],
    width: Optional[float] = None,
) -> Dict[str, float]: ...
def spheric_gauge_error(
    times: npt.NDArray[np.float64],
    heights: npt.NDArray[np.float64],
    reference: npt.NDArray[np.float64],
    *,
    end: Optional[float] = None,
) -> float: ...
def option_sets() -> List[str]: ...
def option_set(name: str) -> Dict[str, Any]: ...
def option_set_summary(name: str) -> str: ...

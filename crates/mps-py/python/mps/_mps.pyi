"""Type stubs of the compiled module `mps._mps` (the Rust core's adapter)."""

from os import PathLike
from pathlib import Path
from typing import Any, Callable, Dict, List, Literal, Optional, Tuple, Union, final

import numpy as np
import numpy.typing as npt

__all__ = ["Case", "CaseError", "MpsError", "Operators", "RunError", "Simulation", "__version__", "frame_measures", "read_frame", "read_pvd", "sensor_measures"]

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

def read_pvd(path: Union[str, PathLike[str]]) -> List[Tuple[float, Path]]: ...
def read_frame(path: Union[str, PathLike[str]]) -> Dict[str, npt.NDArray[np.float64]]: ...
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

"""Reading a run's output folder into numpy: the `.pvd` series and its `.vtu` frames, read by the
Rust core (`mps_core::io::read_vtu`), or the `.h5part` index and its HDF5 frames, read by h5py
(`pip install h5py`); either way the arrays are bitwise the values the run wrote."""

from __future__ import annotations

import os
import pathlib
from typing import Any, Dict, Iterator, List, Optional, Sequence, Tuple, Union, overload

import numpy as np
import numpy.typing as npt

from ._mps import Case, frame_forces, frame_gauges, frame_measures, frame_pressure_at, read_frame, read_pvd

__all__ = ["Frame", "Output", "read_output", "read_series_csv"]

#: The series file of each frame format.
_SERIES = {"vtu": ".pvd", "hdf5": ".h5part"}

#: Fields whose Float64 values are integer codes or flags, with the dtype a frame gives them.
_TYPED = {"kind": np.int8, "id": np.uint32, "surface": np.bool_}


class Frame:
    """One frame: its `time` [s], its file, and its arrays by name (`frame["pressure"]`).

    `position` and `velocity` are float64 (N, D): the 3 components written, cut to 2 for a 2D run
    (all z = 0); `kind` is int8 (0 fluid, 2 wall, 3 dummy, −1 ghost), `id` uint32, `surface` bool,
    other fields float64 (N,)."""

    def __init__(self, time: float, path: pathlib.Path, dimension: Optional[int] = None) -> None:
        self.time = time
        self.path = path
        arrays: Dict[str, npt.NDArray[Any]] = _read_h5(path) if path.suffix == ".h5" else dict(read_frame(path))
        positions = arrays["position"]
        self.dimension = dimension or (2 if not np.any(positions[:, 2]) else 3)
        for name, values in arrays.items():
            if values.ndim == 2:
                arrays[name] = np.ascontiguousarray(values[:, : self.dimension])
            elif name in _TYPED:
                arrays[name] = values.astype(_TYPED[name])
        self.arrays = arrays

    def __getitem__(self, name: str) -> npt.NDArray[Any]:
        return self.arrays[name]

    def __contains__(self, name: str) -> bool:
        return name in self.arrays

    @property
    def positions(self) -> npt.NDArray[np.float64]:
        return self.arrays["position"]

    def measures(self, case: Case) -> Dict[str, float]:
        """The core's flow measures of this frame of a run of `case`, as `Simulation.measures()`
        gives them (the frame needs the velocity, kind, pressure, number_density and surface
        fields)."""
        return dict(
            frame_measures(
                case,
                self.positions,
                self.arrays["velocity"],
                self.arrays["kind"],
                self.arrays["pressure"],
                self.arrays["number_density"],
                self.arrays["surface"],
            )
        )

    def pressure_at(self, points: npt.ArrayLike, case: Case) -> npt.NDArray[np.float64]:
        """What a pressure probe at each of `points` ((M, D), an array or nested lists) reads in
        this frame of a run of `case` [Pa], float64 (M,), as `Simulation.pressure_at` does (the
        frame needs the kind and pressure fields)."""
        at = np.ascontiguousarray(points, dtype=np.float64)
        return frame_pressure_at(case, self.positions, self.arrays["kind"], self.arrays["pressure"], at)

    def probes(self, case: Case) -> Dict[str, float]:
        """What the pressure probes of `case` read in this frame [Pa], by name, as
        `Simulation.probes()` does."""
        points = np.array([p["point"] for p in case.probes], dtype=np.float64).reshape(-1, self.dimension)
        return {p["name"]: float(v) for p, v in zip(case.probes, self.pressure_at(points, case))}

    def gauges(self, case: Case) -> Dict[str, float]:
        """What the wave gauges of `case` read in this frame [m], by name, as `Simulation.gauges()`
        does (the frame needs the kind field)."""
        values = frame_gauges(case, self.positions, self.arrays["kind"])
        return {g["name"]: v for g, v in zip(case.gauges, values)}

    def forces(self, case: Case) -> Dict[str, npt.NDArray[np.float64]]:
        """What the force probes of `case` read in this frame [N; N per metre of depth in 2D], by
        name, each float64 (D,), as `Simulation.forces()` does (the frame needs the kind and
        pressure fields)."""
        return dict(frame_forces(case, self.positions, self.arrays["kind"], self.arrays["pressure"]))

    def __repr__(self) -> str:
        return f"Frame(time={self.time}, path={str(self.path)!r}, arrays={sorted(self.arrays)})"


def _h5py() -> Any:
    try:
        import h5py  # type: ignore[import-untyped,unused-ignore]
    except ImportError as e:
        raise ImportError("reading HDF5 output needs h5py: pip install h5py") from e
    return h5py


def _read_h5(path: pathlib.Path) -> Dict[str, npt.NDArray[Any]]:
    """The arrays of an HDF5 frame file (its one `Step#k` group), named and shaped as a VTU frame's:
    `position` (N, 3) from `x`, `y`, `z`, `velocity` (N, 3) from `velocity_0..2`, all float64."""
    with _h5py().File(path, "r") as f:
        (group,) = f.values()
        data = {name: group[name][()] for name in group}
    arrays = {"position": np.stack([data.pop(a) for a in "xyz"], axis=1)}
    if "velocity_0" in data:
        arrays["velocity"] = np.stack([data.pop(f"velocity_{d}") for d in range(3)], axis=1)
    arrays.update((name, values.astype(np.float64)) for name, values in data.items())
    return arrays


def _read_h5part(series: pathlib.Path) -> List[Tuple[float, pathlib.Path]]:
    """The frames an `.h5part` index lists: `(time, frame file)` in step order."""
    with _h5py().File(series, "r") as f:
        steps = sorted(f, key=lambda name: int(name.split("#")[1]))
        frames = []
        for name in steps:
            link = f.get(name, getlink=True)
            frames.append((float(f[name].attrs["TimeValue"][0]), series.parent / link.filename))
    return frames


class Output(Sequence[Frame]):
    """The frames of a run's series (`.pvd` or `.h5part`), read when indexed."""

    def __init__(self, series: pathlib.Path) -> None:
        self.series = series
        self.frames: List[Tuple[float, pathlib.Path]]
        if series.suffix == ".h5part":
            self.frames = _read_h5part(series)
        else:
            self.frames = [(t, pathlib.Path(p)) for t, p in read_pvd(series)]
        self._dimension: Optional[int] = None

    @property
    def times(self) -> npt.NDArray[np.float64]:
        return np.array([t for t, _ in self.frames])

    def __len__(self) -> int:
        return len(self.frames)

    @overload
    def __getitem__(self, index: int) -> Frame: ...
    @overload
    def __getitem__(self, index: slice) -> List[Frame]: ...
    def __getitem__(self, index: Union[int, slice]) -> Union[Frame, List[Frame]]:
        if isinstance(index, slice):
            return [self[i] for i in range(*index.indices(len(self)))]
        time, path = self.frames[index]
        frame = Frame(time, path, self._dimension)
        self._dimension = frame.dimension
        return frame

    def __iter__(self) -> Iterator[Frame]:
        return (self[i] for i in range(len(self)))

    def at(self, time: float) -> Frame:
        """The first frame at or after `time` [s] (the last one if none)."""
        later = [i for i, (t, _) in enumerate(self.frames) if t >= time - 1e-12]
        return self[later[0] if later else len(self) - 1]


def read_output(
    folder: Union[str, os.PathLike[str]], name: Optional[str] = None, format: Optional[str] = None
) -> Output:
    """The run in `folder`: its `<name>.pvd` (format `"vtu"`) or `<name>.h5part` (format `"hdf5"`)
    series. `name` may be left out when the folder holds one run; `format` when it holds one
    series of that run (VTU is read when both are there)."""
    folder = pathlib.Path(folder)
    if format is not None and format not in _SERIES:
        raise ValueError(f"format = {format!r}: expected one of {sorted(_SERIES)}")
    if not folder.is_dir():
        if folder.exists():
            raise NotADirectoryError(f"{folder}: is a file, not a run's output folder")
        raise FileNotFoundError(f"{folder}: no such folder")
    formats = [format] if format else list(_SERIES)
    if name is None:
        patterns = [f"*{_SERIES[f]}" for f in formats]
        names = sorted({s.stem for p in patterns for s in folder.glob(p)})
        if not names:
            raise FileNotFoundError(f"{folder}: holds no run's series ({' or '.join(patterns)})")
        if len(names) > 1:
            raise FileNotFoundError(f"{folder}: holds the series of several runs {names}; pass name= to choose one")
        name = names[0]
    candidates = [folder / f"{name}{_SERIES[f]}" for f in formats]
    for series in candidates:
        if series.exists():
            return Output(series)
    raise FileNotFoundError(f"{folder}: no series {[c.name for c in candidates]}")


def read_series_csv(path: Union[str, os.PathLike[str]]) -> Dict[str, npt.NDArray[np.float64]]:
    """A run's CSV series (`<name>_pressure.csv`, `_gauges.csv`, `_diagnostics.csv`): its columns by
    header name as float64 arrays (`NaN` where a probe had no particle in range), the `#` lines
    that describe them skipped."""
    path = pathlib.Path(path)
    with open(path, encoding="utf-8") as f:
        lines = [line for line in f if not line.startswith("#") and line.strip()]
    if not lines:
        raise ValueError(f"{path}: no header row")
    names = [n.strip() for n in lines[0].split(",")]
    values = np.loadtxt(lines[1:], delimiter=",", dtype=np.float64, ndmin=2).reshape(-1, len(names))
    return {n: np.ascontiguousarray(values[:, k]) for k, n in enumerate(names)}

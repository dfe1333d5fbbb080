"""The MPS (Moving Particle Semi-implicit) particle method from Python.

A thin layer over the Rust core (`mps-core`): every formula, default and check lives there.

>>> import mps
>>> case = mps.Case.from_toml("cases/dam_break_2d_book.toml")
>>> sim = mps.Simulation(case, threads=1)
>>> sim.run(steps=20)

`mps.read_output(folder)` reads a run's frames, `mps.Operators` applies the MPS operators to any
point set; `mps.sensor_measures` (a pressure probe's series), `mps.martin_moyce_errors` (a
front and column-height series), `mps.spheric_gauge_error` (a wave gauge's series against
SPHERIC Test 2), `mps.EllipticalDrop` (a run of Monaghan's drop) and
`mps.StillWater` (a tank of water at rest) measure as the validation does; `mps.plot` (matplotlib, `pip install mps-py[plot]`) draws snapshots.
"""

from ._mps import (
    Case,
    CaseError,
    EllipticalDrop,
    MpsError,
    Operators,
    RunError,
    Simulation,
    StillWater,
    __version__,
    elliptical_drop_exact,
    martin_moyce_errors,
    option_set,
    option_set_summary,
    option_sets,
    sensor_measures,
    spheric_gauge_error,
)
from .output import Frame, Output, read_output, read_series_csv

__all__ = [
    "Case",
    "CaseError",
    "EllipticalDrop",
    "Frame",
    "MpsError",
    "Operators",
    "Output",
    "RunError",
    "Simulation",
    "StillWater",
    "__version__",
    "elliptical_drop_exact",
    "martin_moyce_errors",
    "option_set",
    "option_set_summary",
    "option_sets",
    "read_output",
    "read_series_csv",
    "sensor_measures",
    "spheric_gauge_error",
]

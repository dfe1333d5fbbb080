"""The MPS (Moving Particle Semi-implicit) particle method from Python.

A thin layer over the Rust core (`mps-core`): every formula, default and check lives there.

>>> import mps
>>> case = mps.Case.from_toml("cases/dam_break_2d_book.toml")
>>> sim = mps.Simulation(case, threads=1)
>>> sim.run(steps=20)
"""

from ._mps import (
    Case,
    CaseError,
    MpsError,
    RunError,
    Simulation,
    __version__,
)

__all__ = ["Case", "CaseError", "MpsError", "RunError", "Simulation", "__version__"]

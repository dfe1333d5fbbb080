"""A parameter study from Python: the thesis dam break with the pressure equation's
compressibility swept, each run to 0.3 s, tabulating the front, the density error and the cost.

    python examples/parameter_study.py            # needs mps-py (numpy)

Each variant is `case.replace({...})` of the shipped case, validated by the core as a case file
is; a bad key or value raises `mps.CaseError` naming it.
"""

import pathlib
import time

import mps

ROOT = pathlib.Path(__file__).resolve().parents[1]
base = mps.Case.from_toml(ROOT / "cases" / "dam_break_2d.toml").replace({"time.end": 0.3})

print("| compressibility [1/Pa] | front at 0.3 s [m] | density error mean / max | CG iterations per step | wall [s] |")
print("|---|---|---|---|---|")
for alpha in (0.0, 1e-7, 5e-7, 2e-6):
    case = base.replace({"scheme.compressibility": alpha})
    sim = mps.Simulation(case)
    clock = time.perf_counter()
    sim.run()
    wall = time.perf_counter() - clock
    m = sim.measures()
    print(
        f"| {alpha:g} | {m['front']:.4f} | {m['density_error_mean']:.4f} / {m['density_error_max']:.4f} "
        f"| {sim.statistics['mean_iterations']:.1f} | {wall:.2f} |"
    )

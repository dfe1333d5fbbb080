"""Still water from Python: the shipped 2D tank (water 0.2 m deep, the default scheme) run from its
lattice, measured every step as the validation matrix measures it (`mps.StillWater`), and the
figures printed against the still-water targets.

    python examples/still_water.py [END]      # needs mps-py (numpy); END [s], default the case's 4 s

The water settles in about 1 s, so the time series start there (`settled=1.0`); the matrix runs
the same tank for 10 s (`docs/validation.md` §5, §7).
"""

import pathlib
import sys

import mps

ROOT = pathlib.Path(__file__).resolve().parents[1]
case = mps.Case.from_toml(ROOT / "cases" / "hydrostatic_2d.toml")
if len(sys.argv) > 1:
    case = case.replace({"time.end": float(sys.argv[1])})
settled = min(1.0, 0.5 * case.end_time)
sim = mps.Simulation(case)
still = mps.StillWater(case, settled=settled)
while not sim.finished:
    sim.step()
    still.add(sim.time, sim.positions, sim.velocities, sim.pressure, sim.number_density, sim.surface)
f = still.figures()

print(f"still water, {case.end_time:g} s, measured from {settled:g} s")
print("| measure | value | target | met |")
print("|---|---|---|---|")
rows = [
    ("max speed [m/s]", f["speed"], f"< {f['speed_limit']:.4f}", f["speed"] < f["speed_limit"]),
    ("bottom-row mean − ρgh [%]", f["bottom_error"], "within ±1", abs(f["bottom_error"]) <= 1.0),
    ("its noise over time [% of ρgh]", f["bottom_noise"], "≤ 2", f["bottom_noise"] <= 2.0),
    ("surface drift, columns' mean [l0]", f["drift"], "within ±0.2", abs(f["drift"]) < 0.2),
]
for name, value, target, met in rows:
    print(f"| {name} | {value:+.4f} | {target} | {'yes' if met else 'no'} |")
print(f"spatial noise {f['spatial_noise']:.2f} % of ρgh; highest particle's drift {f['top_drift']:+.2f} l0; inner fluid's n*/n⁰ − 1 {f['density_error']:+.2f} %")

"""Still water from Python: a tank's states measured by the core's code of the validation matrix
(`mps.StillWater`), the same from a Python run as from the command line's frames, and as numpy
computes the definitions."""

import numpy as np
import pytest

import mps
from conftest import case_path

END, SETTLED, INTERVAL = 0.06, 0.02, 5  # 60 steps of 1 ms, every 5th measured


def figures_by_numpy(start, samples, spacing, rho_g, n0):
    """The figures of `StillWaterFigures`, computed here from the start (positions, kind) and
    the samples (t, positions, velocities, pressure, number_density, surface)."""
    x0, kind = start
    fluid = kind == 0
    y0 = x0[fluid, 1]
    bottom, top = y0.min(), y0.max()
    row = np.abs(y0 - bottom) < 0.01 * spacing
    rho_g_h = rho_g * (top + 0.5 * spacing - bottom)

    def surface(x):
        columns = {}
        for xi, yi in zip(np.round(x[fluid, 0] / spacing), x[fluid, 1]):
            columns[xi] = max(columns.get(xi, -np.inf), yi)
        return np.mean(list(columns.values()))

    speeds, means, scatter = [], [], []
    for t, x, v, p, _, s in samples:
        if t < SETTLED:
            continue
        speeds.append(np.linalg.norm(v[fluid], axis=1).max())
        means.append(p[fluid][row].mean())
        inner = fluid & ~s
        scatter.append(np.std(p[inner] - rho_g * (top + 0.5 * spacing - x[inner, 1])))
    _, x, _, _, n, s = samples[-1]
    return {
        "speed": max(speeds),
        "bottom_error": 100.0 * (np.mean(means) - rho_g_h) / rho_g_h,
        "bottom_noise": 100.0 * np.std(means) / rho_g_h,
        "spatial_noise": 100.0 * np.mean(scatter) / rho_g_h,
        "drift": (surface(x) - surface(x0)) / spacing,
        "top_drift": (x[fluid, 1].max() - y0.max()) / spacing,
        "density_error": 100.0 * np.mean(n[fluid & ~s] / n0 - 1.0),
    }


def state(t, arrays):
    positions, velocities, pressure, number_density, surface = arrays
    return (t, positions, velocities, pressure, number_density, surface)


def test_a_python_run_measures_as_its_command_line_frames_and_as_numpy(tmp_path, run_cli):
    case = mps.Case.from_toml(case_path("hydrostatic_2d.toml")).replace({"time.end": END})
    sim = mps.Simulation(case, threads=1)
    start = (sim.positions, sim.kind)
    still = mps.StillWater(case, settled=SETTLED)
    assert still.figures() is None
    samples = []
    while not sim.finished:
        sim.run(steps=INTERVAL)
        sample = state(sim.time, (sim.positions, sim.velocities, sim.pressure, sim.number_density, sim.surface))
        still.add(*sample)
        samples.append(sample)
    figures = still.figures()
    assert figures["speed_limit"] == pytest.approx(0.05 * np.sqrt(9.8 * 0.2))
    n0 = mps.Operators(np.zeros((1, 2)), spacing=case.spacing, radius=3.1).n0
    ours = figures_by_numpy(start, samples, case.spacing, 1000.0 * 9.8, n0)
    for key, value in ours.items():
        assert figures[key] == pytest.approx(value, rel=1e-9, abs=1e-12), key

    done = run_cli(str(case_path("hydrostatic_2d.toml")), "--threads", "1", "--output", str(tmp_path), "--set", f"time.end={END}", "--set", f"output.interval={INTERVAL}")
    assert done.returncode == 0, done.stderr
    frames = list(mps.read_output(tmp_path))
    cli = mps.StillWater(case, settled=SETTLED)
    for f in frames[1:]:
        cli.add(f.time, f.positions, f["velocity"], f["pressure"], f["number_density"], f["surface"])
    assert len(frames) == len(samples) + 1
    assert cli.figures() == figures


def test_bad_input_is_refused_naming_it():
    case = mps.Case.from_toml(case_path("hydrostatic_2d.toml"))
    sim = mps.Simulation(case, threads=1)
    n = len(sim.pressure)
    arrays = [sim.positions, sim.velocities, sim.pressure, sim.number_density, sim.surface]
    still = mps.StillWater(case)
    with pytest.raises(ValueError, match=r"positions: expected shape \(N, 2\), got"):
        still.add(0.0, np.zeros((n, 3)), *arrays[1:])
    with pytest.raises(ValueError, match=rf"pressure has {n - 1} values, the start {n} particles"):
        still.add(0.0, arrays[0], arrays[1], arrays[2][1:], arrays[3], arrays[4])
    fluid = int(np.flatnonzero(sim.kind == 0)[0])
    bad = arrays[2].copy()
    bad[fluid] = np.nan
    with pytest.raises(ValueError, match=rf"pressure\[{fluid}\] = NaN: the fluid's values must be finite"):
        still.add(0.0, arrays[0], arrays[1], bad, arrays[3], arrays[4])
    with pytest.raises(ValueError, match="time = inf"):
        still.add(np.inf, *arrays)
    with pytest.raises(ValueError, match="settled = NaN"):
        mps.StillWater(case, settled=float("nan"))

"""Analysis from Python: reading output folders, the operators on point sets, state setters, flow
measures and pictures."""

import pathlib
import subprocess
import sys

import numpy as np
import pytest

import mps
from conftest import ROOT, case_path
from test_mps import read_vtu


def lattice(dimension: int, k: int = 11, spacing: float = 0.01) -> np.ndarray:
    axes = np.meshgrid(*[np.arange(k, dtype=np.float64)] * dimension, indexing="ij")
    return np.column_stack([a.ravel() for a in axes]) * spacing


def test_reading_a_cli_output_folder_gives_the_arrays_the_cli_wrote(tmp_path, run_cli):
    done = run_cli(str(case_path("dam_break_2d.toml")), "--max-steps", "50", "--threads", "1", "--output", str(tmp_path))
    assert done.returncode == 0, done.stderr
    out = mps.read_output(tmp_path)
    assert len(out) == 4 and np.array_equal(out.times, [0.0, 0.02, 0.04, 0.05])
    for frame in out:
        written = read_vtu(frame.path)  # an independent reader of the same file (ElementTree)
        assert frame.dimension == 2
        assert np.array_equal(frame.positions, written["position"][:, :2])
        assert np.array_equal(frame["velocity"], written["velocity"][:, :2])
        for name in ("pressure", "number_density"):
            assert np.array_equal(frame[name], written[name]), name
        assert frame["kind"].dtype == np.int8 and np.array_equal(frame["kind"], written["kind"])
        assert frame["id"].dtype == np.uint32 and frame["surface"].dtype == np.bool_
    assert out.at(0.03).time == 0.04
    with pytest.raises(OSError):
        mps.read_output(tmp_path, name="missing")
    with pytest.raises(FileNotFoundError, match="no such folder"):
        mps.read_output(tmp_path / "nowhere")
    with pytest.raises(NotADirectoryError, match="is a file"):
        mps.read_output(out[0].path)
    (tmp_path / "empty").mkdir()
    with pytest.raises(FileNotFoundError, match="holds no run's series"):
        mps.read_output(tmp_path / "empty")
    (tmp_path / "other.pvd").write_text((tmp_path / "dam_break_2d.pvd").read_text())
    with pytest.raises(FileNotFoundError, match=r"several runs \['dam_break_2d', 'other'\]; pass name="):
        mps.read_output(tmp_path)
    assert len(mps.read_output(tmp_path, name="other")) == 4


@pytest.mark.parametrize("dimension", [2, 3])
def test_operators_are_exact_on_a_lattice(dimension):
    k = 11 if dimension == 2 else 9
    points = lattice(dimension, k)
    centre = int(np.argmin(np.linalg.norm(points - points.mean(axis=0), axis=1)))
    ops = mps.Operators(points, 0.01, radius=3.1)
    assert len(ops) == len(points)
    assert ops.number_density()[centre] == pytest.approx(ops.n0, rel=1e-13)
    slope = np.arange(1.0, dimension + 1.0)
    assert np.allclose(ops.gradient(points @ slope)[centre], slope, rtol=0, atol=1e-10)
    assert ops.laplacian((points**2).sum(axis=1))[centre] == pytest.approx(2 * dimension, rel=1e-12)
    assert ops.divergence(points)[centre] == pytest.approx(dimension, rel=1e-12)
    assert ops.laplacian(np.ones(len(points)))[centre] == 0.0


def test_operators_agree_with_their_formulas_on_random_points():
    rng = np.random.default_rng(7)
    points = rng.uniform(0.0, 0.1, size=(300, 2))
    l0, re = 0.01, 2.1 * 0.01
    ops = mps.Operators(points, l0, radius=2.1)
    d = np.linalg.norm(points[:, None, :] - points[None, :, :], axis=2)
    np.fill_diagonal(d, np.inf)
    inside = d < re
    w = np.where(inside, re / np.where(inside, d, 1.0) - 1.0, 0.0)
    assert np.allclose(ops.number_density(), w.sum(axis=1), rtol=1e-12, atol=0)
    for i in (0, 17, 299):
        assert list(ops.neighbours(i)) == list(np.flatnonzero(inside[i]))
    field = np.sin(30 * points[:, 0]) + points[:, 1]
    r = points[None, :, :] - points[:, None, :]
    d2 = np.where(inside, d, 1.0) ** 2
    gradient = 2 / ops.n0 * ((field[None, :] - field[:, None]) / d2 * w)[:, :, None] * r
    assert np.allclose(ops.gradient(field), gradient.sum(axis=1), rtol=1e-10, atol=1e-9)
    laplacian = 2 * 2 / (ops.lam * ops.n0) * ((field[None, :] - field[:, None]) * w).sum(axis=1)
    assert np.allclose(ops.laplacian(field), laplacian, rtol=1e-10, atol=1e-6)
    bounded = mps.Operators(points, l0, weight={"kind": "bounded", "min_distance": 0.5})
    assert np.all(bounded.number_density() <= ops.number_density())
    with pytest.raises(ValueError):
        mps.Operators(points, l0, radius=1.0)
    with pytest.raises(ValueError):
        mps.Operators(points, l0, weight="triangular")
    with pytest.raises(ValueError):
        ops.gradient(np.ones(3))
    with pytest.raises(ValueError):
        ops.divergence(np.ones((300, 3)))
    with pytest.raises(ValueError):
        mps.Operators(np.ones((4, 4)), l0)


def test_operators_equal_the_rust_functions_bitwise_on_jittered_points():
    # tests/data/operators_random_2d.csv: the core's PointSet operators on these points, written by
    # crates/mps-cli/examples/operators_reference.rs and checked bitwise by the core's unit test.
    data = np.loadtxt(ROOT / "tests/data/operators_random_2d.csv", delimiter=",", skiprows=3)
    points, f, v = data[:, :2], data[:, 2], data[:, 3:5]
    ops = mps.Operators(np.ascontiguousarray(points), 0.01, radius=2.1)
    assert np.array_equal(ops.number_density(), data[:, 5])
    assert np.array_equal(ops.gradient(f), data[:, 6:8])
    assert np.array_equal(ops.divergence(np.ascontiguousarray(v)), data[:, 8])
    assert np.array_equal(ops.laplacian(f), data[:, 9])


def test_setting_positions_then_stepping_equals_building_from_them(tmp_path):
    case = mps.Case.from_toml(case_path("dam_break_2d.toml"))
    sim = mps.Simulation(case, threads=1)
    sim.run(steps=10)
    positions, velocities, kind = sim.positions, sim.velocities, sim.kind
    fluid = kind == 0
    positions[fluid] += 1e-4 * np.sin(np.arange(fluid.sum()))[:, None]
    velocities[fluid] *= 0.5
    sim.positions = positions
    sim.velocities = velocities
    assert np.array_equal(sim.positions, positions)
    sim.save_checkpoint(tmp_path / "set.mpsck")
    built = mps.Simulation.load_checkpoint(case, tmp_path / "set.mpsck", threads=2)
    sim.run(steps=20)
    built.run(steps=20)
    assert np.array_equal(sim.positions, built.positions) and np.array_equal(sim.pressure, built.pressure)
    with pytest.raises(ValueError, match=r"expected shape \(2162, 2\)"):
        sim.positions = positions[:10]
    with pytest.raises(TypeError):
        sim.velocities = velocities.astype(np.float32)
    moved = sim.positions
    moved[~fluid] += 0.01
    with pytest.raises(ValueError, match="fixed"):
        sim.positions = moved


def test_measures_are_the_cores():
    case = mps.Case.from_toml(case_path("dam_break_2d.toml"))
    sim = mps.Simulation(case, threads=1)
    start = sim.measures()
    # The column 0.25 m wide and 0.5 m high, measured from the wall face and floor to its edges.
    assert start["front"] == pytest.approx(0.25, abs=1e-12)
    assert start["column_height"] == pytest.approx(0.5, abs=1e-12)
    assert start["kinetic_energy"] == 0.0 and start["max_speed"] == 0.0
    assert start["floor_pressure_noise"] == 0.0  # no pressure before the first step
    # Before the first step nothing is flagged free surface and every pressure is 0: all the
    # fluid that fluid surrounds (a neighbour within 2.1 l0 in each open quadrant) is "at p = 0".
    assert start["enclosed_surface"] == 0.0 and start["enclosed_zero_pressure"] > 0.85
    sim.run(until=0.2)
    later = sim.measures()
    assert later["front"] > start["front"] and later["column_height"] < start["column_height"]
    assert later["mechanical_energy"] < start["mechanical_energy"]
    assert 0 < later["density_error_mean"] <= later["density_error_max"]
    # The bottom rows' particle-to-particle pressure noise: some, well under a tenth of ρgH₀.
    assert 0 < later["floor_pressure_noise"] < 0.1 * 1000 * 9.8 * 0.5
    # The β test flags the rows under the surface too; with the empty-space condition none of the
    # surrounded fluid is held at p = 0 before the impact.
    assert 0 < later["enclosed_surface"] < 0.1 and later["enclosed_zero_pressure"] == 0.0


def test_measures_of_a_frame_equal_those_of_the_simulation(tmp_path):
    case = mps.Case.from_toml(case_path("dam_break_2d.toml")).replace({"output.folder": str(tmp_path), "time.end": 0.1})
    sim = mps.Simulation(case, threads=1)
    sim.run(output=True)
    assert mps.read_output(tmp_path)[-1].measures(case) == sim.measures()


def test_snapshots_and_animations_are_pictures_of_the_flow(tmp_path):
    plot = pytest.importorskip("mps.plot")
    from PIL import Image

    case = mps.Case.from_toml(case_path("hydrostatic_2d.toml")).replace({"output.folder": str(tmp_path / "run"), "time.end": 0.05})
    sim = mps.Simulation(case, threads=1)
    sim.run(output=True)
    fig = plot.snapshot(sim, tmp_path / "p.png", size=(6.0, 4.0), dpi=50)
    assert len(fig.axes) == 2  # the plot and its colour bar
    assert fig.axes[1].get_ylabel() == "pressure [Pa]" and "t = 0.050 s" in fig.axes[0].get_title()
    image = np.asarray(Image.open(tmp_path / "p.png").convert("RGB"), dtype=np.float64)
    assert image.shape == (200, 300, 3)
    assert image.std() > 10.0  # not blank
    # A deep (high-pressure) and a shallow (low-pressure) fluid particle are drawn differently.
    ax = fig.axes[0]
    positions, pressure = sim.positions, sim.pressure
    fluid = np.flatnonzero(sim.kind == 0)
    deep, shallow = fluid[np.argmax(pressure[fluid])], fluid[np.argmin(pressure[fluid])]
    height = image.shape[0]
    def colour(i):
        x, y = ax.transData.transform(positions[i])
        return image[height - int(round(y)) - 1, int(round(x))]
    assert np.abs(colour(deep) - colour(shallow)).sum() > 100, (colour(deep), colour(shallow))
    frames = mps.read_output(tmp_path / "run")
    speed = plot.snapshot(frames[-1], color="speed")
    assert speed.axes[1].get_ylabel() == "speed [m/s]"
    plot.animate(frames, tmp_path / "run.gif", dpi=40)
    gif = Image.open(tmp_path / "run.gif")
    assert gif.n_frames == len(frames)
    with pytest.raises(ValueError):
        plot.snapshot(sim, color="vorticity")
    # A 3D state: its side view draws the walls around the fluid, not those in front of it.
    cube = mps.Simulation(mps.Case.from_toml(case_path("hydrostatic_3d.toml")), threads=1)
    side = plot.snapshot(cube)
    assert "side view" in side.axes[0].get_title()
    walls, water = (len(c.get_offsets()) for c in side.axes[0].collections)
    z, kind = cube.positions[:, 2], cube.kind
    zf = z[kind == 0]
    assert water == (kind == 0).sum() and 0 < walls < (kind == 2).sum()
    assert walls == ((kind == 2) & (z > zf.min() - 0.5 * 0.025) & (z < zf.max() + 0.5 * 0.025)).sum()


def test_the_examples_run(tmp_path):
    pytest.importorskip("matplotlib")
    examples = pathlib.Path(__file__).resolve().parents[2] / "examples"
    done = subprocess.run([sys.executable, str(examples / "dam_break.py"), str(tmp_path)], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    for name in ("snapshot_0.4s.png", "snapshot_0.8s.png", "front.png"):
        assert (tmp_path / name).stat().st_size > 10_000, name
    done = subprocess.run([sys.executable, str(examples / "parameter_study.py")], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert done.stdout.count("\n| ") == 4, done.stdout  # a table row per variant
    done = subprocess.run([sys.executable, str(examples / "still_water.py"), "0.4"], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert done.stdout.count("| yes |") + done.stdout.count("| no |") == 4, done.stdout


def test_sensor_measures_are_the_validations():
    # Lobovsky et al.'s event, as the validation report measures it (docs/validation.md §6):
    # T and p/ρgH in the file, turned into seconds and pascals; columns of a 2D array will do.
    rows = np.loadtxt(ROOT / "tests/data/lobovsky_2014_H300_pressure_event5.csv", delimiter=",", comments="#", skiprows=7)
    height, density, gravity = 0.3, 1000.0, 9.81
    times = rows[:, 0] / np.sqrt(gravity / height)
    measured = [
        mps.sensor_measures(times, rows[:, k] * density * gravity * height, height=height, density=density, gravity=gravity)
        for k in (1, 2, 4, 5)
    ]
    assert [round(m["fluctuation"], 4) for m in measured] == [0.0029, 0.0043, 0.0130, 0.0035]
    assert [round(m["plateau"], 3) for m in measured] == [0.671, 0.662, 0.589, 0.520]
    assert [round(m["impact"], 3) for m in measured] == [2.444, 2.460, 2.518, 2.823]
    peak_time, peak = measured[0]["peak"]
    assert peak == pytest.approx(3.04, abs=0.005) and peak_time == pytest.approx(2.455, abs=0.001)
    # A series that never reaches 0.2 ρgH has no impact, and one too short no plateau.
    quiet = mps.sensor_measures(times[:100], np.zeros(100), height=height, density=density, gravity=gravity)
    assert quiet["impact"] is None and quiet["peak"] is None and np.isnan(quiet["plateau"])
    with pytest.raises(ValueError, match="times has 3 values, pressure 2"):
        mps.sensor_measures(np.arange(3.0), np.zeros(2), height=height, density=density, gravity=gravity)
    with pytest.raises(ValueError, match="height = 0: must be a positive finite number"):
        mps.sensor_measures(np.arange(3.0), np.zeros(3), height=0.0, density=density, gravity=gravity)


def test_a_runs_csv_series_reads_by_column(tmp_path):
    case = mps.Case.from_toml(case_path("lobovsky_2d.toml")).replace(
        {"output.folder": str(tmp_path), "time.end": 0.02, "output.interval": 1000}
    )
    mps.Simulation(case, threads=1).run(output=True)
    path = tmp_path / "lobovsky_2d_pressure.csv"
    series = mps.read_series_csv(path)
    assert list(series) == ["time_s", "step", "sensor1_Pa", "sensor2_Pa", "sensor3_Pa", "sensor4_Pa"]
    # The values written, parsed here without numpy, one row per step from the initial state.
    rows = [line.strip().split(",") for line in path.read_text().splitlines() if not line.startswith("#")][1:]
    assert len(rows) == 21 and all(a.dtype == np.float64 and a.flags.c_contiguous for a in series.values())
    for k, name in enumerate(series):
        assert [float(r[k]) for r in rows] == series[name].tolist()
    assert series["step"].tolist() == list(range(21))
    quiet = mps.sensor_measures(series["time_s"], series["sensor1_Pa"], height=0.3, density=1000.0, gravity=9.81)
    assert quiet["impact"] is None
    with pytest.raises(ValueError, match="no header row"):
        (tmp_path / "empty.csv").write_text("# nothing\n")
        mps.read_series_csv(tmp_path / "empty.csv")
